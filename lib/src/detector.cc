// SPDX-License-Identifier: MIT
// The online engine for the method of "Mining Motifs from Human Motion" (Meng, Yuan, Hans, Wu;
// Eurographics 2008): per frame the eps-NN trellis column (step 1), tree growing (step 2), and
// instances and groups (step 3) as paths end, with continuation probes so that an established
// path never depends on the index finding its next frame.
#include "motif/motif/detector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "motif/index/index_factory.h"

namespace motif {

const char* ToString(MotifEvent::Type type) {
  switch (type) {
    case MotifEvent::Type::kOnset: return "onset";
    case MotifEvent::Type::kInstance: return "instance";
    case MotifEvent::Type::kRetracted: return "retract";
    case MotifEvent::Type::kGroupsUpdated: return "groups";
  }
  return "?";
}

int DetectorConfig::lambda_frames() const {
  return std::max(1, static_cast<int>(std::lround(min_length_s * fps)));
}

int DetectorConfig::exclusion_frames() const {
  if (exclusion_s < 0) return lambda_frames();
  return std::max(1, static_cast<int>(std::lround(exclusion_s * fps)));
}

std::int64_t DetectorConfig::window_frames() const {
  return window_s > 0 ? static_cast<std::int64_t>(std::llround(window_s * fps)) : 0;
}

Status DetectorConfig::Validate() const {
  if (!(fps > 0 && fps <= 10000)) return InvalidArgument("fps must be in (0, 10000]");
  if (!(min_length_s > 0 && min_length_s <= 60)) return InvalidArgument("lambda must be in (0, 60] s");
  if (branching < 1 || branching > 16) return InvalidArgument("branching factor B must be in 1..16");
  if (!(exclusion_s < 0 || exclusion_s <= 600)) return InvalidArgument("exclusion must be <= 600 s");
  if (k < 1 || k > 4096) return InvalidArgument("K must be in 1..4096");
  if (!(epsilon >= 0) || !std::isfinite(epsilon)) return InvalidArgument("epsilon must be >= 0 (0 = auto)");
  if (!(warmup_s > 0 && warmup_s <= 3600)) return InvalidArgument("warm-up must be in (0, 3600] s");
  if (!(static_fraction > 0 && static_fraction <= 1)) return InvalidArgument("static fraction must be in (0, 1]");
  if (!(continue_factor >= 1 && continue_factor <= 4)) return InvalidArgument("continue factor must be in [1, 4]");
  if (epsilon_pairs < 10) return InvalidArgument("epsilon sample must have >= 10 pairs");
  if (!(window_s >= 0) || !std::isfinite(window_s)) return InvalidArgument("window must be >= 0 s");
  if (window_s > 0) {
    const double need = std::max({4.0 * min_length_s, exclusion_s + 2.0 * min_length_s,
                                  epsilon > 0 ? 0.0 : warmup_s});
    if (window_s < need) {
      return InvalidArgument("window must be at least " + std::to_string(need) +
                             " s (4 lambda, E + 2 lambda and the epsilon warm-up)");
    }
  }
  if (!(recluster_every_s >= 0)) return InvalidArgument("re-clustering interval must be >= 0 s");
  if (groups < 0 || groups > 10000) return InvalidArgument("groups must be in 0..10000 (0 = auto)");
  if (!(occurrence_bound > 0 && occurrence_bound <= 16)) {
    return InvalidArgument("occurrence bound must be in (0, 16] (units of eps)");
  }
  if (!IndexAvailable(index)) {
    return InvalidArgument(std::string("index '") + ToString(index) + "' is not available in this build");
  }
  return Status::Ok();
}

MotifSetConfig MotifSetConfigOf(const DetectorConfig& c) {
  MotifSetConfig m;
  m.lambda = c.lambda_frames();
  m.bound = static_cast<float>(c.occurrence_bound);
  m.drop_static = c.drop_static;
  m.static_fraction = c.static_fraction;
  return m;
}

DetectorConfig DefaultDetectorConfig(double fps) {
  DetectorConfig c;
  c.fps = fps;
  return c;
}

struct Detector::State {
  // A tree that reached lambda: its onset state and group.
  struct Announced {
    TreeId tree;
    int group = -1;
    int onsets = 0;
    bool primary = false;
    bool static_pending = false;
    FrameId recheck_at = 0;
  };

