// SPDX-License-Identifier: MIT
// `motif bench`: the neighbour backends side by side on one planted stream of real motion, in one
// process and one thread: speed, latency, memory, neighbour recall and motif-instance quality.
#include "bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "motif/index/exact_index.h"
#include "motif/index/index_factory.h"
#include "motif/motif/detector.h"
#include "motif/motion/features.h"
#include "motif/eval/planted.h"
#include "motif/eval/scoring.h"
#include "motif/stream/motion_file.h"

#ifndef MOTIF_DEFAULT_SHARED_DATA
#define MOTIF_DEFAULT_SHARED_DATA "../shared/data"
#endif

namespace motif::cli {

namespace {

constexpr const char* kBenchHelp =
    "Builds a stream of N frames from real clips with planted recurrences (motif segments cut from\n"
    "the source clips, each copy at tempo 0.5x..2x, with joint noise and a heading rotation, between\n"
    "stretches of cycled background motion), estimates epsilon once, then runs every chosen backend\n"
    "with a fresh Detector on the same stream, one thread, --repeats times (speed figures are medians).\n"
    "Default clips: ../shared/data cmu-amc/gsimchoni/*.amc (motifs) and cmu-amc/05/*.amc (background),\n"
    "all CMU ASF rigs at 120 fps; or give files (--sources N: the first N give the motifs).\n"
    "Measures: frames/s = frames / time in Detector::Push; p50/p99 of per-Push time; bytes per stored\n"
    "frame = Detector memory (features, index, trellis, instances) / frames kept; neighbour recall =\n"
    "share of the exact eps-ball (outside the exclusion zone) returned by a standalone index of the\n"
    "backend over the same features, on --recall-queries sampled frames (large K, run_gap 0).\n"
    "Instance rules (overlap always >= 50% of the length of the thing being matched):\n"
    "  instance_recall: planted copies overlapped by a reported instance;\n"
    "  instance_precision: reported instances lying on a planted copy or on background that recurs\n"
    "    (the background is cycled real motion, so its replays are genuine recurrences: ground truth);\n"
    "  pairs_verified: instance events whose two sides are copies of one motif, or replays of the same\n"
    "    background frames (a lower bound: natural repeats inside a clip, e.g. gait cycles, count false);\n"
    "  unverified_pairs_similar: of the other pairs (sample of <= 2000), those whose sides are close\n"
    "    under D (mean over 16 frames of the nearest-frame D <= eps): real matches the truth cannot name;\n"
    "  one-to-one p/r and boundary ms (DESIGN.md evaluation rule): each copy and each reported occurrence\n"
    "    match at most once (overlap >= 50% of the shorter); unmatched occurrences on recurring background\n"
    "    do not count; boundary = median |start| and |end| error of matched pairs, averaged, in ms;\n"
    "  seed_run_recall: with the Detector's K and run gap, distinct runs of the exact ball (earlier\n"
    "    occurrences) the backend's seeds cover, out of min(K - 1, runs);\n"
    "  agreement_with_exact: the smaller of exact instances found by the backend and backend instances\n"
    "    found by exact.";

struct Seg {
  FrameId start = 0, end = 0;
};

Result<double> ParseCount(const std::string& text, const char* option, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || v != std::floor(v) ||
      v < lo || v > hi) {
    std::ostringstream msg;
    msg << option << ": expected a whole number of frames in " << lo << " .. " << hi
        << " (e.g. 20000 or 1e6), got '" << text << "'";
    return InvalidArgument(msg.str());
  }
  return v;
}

std::size_t ResidentBytes() {
  std::ifstream f("/proc/self/statm");
  std::size_t size = 0, resident = 0;
  f >> size >> resident;
  return resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

std::vector<std::string> AmcFiles(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".amc") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct Inputs {
  std::vector<Clip> sources, background;
  std::vector<std::string> source_paths, background_paths;
};

Result<Inputs> LoadBenchInputs(const BenchOptions& o) {
  Inputs in;
  std::vector<std::string> src = o.input.files, bg;
  if (src.empty()) {
    std::string data = o.data;
    if (data.empty()) {
      const char* env = std::getenv("MOTIF_SHARED_DATA");
      data = env != nullptr && *env != '\0' ? env : MOTIF_DEFAULT_SHARED_DATA;
    }
    const std::filesystem::path root(data);
    src = AmcFiles(root / "cmu-amc" / "gsimchoni");
    bg = AmcFiles(root / "cmu-amc" / "05");
    if (src.empty() || bg.empty()) {
      return Error{ErrorCode::kNotFound, "no input files given and no shared data at '" + data +
                      "' (needs cmu-amc/gsimchoni and cmu-amc/05); give motion files or --data DIR", {}, 0};
    }
  } else {
    const int n = static_cast<int>(src.size());
    if (o.sources > n) {
      return InvalidArgument("--sources " + std::to_string(o.sources) + " but only " + std::to_string(n) + " files given");
    }
    const int k = o.sources > 0 ? o.sources : std::max(1, (n + 1) / 2);
    if (k < n) {
      bg.assign(src.begin() + k, src.end());
      src.resize(static_cast<std::size_t>(k));
    } else {
      bg = src;  // one role for every file: the motifs also occur in the background
    }
  }
  stream::ReadOptions ro;
  ro.asf_path = o.input.asf;
  ro.fps = o.input.fps;
  auto load = [&](const std::vector<std::string>& paths, std::vector<Clip>* out) -> Status {
    for (const auto& p : paths) {
      auto clip = stream::ReadMotionFile(p, ro);
      if (!clip.ok()) return clip.error();
      if (clip->frame_count() < 2) return InvalidArgument(p + ": needs at least 2 frames");
      out->push_back(std::move(clip).value());
    }
    return Status::Ok();
  };
  if (Status st = load(src, &in.sources); !st.ok()) return st.error();
  if (Status st = load(bg, &in.background); !st.ok()) return st.error();
  in.source_paths = src;
  in.background_paths = bg;
  const Clip& first = in.sources.front();
  auto check = [&](const Clip& c, const std::string& path) -> Status {
    if (c.skeleton.names != first.skeleton.names || c.skeleton.parents != first.skeleton.parents) {
      return InvalidArgument(path + ": another skeleton than " + src.front() + " (joints differ); the bench needs one rig");
    }
    if (std::abs(c.fps - first.fps) > 1e-6 * first.fps) {
      return InvalidArgument(path + ": " + std::to_string(c.fps) + " fps, but " + src.front() + " has " +
                             std::to_string(first.fps) + " fps; the bench needs one frame rate (see --fps)");
    }
    return Status::Ok();
  };
  for (std::size_t i = 0; i < in.sources.size(); ++i) {
    if (Status st = check(in.sources[i], src[i]); !st.ok()) return st.error();
  }
  for (std::size_t i = 0; i < in.background.size(); ++i) {
    if (Status st = check(in.background[i], bg[i]); !st.ok()) return st.error();
  }
  return in;
}

// Ground truth over the whole stream (the base stream replayed end to end when N > base).
struct Truth {
  FrameId n = 0, base = 0;
  FrameId max_copy = 0;                   // longest copy
  std::vector<PlantedCopy> copies;        // every replay, by start
  std::vector<std::int64_t> source;       // per base frame: background source position, or -1
  std::vector<std::uint8_t> recurring;    // per base frame: planted, or background played twice+

  bool Recurring(FrameId f) const { return recurring[static_cast<std::size_t>(f % base)] != 0; }
  std::int64_t Source(FrameId f) const { return source[static_cast<std::size_t>(f % base)]; }
};

Truth MakeTruth(const PlantedStream& ps, FrameId n) {
  Truth t;
  t.n = n;
  t.base = static_cast<FrameId>(ps.clip.frame_count());
  const FrameId cycles = (n + t.base - 1) / t.base;
  for (FrameId c = 0; c < cycles; ++c) {
    for (PlantedCopy pc : ps.copies) {
      pc.start += c * t.base;
      pc.end += c * t.base;
      if (pc.end <= n) t.copies.push_back(pc);
    }
  }
  t.source.assign(static_cast<std::size_t>(t.base), -1);
  t.recurring.assign(static_cast<std::size_t>(t.base), 0);
  for (const PlantedCopy& pc : ps.copies) {
    t.max_copy = std::max<FrameId>(t.max_copy, pc.end - pc.start);
    for (FrameId f = pc.start; f < pc.end; ++f) t.recurring[static_cast<std::size_t>(f)] = 1;
  }
  // How often each background source frame is played in the N-frame stream.
  std::vector<std::int32_t> plays(static_cast<std::size_t>(std::max<std::int64_t>(1, ps.background_frames)), 0);
  for (const BackgroundSpan& b : ps.background) {
    for (FrameId f = b.start; f < b.end; ++f) {
      const std::int64_t src = b.source + (f - b.start);
      t.source[static_cast<std::size_t>(f)] = src;
      const FrameId times = n / t.base + (f < n % t.base ? 1 : 0);
      plays[static_cast<std::size_t>(src)] += static_cast<std::int32_t>(times);
    }
  }
  for (FrameId f = 0; f < t.base; ++f) {
    const std::int64_t src = t.source[static_cast<std::size_t>(f)];
    if (src >= 0 && plays[static_cast<std::size_t>(src)] >= 2) t.recurring[static_cast<std::size_t>(f)] = 1;
  }
  return t;
}

// Share of `a` matched by some segment of `b` overlapping it by >= 50% of its own length.
template <typename A, typename B>
double MatchedFraction(const std::vector<A>& a, std::vector<B> b) {
  if (a.empty()) return 1.0;
  std::sort(b.begin(), b.end(), [](const B& x, const B& y) { return x.start < y.start; });
  FrameId max_len = 0;
  for (const B& x : b) max_len = std::max<FrameId>(max_len, x.end - x.start);
  std::size_t found = 0;
  for (const A& x : a) {
    auto it = std::lower_bound(b.begin(), b.end(), x.start - max_len,
                               [](const B& y, FrameId s) { return y.start < s; });
    for (; it != b.end() && it->start < x.end; ++it) {
      const FrameId ov = std::min(x.end, it->end) - std::max(x.start, it->start);
      if (2 * ov >= x.end - x.start) {
        ++found;
        break;
      }
    }
  }
  return static_cast<double>(found) / static_cast<double>(a.size());
}

// The planted copy overlapping [s, e) by >= 50% of its length, or null.
const PlantedCopy* CopyOn(const Truth& t, FrameId s, FrameId e) {
  auto it = std::lower_bound(t.copies.begin(), t.copies.end(), s - t.max_copy,
                             [](const PlantedCopy& c, FrameId v) { return c.start < v; });
  for (; it != t.copies.end() && it->start < e; ++it) {
    const FrameId ov = std::min(e, it->end) - std::max(s, it->start);
    if (2 * ov >= e - s) return &*it;
  }
  return nullptr;
}

bool MostlyRecurringBackground(const Truth& t, FrameId s, FrameId e) {
  FrameId n = 0;
  for (FrameId f = s; f < e; ++f) n += t.Source(f) >= 0 && t.Recurring(f) ? 1 : 0;
  return 2 * n >= e - s;
}

struct Pair {
  FrameId a_start, a_end, m_start, m_end;
};

// Both sides copies of one motif, or replays of the same background frames (tempo 1 there).
bool PairVerified(const Truth& t, const Pair& p) {
  const PlantedCopy* ca = CopyOn(t, p.a_start, p.a_end);
  const PlantedCopy* cm = CopyOn(t, p.m_start, p.m_end);
  if (ca != nullptr || cm != nullptr) return ca != nullptr && cm != nullptr && ca->segment == cm->segment;
  const FrameId am = (p.a_start + p.a_end) / 2, mm = (p.m_start + p.m_end) / 2;
  const std::int64_t sa = t.Source(am), sm = t.Source(mm);
  if (sa < 0 || sm < 0) return false;
  const FrameId half = std::max(p.a_end - p.a_start, p.m_end - p.m_start) / 2;
  return std::abs(sa - sm) <= half;
}

// Whether the two sides of a pair are close under D whatever the ground truth says: sampled
// frames of the later side each have a frame of the earlier side within eps (mean of the minima).
bool PairSimilar(const std::vector<float>& feats, FrameId base, const FeatureEncoder& enc, float eps, const Pair& p) {
  const int d = enc.dims();
  const FrameId la = p.a_end - p.a_start;
  if (la <= 0 || p.m_end <= p.m_start) return false;
  double sum = 0;
  int n = 0;
  for (FrameId i = 0; i < 16; ++i) {
    const FrameId a = p.a_start + la * i / 16;
    float best = 1e30f;
    for (FrameId m = p.m_start; m < p.m_end; ++m) {
      best = std::min(best, PoseDistance(feats.data() + (a % base) * d, feats.data() + (m % base) * d, enc.weights_squared()));
    }
    sum += best;
    ++n;
  }
  return sum / n <= eps;
}

struct RunResult {
  double fps = 0, p50 = 0, p99 = 0, seconds = 0;
};

struct BackendResult {
  IndexKind kind = IndexKind::kExact;
  std::vector<RunResult> runs;
  double bytes_per_frame = 0;
  std::size_t memory_bytes = 0;
  std::int64_t stored_frames = 0;
  std::optional<double> neighbor_recall;
  std::optional<double> seed_run_recall;
  double neighbor_query_us = 0;
  std::int64_t neighbor_violations = 0;
  double instance_recall = 0, instance_precision = 0, pairs_verified = 0;
  eval::OneToOneScore one_to_one;  // occurrences against planted copies, DESIGN.md §Evaluation
  std::int64_t on_planted = 0, on_background = 0, unexplained = 0;
  std::optional<double> unverified_pairs_similar;  // of the pairs the ground truth cannot confirm
  std::optional<double> exact_found, backend_confirmed;
  std::vector<Instance> instances;
  std::int64_t pairs = 0;
  DetectorStats stats;
  std::vector<std::pair<FrameId, std::size_t>> curve;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0 : (n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// Exact eps-balls of the query frames, outside the exclusion zone, sorted by id.
struct RecallSample {
  std::vector<FrameId> queries;
  std::vector<std::vector<FrameId>> balls;
};

bool InZone(FrameId id, FrameId q, int exclusion) { return std::abs(id - q) < exclusion; }

RecallSample ExactBalls(const std::vector<float>& feats, const FeatureEncoder& enc, float eps,
                        int queries, int exclusion, std::uint64_t seed) {
  RecallSample r;
  const int d = enc.dims();
  const auto n = static_cast<FrameId>(feats.size() / static_cast<std::size_t>(d));
  ExactIndex ex(enc.weights_squared());
  for (FrameId f = 0; f < n; ++f) ex.Insert(f, feats.data() + f * d);
  std::mt19937_64 rng(seed ^ 0x5eedULL);
  std::vector<Neighbor> out(static_cast<std::size_t>(n));
  for (int i = 0; i < queries; ++i) {
    const FrameId q = static_cast<FrameId>(rng() % static_cast<std::uint64_t>(n));
    const int got = ex.Query(feats.data() + q * d, eps, 0, out, nullptr);
    std::vector<FrameId> ball;
    for (int k = 0; k < got; ++k) {
      if (!InZone(out[static_cast<std::size_t>(k)].id, q, exclusion)) ball.push_back(out[static_cast<std::size_t>(k)].id);
    }
    std::sort(ball.begin(), ball.end());
    r.queries.push_back(q);
    r.balls.push_back(std::move(ball));
  }
  return r;
}

Status MeasureRecall(IndexKind kind, const std::vector<float>& feats, const FeatureEncoder& enc, float eps,
                     const IndexParams& params, const RecallSample& sample, int exclusion, int k_seeds, int run_gap,
                     BackendResult* br) {
  const int d = enc.dims();
  const auto n = static_cast<FrameId>(feats.size() / static_cast<std::size_t>(d));
  auto made = MakeNeighborIndex(kind, enc, eps, params);
  if (!made.ok()) return made.error();
  NeighborIndex& idx = **made;
  for (FrameId f = 0; f < n; ++f) idx.Insert(f, feats.data() + f * d);
  std::int64_t hits = 0, total = 0, run_hits = 0, run_slots = 0;
  double us = 0;
  std::vector<Neighbor> out;
  for (std::size_t i = 0; i < sample.queries.size(); ++i) {
    const FrameId q = sample.queries[i];
    const auto& ball = sample.balls[i];
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(n), ball.size() + 2 * static_cast<std::size_t>(exclusion) + 1);
    out.resize(k);
    const auto t0 = std::chrono::steady_clock::now();
    const int got = idx.Query(feats.data() + q * d, eps, 0, out, nullptr);
    us += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    for (int j = 0; j < got; ++j) {
      const Neighbor& nb = out[static_cast<std::size_t>(j)];
      if (PoseDistance(feats.data() + q * d, feats.data() + nb.id * d, enc.weights_squared()) > eps) {
        ++br->neighbor_violations;
      }
      if (!InZone(nb.id, q, exclusion) && std::binary_search(ball.begin(), ball.end(), nb.id)) ++hits;
    }
    total += static_cast<std::int64_t>(ball.size());
    // Seed queries as the Detector asks them (K seeds, one per run): distinct earlier occurrences
    // (runs of the exact ball) covered, out of as many as K slots can hold.
    std::vector<std::int64_t> run_of(ball.size());
    std::int64_t runs = 0;
    for (std::size_t j = 0; j < ball.size(); ++j) {
      if (j > 0 && ball[j] - ball[j - 1] > run_gap) ++runs;
      run_of[j] = runs;
    }
    if (!ball.empty()) ++runs;
    out.resize(static_cast<std::size_t>(k_seeds));
    const int seeds = idx.Query(feats.data() + q * d, eps, run_gap, out, nullptr);
    std::vector<std::int64_t> covered;
    for (int j = 0; j < seeds; ++j) {
      const auto it = std::lower_bound(ball.begin(), ball.end(), out[static_cast<std::size_t>(j)].id);
      if (it != ball.end() && *it == out[static_cast<std::size_t>(j)].id) covered.push_back(run_of[static_cast<std::size_t>(it - ball.begin())]);
    }
    std::sort(covered.begin(), covered.end());
    run_hits += std::unique(covered.begin(), covered.end()) - covered.begin();
    run_slots += std::min<std::int64_t>(runs, k_seeds - 1);  // one slot may go to the query's own run
  }
  br->neighbor_recall = total > 0 ? static_cast<double>(hits) / static_cast<double>(total) : 1.0;
  br->seed_run_recall = run_slots > 0 ? static_cast<double>(run_hits) / static_cast<double>(run_slots) : 1.0;
  br->neighbor_query_us = sample.queries.empty() ? 0 : us / static_cast<double>(sample.queries.size());
  return Status::Ok();
}

nlohmann::ordered_json Nullable(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

CLI::App* AddBenchCommand(CLI::App& app, BenchOptions* o) {
  CLI::App* cmd = app.add_subcommand("bench", "Compare the neighbour backends on a planted stream of real motion");
  cmd->footer(kBenchHelp);
  cmd->add_option("files", o->input.files, "Motion files (default: the shared CMU clips, see below)");
  cmd->add_option("--asf", o->input.asf, "Skeleton for .amc files (default: the .asf beside them)");
  cmd->add_option("--fps", o->input.fps, "Frame rate override for every file")->check(CLI::Range(0.001, 100000.0));
  AddDetectorOptions(cmd, &o->detector);
  cmd->remove_option(cmd->get_option("--index"));
  cmd->add_option("--index", o->indexes, "Backends to run, comma-separated: exact,lsh,hnsw (default: all in this build)");
  cmd->add_option("--data", o->data, "Shared data folder (default: MOTIF_SHARED_DATA or the build's ../shared/data)");
  cmd->add_option("--frames", o->frames, "Stream length N in frames, e.g. 100000 or 1e6 (default 1e6)");
  cmd->add_option("--base-frames", o->base_frames, "Longer streams replay the planted stream of this many frames (default 1e6)");
  cmd->add_option("--exact-max-frames", o->exact_max_frames, "Skip exact above this N unless --force-exact (default 200000)")
      ->check(CLI::Range(0.0, 1e12));
  cmd->add_flag("--force-exact", o->force_exact, "Run exact whatever N");
  cmd->add_option("--repeats", o->repeats, "Runs per backend; speed figures are medians (default 3)")->check(CLI::Range(1, 100));
  cmd->add_option("--sources", o->sources, "With files: how many of the first give the motifs (default half)")->check(CLI::Range(0, 100000));
  cmd->add_option("--segments", o->segments, "Distinct planted motifs (default 6)")->check(CLI::Range(1, 1000));
  cmd->add_option("--noise", o->noise_deg, "Joint noise on planted copies, degrees (default 1)")->check(CLI::Range(0.0, 90.0));
  cmd->add_option("--recall-queries", o->recall_queries, "Query frames for the neighbour recall; 0 = skip (default 200)")
      ->check(CLI::Range(0, 1000000));
  cmd->add_flag("--memory-curve", o->memory_curve, "Print resident memory at every N/5 frames (first run of each backend)");
  cmd->add_option("--hnsw-space", o->hnsw_space, "hnsw graph metric: pose (D itself) or lift (L2 on the lift, re-verified with D)")
      ->check(CLI::IsMember({"pose", "lift"}));
  cmd->add_option("--hnsw-m", o->hnsw_m, "hnsw graph degree M (default 16)")->check(CLI::Range(2, 256));
  cmd->add_option("--hnsw-ef-construction", o->hnsw_ef_construction, "hnsw build beam (default 100)")->check(CLI::Range(1, 100000));
  cmd->add_option("--hnsw-ef", o->hnsw_ef_search, "hnsw query beam (default 64)")->check(CLI::Range(1, 100000));
  cmd->add_option("--json", o->json, "Write the result as JSON to PATH ('-' = stdout)");
  return cmd;
}

int RunBench(const BenchOptions& o) {
  ExitOnInterrupt();
  using Clock = std::chrono::steady_clock;
  auto n_parsed = ParseCount(o.frames, "--frames", 1000, 1e10);
  if (!n_parsed.ok()) return ReportError(n_parsed.error());
  auto base_parsed = ParseCount(o.base_frames, "--base-frames", 1000, 1e10);
  if (!base_parsed.ok()) return ReportError(base_parsed.error());
  const auto n = static_cast<FrameId>(*n_parsed);
  const FrameId base_target = std::min(n, static_cast<FrameId>(*base_parsed));
  auto cfg_or = MakeDetectorConfig(o.detector, 120);
  if (!cfg_or.ok()) return ReportError(cfg_or.error());
  if (!o.json.empty() && o.json != "-") {
    std::error_code ec;
    const auto parent = std::filesystem::path(o.json).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      return ReportError("--json: folder '" + parent.string() + "' does not exist");
    }
  }

  // Backends: the list given, or every one built in; exact is skipped on long streams.
  std::vector<IndexKind> kinds;
  std::vector<std::string> notes;
  if (o.indexes.empty()) {
    for (IndexKind k : {IndexKind::kExact, IndexKind::kLsh, IndexKind::kHnsw}) {
      if (IndexAvailable(k)) kinds.push_back(k);
    }
  } else {
    std::stringstream ss(o.indexes);
    std::string item;
    while (std::getline(ss, item, ',')) {
      auto k = ParseIndexKind(item);
      if (!k.ok()) return ReportError("--index: " + k.error().message);
      if (!IndexAvailable(*k)) return ReportError(std::string("--index: '") + ToString(*k) + "' is not available in this build");
      if (std::find(kinds.begin(), kinds.end(), *k) == kinds.end()) kinds.push_back(*k);
    }
    if (kinds.empty()) return ReportError("--index: expected a list such as exact,lsh,hnsw");
  }
  if (!o.force_exact && static_cast<double>(n) > o.exact_max_frames) {
    const auto it = std::find(kinds.begin(), kinds.end(), IndexKind::kExact);
    if (it != kinds.end()) {
      kinds.erase(it);
      notes.push_back("exact skipped: N above --exact-max-frames (use --force-exact)");
      if (kinds.empty()) return ReportError("--index: only exact chosen, but N is above --exact-max-frames (use --force-exact)");
    }
  }

  auto inputs = LoadBenchInputs(o);
  if (!inputs.ok()) return ReportError(inputs.error());
  const double fps = inputs->sources.front().fps;
  DetectorConfig cfg = *cfg_or;
  cfg.fps = fps;
  cfg.index_params.hnsw.lift_l2 = o.hnsw_space == "lift";
  cfg.index_params.hnsw.m = o.hnsw_m;
  cfg.index_params.hnsw.ef_construction = o.hnsw_ef_construction;
  cfg.index_params.hnsw.ef_search = o.hnsw_ef_search;
  cfg.index_params.seed = cfg.seed;
  if (Status st = cfg.Validate(); !st.ok()) return ReportError(st.error());

  const auto t_build = Clock::now();
  PlantOptions po;
  po.segments = o.segments;
  po.noise_deg = o.noise_deg;
  po.total_frames = base_target;
  po.seed = cfg.seed;
  const PlantedStream ps = BuildPlantedStream(inputs->sources, inputs->background, po);
  const Clip& clip = ps.clip;
  const auto base = static_cast<FrameId>(clip.frame_count());
  if (base < base_target) return ReportError("could not build the stream (clips too short?)");
  const Truth truth = MakeTruth(ps, n);

  auto enc_or = FeatureEncoder::Create(clip.skeleton, cfg.features);
  if (!enc_or.ok()) return ReportError(enc_or.error());
  const FeatureEncoder& enc = *enc_or;
  const int d = enc.dims();
  std::vector<float> feats(static_cast<std::size_t>(base) * static_cast<std::size_t>(d));
  for (FrameId f = 0; f < base; ++f) {
    enc.Encode(clip.Pose(static_cast<std::size_t>(f)), std::span<float>(feats.data() + f * d, static_cast<std::size_t>(d)));
  }
  // One eps for every backend, estimated as the Detector would (its warm-up, its sample).
  if (cfg.epsilon <= 0) {
    const auto warm = std::min<FrameId>(base, static_cast<FrameId>(cfg.warmup_s * fps));
    const EpsilonEstimate e = EstimateEpsilon(std::span<const float>(feats.data(), static_cast<std::size_t>(warm * d)), d,
                                              enc.weights_squared(), cfg.epsilon_pairs, cfg.seed, cfg.epsilon_rule,
                                              cfg.exclusion_frames());
    cfg.epsilon = e.epsilon > 0 ? e.epsilon : 1e-3;
  }
  const auto eps = static_cast<float>(cfg.epsilon);
  const double build_s = std::chrono::duration<double>(Clock::now() - t_build).count();
  const std::int64_t window = cfg.window_frames();
  const FrameId keep_from = window > 0 ? std::max<FrameId>(0, n - window) : 0;
  std::vector<PlantedCopy> live_copies;
  for (const PlantedCopy& c : truth.copies) {
    if (c.start >= keep_from) live_copies.push_back(c);
  }

  const bool human = o.json != "-";
  if (human) {
    std::printf("motif bench: %lld frames (%.0f s at %g fps, base stream %lld), %zu planted copies of %d motifs\n",
                static_cast<long long>(n), static_cast<double>(n) / fps, fps, static_cast<long long>(base),
                truth.copies.size(), o.segments);
    std::printf("  motifs from %zu clips, background %lld frames from %zu clips; epsilon %.4f; built in %.1f s\n",
                inputs->sources.size(), static_cast<long long>(ps.background_frames), inputs->background.size(),
                cfg.epsilon, build_s);
    for (const auto& note : notes) std::printf("  %s\n", note.c_str());
    std::fflush(stdout);
  }

  RecallSample sample;
  if (o.recall_queries > 0) sample = ExactBalls(feats, enc, eps, o.recall_queries, cfg.exclusion_frames(), cfg.seed);

  std::vector<BackendResult> results;
  std::vector<float> lat(static_cast<std::size_t>(n));
  std::vector<MotifEvent> events;
  events.reserve(4096);
  std::vector<Pair> pairs;
  for (IndexKind kind : kinds) {
    BackendResult br;
    br.kind = kind;
    DetectorConfig c = cfg;
    c.index = kind;
    for (int rep = 0; rep < o.repeats; ++rep) {
      auto det_or = Detector::Create(clip.skeleton, c);
      if (!det_or.ok()) return ReportError(det_or.error());
      Detector& det = *det_or;
      pairs.clear();
      const FrameId step = std::max<FrameId>(1, n / 5);
      const auto t_run = Clock::now();
      for (FrameId i = 0; i < n; ++i) {
        const Frame frame{static_cast<double>(i) / fps, clip.Pose(static_cast<std::size_t>(i % base))};
        const auto t0 = Clock::now();
        det.Push(frame, &events);
        const auto t1 = Clock::now();
        lat[static_cast<std::size_t>(i)] = std::chrono::duration<float, std::micro>(t1 - t0).count();
        if (!events.empty()) {
          for (const MotifEvent& e : events) {
            if (e.type == MotifEvent::Type::kInstance) pairs.push_back({e.start, e.end, e.match_start, e.match_end});
          }
          events.clear();
        }
        if (o.memory_curve && rep == 0 && (i + 1) % step == 0) {
          br.curve.emplace_back(i + 1, ResidentBytes());
          if (human) {
            std::printf("  %-5s rss at %10lld frames: %8.1f MB (detector %.1f MB)\n", ToString(kind),
                        static_cast<long long>(i + 1), static_cast<double>(br.curve.back().second) / 1e6,
                        static_cast<double>(det.stats().memory_bytes) / 1e6);
            std::fflush(stdout);
          }
        }
      }
      const DetectorStats& st = det.stats();
      br.memory_bytes = st.memory_bytes;
      br.stored_frames = window > 0 ? std::min<std::int64_t>(n, window + 1) : n;
      det.Finish(&events);
      for (const MotifEvent& e : events) {
        if (e.type == MotifEvent::Type::kInstance) pairs.push_back({e.start, e.end, e.match_start, e.match_end});
      }
      events.clear();
      RunResult rr;
      rr.seconds = std::chrono::duration<double>(Clock::now() - t_run).count();
      double push_s = 0;
      for (float v : lat) push_s += static_cast<double>(v);
      push_s *= 1e-6;
      rr.fps = push_s > 0 ? static_cast<double>(n) / push_s : 0;
      std::nth_element(lat.begin(), lat.begin() + static_cast<std::ptrdiff_t>(n / 2), lat.end());
      rr.p50 = lat[static_cast<std::size_t>(n / 2)];
      const auto i99 = static_cast<std::ptrdiff_t>(std::min<FrameId>(n - 1, n * 99 / 100));
      std::nth_element(lat.begin(), lat.begin() + i99, lat.end());
      rr.p99 = lat[static_cast<std::size_t>(i99)];
      br.runs.push_back(rr);
      br.stats = det.stats();
      br.instances = det.instances();
      if (human) {
        std::printf("  %-5s run %d: %.0f frames/s, p50 %.1f us, p99 %.1f us, %zu instances (%.1f s)\n", ToString(kind),
                    rep + 1, rr.fps, rr.p50, rr.p99, br.instances.size(), rr.seconds);
        std::fflush(stdout);
      }
    }
    br.bytes_per_frame = br.stored_frames > 0 ? static_cast<double>(br.memory_bytes) / static_cast<double>(br.stored_frames) : 0;
    // Instance quality against the planted ground truth (the last run; runs are deterministic).
    br.instance_recall = MatchedFraction(live_copies, br.instances);
    for (const Instance& in : br.instances) {
      if (CopyOn(truth, in.start, in.end) != nullptr) {
        ++br.on_planted;
      } else if (MostlyRecurringBackground(truth, in.start, in.end)) {
        ++br.on_background;
      } else {
        ++br.unexplained;
      }
    }
    br.instance_precision = br.instances.empty() ? 0.0
                                                 : static_cast<double>(br.on_planted + br.on_background) /
                                                       static_cast<double>(br.instances.size());
    {
      std::vector<eval::Interval> t, rep;
      for (const PlantedCopy& pc : live_copies) t.push_back({pc.start, pc.end, pc.segment, false});
      for (const Instance& in : br.instances) {
        rep.push_back({in.start, in.end, in.group, MostlyRecurringBackground(truth, in.start, in.end)});
      }
      br.one_to_one = eval::ScoreOneToOne(t, rep);
    }
    std::int64_t verified = 0, checked = 0, similar = 0;
    std::vector<const Pair*> others;
    for (const Pair& p : pairs) {
      if (PairVerified(truth, p)) {
        ++verified;
      } else {
        others.push_back(&p);
      }
    }
    // The D check is costly: a seeded sample of at most 2000 of the pairs the truth cannot confirm.
    std::shuffle(others.begin(), others.end(), std::mt19937_64(cfg.seed));
    for (std::size_t i = 0; i < others.size() && i < 2000; ++i) {
      ++checked;
      similar += PairSimilar(feats, base, enc, eps, *others[i]) ? 1 : 0;
    }
    if (checked > 0) br.unverified_pairs_similar = static_cast<double>(similar) / static_cast<double>(checked);
    br.pairs = static_cast<std::int64_t>(pairs.size());
    br.pairs_verified = pairs.empty() ? 0.0 : static_cast<double>(verified) / static_cast<double>(pairs.size());
    if (o.recall_queries > 0) {
      if (kind == IndexKind::kExact) {
        br.neighbor_recall = 1.0;  // the oracle itself
        br.seed_run_recall = 1.0;
      } else if (Status st = MeasureRecall(kind, feats, enc, eps, c.index_params, sample, cfg.exclusion_frames(), cfg.k,
                                           cfg.continuation_probes ? cfg.branching : 0, &br);
                 !st.ok()) {
        return ReportError(st.error());
      }
    }
    results.push_back(std::move(br));
  }
  const BackendResult* exact = nullptr;
  for (const auto& r : results) {
    if (r.kind == IndexKind::kExact) exact = &r;
  }
  for (auto& r : results) {
    if (exact == nullptr) break;
    r.exact_found = MatchedFraction(exact->instances, r.instances);
    r.backend_confirmed = MatchedFraction(r.instances, exact->instances);
  }

  if (human) {
    std::printf("\n%-6s %12s %9s %9s %9s %8s %8s %8s %8s %8s %8s %8s %8s %8s %8s\n", "index", "frames/s", "p50 us", "p99 us", "B/frame",
                "nbr rec", "seed rec", "inst rec", "prec", "pairs ok", "D-sim", "agree", "1:1 prec", "1:1 rec", "bound ms");
    for (const auto& r : results) {
      std::vector<double> f, p50, p99;
      for (const auto& x : r.runs) {
        f.push_back(x.fps);
        p50.push_back(x.p50);
        p99.push_back(x.p99);
      }
      auto opt = [](const std::optional<double>& v) {
        char buf[32];
        if (v) {
          std::snprintf(buf, sizeof buf, "%.3f", *v);
        } else {
          std::snprintf(buf, sizeof buf, "-");
        }
        return std::string(buf);
      };
      std::optional<double> agree;
      if (r.exact_found) agree = std::min(*r.exact_found, *r.backend_confirmed);
      std::printf("%-6s %12.0f %9.1f %9.1f %9.0f %8s %8s %8.3f %8.3f %8.3f %8s %8s %8.3f %8.3f %8.1f\n", ToString(r.kind),
                  Median(f), Median(p50), Median(p99), r.bytes_per_frame, opt(r.neighbor_recall).c_str(),
                  opt(r.seed_run_recall).c_str(), r.instance_recall, r.instance_precision, r.pairs_verified,
                  opt(r.unverified_pairs_similar).c_str(), opt(agree).c_str(), r.one_to_one.precision, r.one_to_one.recall,
                  0.5 * (r.one_to_one.median_start_error + r.one_to_one.median_end_error) * 1000.0 / fps);
    }
    std::printf("(medians of %d run%s, one thread; %zu planted copies scored, %zu instances by the first backend)\n",
                o.repeats, o.repeats == 1 ? "" : "s", live_copies.size(), results.empty() ? 0 : results.front().instances.size());
  }
  if (!o.json.empty()) {
    nlohmann::ordered_json j;
    j["format"] = "motifstream.bench/1";
    j["frames"] = n;
    j["backends"] = nlohmann::ordered_json::array();
    for (const auto& r : results) {
      std::vector<double> f, p50, p99, secs;
      for (const auto& x : r.runs) {
        f.push_back(x.fps);
        p50.push_back(x.p50);
        p99.push_back(x.p99);
        secs.push_back(x.seconds);
      }
      nlohmann::ordered_json b;
      b["index"] = ToString(r.kind);
      b["frames_per_second"] = Median(f);
      b["p50_us"] = Median(p50);
      b["p99_us"] = Median(p99);
      b["bytes_per_frame"] = r.bytes_per_frame;
      b["neighbor_recall"] = Nullable(r.neighbor_recall);
      b["instance_recall"] = r.instance_recall;
      b["instance_precision"] = r.instance_precision;
      b["one_to_one_precision"] = r.one_to_one.precision;
      b["one_to_one_recall"] = r.one_to_one.recall;
      b["boundary_error_start_ms"] = r.one_to_one.median_start_error * 1000.0 / fps;
      b["boundary_error_end_ms"] = r.one_to_one.median_end_error * 1000.0 / fps;
      std::optional<double> agree;
      if (r.exact_found) agree = std::min(*r.exact_found, *r.backend_confirmed);
      b["agreement_with_exact"] = Nullable(agree);
      b["exact_instances_found"] = Nullable(r.exact_found);
      b["instances_confirmed_by_exact"] = Nullable(r.backend_confirmed);
      b["pairs_verified"] = r.pairs_verified;
      b["unverified_pairs_similar"] = Nullable(r.unverified_pairs_similar);
      b["instances_on_planted"] = r.on_planted;
      b["instances_on_recurring_background"] = r.on_background;
      b["instances_unexplained"] = r.unexplained;
      b["instance_pairs"] = r.pairs;
      b["instances"] = r.instances.size();
      b["repeats"] = r.runs.size();
      b["frames_per_second_runs"] = f;
      b["seconds_runs"] = secs;
      b["memory_bytes"] = r.memory_bytes;
      b["stored_frames"] = r.stored_frames;
      b["seed_run_recall"] = Nullable(r.seed_run_recall);
      b["neighbor_query_us"] = r.neighbor_recall ? nlohmann::ordered_json(r.neighbor_query_us) : nlohmann::ordered_json(nullptr);
      b["neighbor_violations"] = r.neighbor_violations;
      const double fr = static_cast<double>(std::max<std::int64_t>(1, r.stats.frames));
      b["index_buckets_per_frame"] = static_cast<double>(r.stats.index.buckets) / fr;
      b["index_candidates_per_frame"] = static_cast<double>(r.stats.index.candidates) / fr;
      b["index_verified_per_frame"] = static_cast<double>(r.stats.index.verified) / fr;
      b["index_returned_per_frame"] = static_cast<double>(r.stats.index.returned) / fr;
      b["probes_per_frame"] = static_cast<double>(r.stats.probes) / fr;
      if (!r.curve.empty()) {
        b["memory_curve"] = nlohmann::ordered_json::array();
        for (const auto& [f_at, rss] : r.curve) b["memory_curve"].push_back({{"frames", f_at}, {"rss_bytes", rss}});
      }
      j["backends"].push_back(b);
    }
    j["epsilon"] = cfg.epsilon;
    j["fps"] = fps;
    j["base_frames"] = base;
    j["planted_copies"] = truth.copies.size();
    j["scored_copies"] = live_copies.size();
    j["window_s"] = cfg.window_s;
    j["seed"] = cfg.seed;
    j["recall_queries"] = o.recall_queries;
    j["hnsw"] = {{"space", o.hnsw_space}, {"m", o.hnsw_m}, {"ef_construction", o.hnsw_ef_construction}, {"ef_search", o.hnsw_ef_search}};
    j["notes"] = notes;
    std::string err;
    if (!WriteTo(o.json, DumpJson(std::move(j), 2) + "\n", &err)) {
      std::fprintf(stderr, "error: %s\n", err.c_str());
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace motif::cli