  DetectorConfig config;
  FeatureEncoder encoder;
  FeatureStore store;
  std::unique_ptr<NeighborIndex> index;
  PathTracker tracker;
  MotifSets sets;
  DetectorStats stats;

  int lambda = 60;
  int exclusion = 60;
  std::int64_t window = 0;
  float epsilon = 0;
  float continue_radius = 0;
  FrameId processed = 0;    // frames run through the pipeline
  FrameId next_insert = 0;  // next frame to enter the index
  FrameId next_recluster = 0;
  double last_time = 0;            // time of the newest frame pushed
  std::vector<double> held_times;  // times of frames held for the epsilon warm-up
  std::vector<FrameId> held_breaks;  // discontinuities among the held frames
  std::vector<FrameId> column;
  std::vector<Neighbor> neighbors;
  std::vector<PathEvent> path_events;
  std::vector<Announced> announced;

  State(const DetectorConfig& c, FeatureEncoder e, PathTracker t)
      : config(c),
        encoder(std::move(e)),
        store(encoder.dims(), c.window_frames() > 0 ? c.window_frames() + 1 : 0),
        tracker(std::move(t)),
        sets(MotifSetConfigOf(c), encoder.dims(), encoder.weights_squared()) {
    lambda = c.lambda_frames();
    exclusion = c.exclusion_frames();
    window = c.window_frames();
    epsilon = static_cast<float>(c.epsilon);
    continue_radius = static_cast<float>(c.continue_factor) * epsilon;
    if (epsilon > 0) {
      CreateIndex();
      sets.SetEpsilon(epsilon);
    }
    column.reserve(static_cast<std::size_t>(2 * c.k + 2 * c.branching + 2));  // probes + seeds
    neighbors.resize(static_cast<std::size_t>(c.k));
    path_events.reserve(static_cast<std::size_t>(4 * c.k));
    announced.reserve(64);
    if (epsilon <= 0) held_times.reserve(static_cast<std::size_t>(c.warmup_s * c.fps) + 1);
    next_recluster = c.recluster_every_s > 0
                         ? static_cast<FrameId>(std::llround(c.recluster_every_s * c.fps))
                         : -1;
  }

  // The backend needs eps (LSH buckets are relative to it), so it is made once eps is known.
  void CreateIndex() {
    auto made = MakeNeighborIndex(config.index, encoder, epsilon, config.index_params, &store);
    MOTIF_CHECK(made.ok(), "index backend checked by Validate");
    index = std::move(*made);
  }

  // A held pose: the occurrence tracker's rule, on the inclusive span [a, b].
  bool IsStatic(FrameId a, FrameId b) const { return sets.IsStatic(store, a, b + 1); }


  Announced* FindAnnounced(TreeId id) {
    for (auto& a : announced) {
      if (a.tree == id) return &a;
    }
    return nullptr;
  }

  const PathTree* FindLive(TreeId id) const {
    for (const auto& tr : tracker.live()) {
      if (tr.id == id) return &tr;
    }
    return nullptr;
  }

  void Announce(Announced* a, const PathTree& tr, FrameId t, double time,
                std::vector<MotifEvent>* events) {
    a->static_pending = false;
    // A tree whose earlier segment lies inside a move that is already announced (e.g. the same
    // periodic motion matched two cycles back) reports no onset of its own: same move, same group.
    const FrameId len = tr.j + 1 - tr.j0;
    for (const auto& other : announced) {
      if (&other == a || !other.primary || other.static_pending) continue;
      const PathTree* o = FindLive(other.tree);
      if (o == nullptr) continue;
      const FrameId ov_top = std::max<FrameId>(0, std::min(tr.j + 1, o->t + 1) - std::max(tr.j0, o->t0));
      const FrameId ov_match = std::max<FrameId>(0, std::min(tr.j + 1, o->j + 1) - std::max(tr.j0, o->j0));
      if (2 * std::max(ov_top, ov_match) >= len) {
        a->group = other.group;
        return;
      }
    }
    a->primary = true;
    a->onsets = 1;
    MotifEvent e;
    e.type = MotifEvent::Type::kOnset;
    e.frame = t;
    e.t = time;
    a->group = sets.GroupOf(tr.j0, tr.j + 1);
    if (a->group < 0) {
      a->group = sets.ReserveGroup();
      e.new_group = true;
    }
    e.group = a->group;
    // The onset's score: the segment so far against the earlier one it repeats.
    e.distance = sets.PairDistance(store, tr.t0, t + 1, tr.j0, tr.j + 1, false);
    e.score = std::clamp(1.0f - e.distance / sets.bound(), 0.0f, 1.0f);
    e.start = tr.t0;
    e.end = t + 1;
    e.match_start = tr.j0;
    e.match_end = tr.j + 1;
    e.cycle = 1;
    events->push_back(e);
    ++stats.onsets;
  }

  void OnValid(const PathTree& tr, FrameId t, double time, std::vector<MotifEvent>* events) {
    announced.push_back(Announced{tr.id});
    Announced* a = &announced.back();
    if (config.drop_static && IsStatic(tr.t0, t)) {
      a->static_pending = true;
      a->recheck_at = t + std::max(1, lambda / 2);
      return;
    }
    Announce(a, tr, t, time, events);
  }

  void OnEnded(const PathTree& tr, FrameId t, double time, std::vector<MotifEvent>* events) {
    Announced* a = FindAnnounced(tr.id);
    if (a == nullptr) return;
    const Announced entry = *a;
    announced.erase(announced.begin() + (a - announced.data()));
    if (entry.static_pending) {
      ++stats.static_dropped;
      return;
    }
    sets.AddMatch(store, PathMatch{tr.t0, tr.t + 1, tr.j0, tr.j + 1}, entry.group, t, time, events);
    if (entry.primary) {
      // Hand periodic onsets over to the oldest tree still announced for the same move.
      for (auto& other : announced) {
        if (other.static_pending) continue;
        if (const PathTree* live = FindLive(other.tree)) {
          other.primary = true;
          const double l = static_cast<double>(std::max<FrameId>(1, live->t - live->j));
          other.onsets = std::max(1, static_cast<int>((static_cast<double>(live->t - live->t0 - lambda)) / l) + 1);
          other.group = entry.group;
        }
        break;
      }
    }
  }

  void PeriodicOnsets(FrameId t, double time, std::vector<MotifEvent>* events) {
    for (auto& a : announced) {
      const PathTree* tr = FindLive(a.tree);
      if (tr == nullptr) continue;
      if (a.static_pending) {
        if (t >= a.recheck_at) {
          if (!IsStatic(t - lambda, t)) {
            Announce(&a, *tr, t, time, events);
          } else {
            a.recheck_at = t + std::max(1, lambda / 2);
          }
        }
        continue;
      }
      if (!a.primary) continue;
      const FrameId lag = tr->t - tr->j;
      const FrameId length = tr->t - tr->t0;
      if (lag <= 0 || length <= lag) continue;
      if (length >= static_cast<FrameId>(a.onsets) * lag + lambda) {
        MotifEvent e;
        e.type = MotifEvent::Type::kOnset;
        e.frame = t;
        e.t = time;
        e.group = a.group;
        e.start = tr->t0 + static_cast<FrameId>(a.onsets) * lag;
        e.end = t + 1;
        e.match_start = e.start - lag;
        e.match_end = tr->j + 1;
        e.distance = sets.PairDistance(store, e.start, e.end, std::max(e.match_start, tr->j0), e.match_end, false);
        e.score = std::clamp(1.0f - e.distance / sets.bound(), 0.0f, 1.0f);
        e.cycle = ++a.onsets;
        events->push_back(e);
        ++stats.onsets;
      }
    }
  }

  void HandlePathEvents(FrameId t, double time, std::vector<MotifEvent>* events) {
    // Ended trees first, so a new tree can take over the announcement in the same frame.
    for (const PathEvent& pe : path_events) {
      if (pe.kind == PathEvent::Kind::kEnded) OnEnded(pe.tree, t, time, events);
    }
    for (const PathEvent& pe : path_events) {
      if (pe.kind == PathEvent::Kind::kValid) OnValid(pe.tree, t, time, events);
    }
    path_events.clear();
  }

  // The best continuation of a path at matched frame i among i .. i+B-1 within the continuation
  // radius, or -1. Keep pace first (d = 1), then pause (0), then run ahead: on equal distances
  // the path assumes the same tempo, so a held pose still advances through its earlier copy.
  FrameId Probe(const float* x, FrameId i, FrameId newest) {
    FrameId best = -1;
    float best_d = continue_radius;
    for (int step = 0; step < config.branching; ++step) {
      const int d = step == 0 ? std::min(1, config.branching - 1) : (step == 1 ? 0 : step);
      const FrameId j = i + d;
      if (j > newest || !store.Contains(j)) continue;
      ++stats.probes;
      const float dist = PoseDistanceBounded(x, store.Get(j), encoder.weights_squared(), best_d);
      if (dist < best_d || (best < 0 && dist <= best_d)) {
        best_d = dist;
        best = j;
      }
    }
    return best;
  }

  // Appends every frame of i .. i+B-1 within the continuation radius; returns how many.
  int ProbeAll(const float* x, FrameId i, FrameId newest) {
    int n = 0;
    for (int d = 0; d < config.branching; ++d) {
      const FrameId j = i + d;
      if (j > newest || !store.Contains(j)) continue;
      ++stats.probes;
      if (PoseDistanceBounded(x, store.Get(j), encoder.weights_squared(), continue_radius) <= continue_radius) {
        column.push_back(j);
        ++n;
      }
    }
    return n;
  }

  void Process(FrameId t, double time, std::vector<MotifEvent>* events) {
    // Frames that left the window leave the index first (it may read them from the store).
    if (window > 0 && (t & 255) == 0) {
      index->EvictBefore(store.begin_id());
      sets.EvictBefore(store.begin_id());
    } else if (window > 0) {
      index->EvictBefore(store.begin_id());
    }
    // The index holds frames older than the exclusion zone only.
    while (next_insert <= t - exclusion) {
      if (store.Contains(next_insert)) index->Insert(next_insert, store.Get(next_insert));
      ++next_insert;
    }
    const float* x = store.Get(t);
    column.clear();
    const FrameId newest = t - exclusion;
    if (config.continuation_probes) {
      // Each tree's frontier nodes (largest matched frame first, at most B per tree) probe
      // i .. i+B-1 directly: established paths never depend on the index, and a tree cannot
      // widen without bound over a slow or held segment.
      const auto nodes = tracker.nodes();
      int added = 0;
      std::size_t begin = 0;
      while (begin < nodes.size() && added < config.k) {
        // Trees are contiguous in serving order (oldest first); probe from each tree's end.
        std::size_t end = begin + 1;
        while (end < nodes.size() && nodes[end].tree == nodes[begin].tree) ++end;
        // The frontier node (largest matched frame) offers every continuation within the radius,
        // so the tree can keep up with a repeat up to B-1 times faster despite noisy distances;
        // the next nodes offer their best one.
        int per_tree = 0;
        added += ProbeAll(x, nodes[end - 1].j, newest);
        for (std::size_t n = end - 1; n > begin && per_tree < config.branching - 1 && added < config.k; --n) {
          const FrameId best = Probe(x, nodes[n - 1].j, newest);
          if (best >= 0) {
            column.push_back(best);
            ++added;
            ++per_tree;
          }
        }
        begin = end;
      }
    }
    // Seeds: one per distinct earlier occurrence in probe mode; the paper's K nearest otherwise.
    const int n = index->Query(x, epsilon, config.continuation_probes ? config.branching : 0,
                               neighbors, &stats.index);
    for (int i = 0; i < n; ++i) column.push_back(neighbors[static_cast<std::size_t>(i)].id);
    stats.column_nodes += static_cast<std::int64_t>(column.size());
    tracker.Step(t, column, &path_events);
    HandlePathEvents(t, time, events);
    sets.Advance(store, t, time, events);
    PeriodicOnsets(t, time, events);
    processed = t + 1;
  }

  void EstimateEps() {
    const FrameId n = store.end_id() - store.begin_id();
    std::vector<float> feats;
    feats.reserve(static_cast<std::size_t>(n * encoder.dims()));
    for (FrameId f = store.begin_id(); f < store.end_id(); ++f) {
      feats.insert(feats.end(), store.Get(f), store.Get(f) + encoder.dims());
    }
    const EpsilonEstimate e = EstimateEpsilon(feats, encoder.dims(), encoder.weights_squared(),
                                              config.epsilon_pairs, config.seed,
                                              config.epsilon_rule, exclusion);
    epsilon = static_cast<float>(e.epsilon);
    stats.epsilon_mean = e.mean;
    stats.epsilon_stddev = e.stddev;
    if (!(epsilon > 0)) epsilon = 1e-3f;  // identical frames only: match near-identity
    continue_radius = static_cast<float>(config.continue_factor) * epsilon;
    CreateIndex();
    sets.SetEpsilon(epsilon);
  }

  void CatchUp(std::vector<MotifEvent>* events) {
    const FrameId first = store.end_id() - static_cast<FrameId>(held_times.size());
    std::size_t next_break = 0;
    for (std::size_t i = 0; i < held_times.size(); ++i) {
      const FrameId f = first + static_cast<FrameId>(i);
      if (next_break < held_breaks.size() && held_breaks[next_break] == f) {
        EndPaths(f, i > 0 ? held_times[i - 1] : held_times[i], events);
        ++next_break;
      }
      Process(f, held_times[i], events);
    }
    held_times.clear();
    held_times.shrink_to_fit();
    held_breaks.clear();
  }

  void EndPaths(FrameId t, double time, std::vector<MotifEvent>* events) {
    tracker.EndAll(&path_events);
    HandlePathEvents(t, time, events);
    sets.Flush(store, t, time, events);
    announced.clear();
  }
};

Detector::Detector(std::unique_ptr<State> state) : s_(std::move(state)) {}
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;
Detector::~Detector() = default;

Result<Detector> Detector::Create(const Skeleton& skeleton, const DetectorConfig& config) {
  if (Status st = config.Validate(); !st.ok()) return st.error();
  auto enc = FeatureEncoder::Create(skeleton, config.features);
  if (!enc.ok()) return enc.error();
  PathTrackerConfig pc;
  pc.branching = config.branching;
  pc.min_length = config.lambda_frames();
  pc.max_column = 2 * config.k + 2;
  auto tracker = PathTracker::Create(pc);
  if (!tracker.ok()) return tracker.error();
  return Detector(std::make_unique<State>(config, std::move(enc).value(), std::move(tracker).value()));
}

void Detector::Push(const Frame& frame, std::vector<MotifEvent>* events) {
  State& s = *s_;
  MOTIF_CHECK(static_cast<int>(frame.rotations.size()) == s.encoder.pose_joint_count(),
              "Frame::rotations must hold every skeleton joint");
  const FrameId t = s.store.end_id();
  float* x = s.store.Append();
  s.encoder.Encode(frame.rotations, std::span<float>(x, static_cast<std::size_t>(s.encoder.dims())));
  ++s.stats.frames;
  s.last_time = frame.t;
  if (s.epsilon <= 0) {
    s.held_times.push_back(frame.t);
    if (static_cast<double>(s.held_times.size()) >= s.config.warmup_s * s.config.fps) {
      s.EstimateEps();
      s.CatchUp(events);
    }
    s.stats.epsilon = s.epsilon;
    return;
  }
  s.stats.epsilon = s.epsilon;
  s.Process(t, frame.t, events);
  if (s.next_recluster > 0 && t + 1 >= s.next_recluster) {
    Recluster(events);
    s.next_recluster += static_cast<FrameId>(std::llround(s.config.recluster_every_s * s.config.fps));
  }
}

void Detector::Break(std::vector<MotifEvent>* events) {
  State& s = *s_;
  const FrameId next = s.store.end_id();
  s.sets.AddBreak(next);
  if (s.epsilon <= 0) {
    // Still warming up: the held frames are processed later, with the break in place.
    if (!s.held_times.empty()) s.held_breaks.push_back(next);
    return;
  }
  s.EndPaths(s.processed > 0 ? s.processed - 1 : 0, s.last_time, events);
}

void Detector::Finish(std::vector<MotifEvent>* events) {
  State& s = *s_;
  if (s.epsilon <= 0 && !s.held_times.empty()) {
    if (s.held_times.size() >= 2) {
      s.EstimateEps();
      s.stats.epsilon = s.epsilon;
      s.CatchUp(events);
    } else {
      s.held_times.clear();
    }
  }
  s.EndPaths(s.processed > 0 ? s.processed - 1 : 0, s.last_time, events);
}

struct ReclusterJob {
  MotifSets::MergePlan plan;
  std::vector<float> weights_sq;
  float epsilon = 0;
  float bound = 0;
  int samples = 0;
};

void ReclusterJobDeleter::operator()(ReclusterJob* job) const { delete job; }

ReclusterJobPtr Detector::PrepareRecluster() const {
  const State& s = *s_;
  if (!(s.epsilon > 0)) return nullptr;
  ReclusterJobPtr job(new ReclusterJob);
  job->plan = s.sets.PlanMerges();
  job->weights_sq = s.encoder.weights_squared();
  job->epsilon = s.epsilon;
  job->bound = static_cast<float>(s.config.occurrence_bound);
  job->samples = MotifSetConfigOf(s.config).max_samples;
  return job;
}

void Detector::RunRecluster(ReclusterJob* job) {
  MotifSets::ScorePlan(&job->plan, job->weights_sq, job->epsilon, job->bound, job->samples);
}

void Detector::ApplyRecluster(const ReclusterJob& job, std::vector<MotifEvent>* events) {
  State& s = *s_;
  MOTIF_CHECK(job.plan.scored, "ApplyRecluster needs a job that has run");
  std::vector<MotifEvent> local;
  std::vector<MotifEvent>* out = events != nullptr ? events : &local;
  const FrameId frame = s.processed > 0 ? s.processed - 1 : 0;
  const int changed = s.sets.ApplyPlan(job.plan, s.store, frame, s.last_time, out);
  ++s.stats.reclusterings;
  s.stats.groups = static_cast<int>(s.sets.group_ids().size());
  MotifEvent e;
  e.type = MotifEvent::Type::kGroupsUpdated;
  e.frame = frame;
  e.t = s.last_time;
  e.group = s.stats.groups;
  e.changed = changed;
  out->push_back(e);
}

void Detector::Recluster(std::vector<MotifEvent>* events) {
  ReclusterJobPtr job = PrepareRecluster();
  if (!job) return;
  RunRecluster(job.get());
  ApplyRecluster(*job, events);
}

std::vector<Instance> Detector::instances() const { return s_->sets.instances(); }
const MotifSets& Detector::motif_sets() const { return s_->sets; }

DetectorStats Detector::stats() const {
  const State& s = *s_;
  DetectorStats st = s.stats;
  st.instances = s.sets.created();
  st.static_dropped += s.sets.static_dropped();
  st.groups = static_cast<int>(s.sets.group_ids().size());
  // Everything that grows with the stream or is sized by K: features, index, trellis (tracker
  // and per-frame scratch), motif sets, and frames held for the warm-up.
  st.memory_bytes =
      s.store.memory_bytes() + (s.index ? s.index->memory_bytes() : 0) + s.tracker.memory_bytes() +
      s.sets.memory_bytes() + s.column.capacity() * sizeof(FrameId) + s.neighbors.capacity() * sizeof(Neighbor) +
      s.path_events.capacity() * sizeof(PathEvent) + s.announced.capacity() * sizeof(State::Announced) +
      s.held_times.capacity() * sizeof(double);
  return st;
}

const DetectorConfig& Detector::config() const { return s_->config; }
const FeatureEncoder& Detector::encoder() const { return s_->encoder; }
double Detector::epsilon() const { return s_->epsilon; }
FrameId Detector::frames() const { return s_->store.end_id(); }

}  // namespace motif
