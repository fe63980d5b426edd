// SPDX-License-Identifier: MIT
// `motif mine`: offline motif mining over files, as a human summary, JSON and event lines.
#include "mine.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "export.h"
#include "motif/motif/miner.h"
#include "motif/motion/features.h"
#include "motif/stream/event_sink.h"
#include "report.h"

namespace motif::cli {

void AddDetectorOptions(CLI::App* cmd, DetectorOptions* o) {
  cmd->add_option("--lambda", o->lambda_s, "Shortest motif, seconds (default 0.5)")
      ->check(CLI::Range(0.001, 60.0));
  cmd->add_option("--branching", o->branching, "Branching factor B (default 3: tempo 0.5x..2x)")
      ->check(CLI::Range(1, 16));
  cmd->add_option("--epsilon", o->epsilon, "Match radius under D: auto (2.28% quantile of pair distances), paper (mu - 2 sigma) or a value");
  cmd->add_option("--k", o->k, "Matches per frame from the index (default 32)")->check(CLI::Range(1, 4096));
  cmd->add_option("--exclusion", o->exclusion_s, "Exclusion zone E, seconds (default = lambda)")
      ->check(CLI::Range(0.0, 600.0));
  cmd->add_option("--index", o->index, "Neighbour index: exact, lsh or hnsw")->check(CLI::IsMember({"exact", "lsh", "hnsw"}));
  cmd->add_option("--groups", o->groups, "Report at most N groups, most significant first (default auto = all)");
  cmd->add_option("--bound", o->bound,
                  "Occurrence bound: mean distance to the motif's exemplar, units of epsilon (default 1.5)")
      ->check(CLI::Range(0.05, 16.0));
  cmd->add_option("--window", o->window_s, "Keep only the last SECONDS (0 = unbounded)")
      ->check(CLI::Range(0.0, 1e9));
  cmd->add_flag("--paper", o->paper, "Paper mode: trellis columns from the index only, no probes");
  cmd->add_flag("--keep-static", o->keep_static, "Keep occurrences that hold one pose");
  cmd->add_flag("--no-heading", o->no_heading, "Keep the root heading (facing matters)");
  cmd->add_option("--weights", o->weights, "Joint weights PATTERN=W,... (before the rig preset)");
  cmd->add_option("--seed", o->seed, "Seed for sampling and clustering (default 1)");
  cmd->add_option("--lsh-tables", o->lsh.tables, "LSH: hash tables L (default derived)")->check(CLI::Range(1, 64));
  cmd->add_option("--lsh-projections", o->lsh.projections, "LSH: projections per table k (default derived)")
      ->check(CLI::Range(1, 16));
  cmd->add_option("--lsh-width", o->lsh.bucket_width, "LSH: bucket width in units of epsilon (default derived)")
      ->check(CLI::Range(0.01, 100.0));
  cmd->add_option("--lsh-probes", o->lsh.probes, "LSH: extra buckets probed per query (multi-probe)")
      ->check(CLI::Range(0, 4096));
  cmd->add_option("--lsh-candidates", o->lsh.max_candidates, "LSH: frames verified per query at most")
      ->check(CLI::Range(1, 1 << 30));
  cmd->add_option("--lsh-redundancy", o->lsh.redundancy,
                  "LSH: leave a frame out of the index when it has this many close stored frames (-1 = never)")
      ->check(CLI::Range(-1, 1 << 20));
}

Result<DetectorConfig> MakeDetectorConfig(const DetectorOptions& o, double fps) {
  DetectorConfig c = DefaultDetectorConfig(fps);
  c.min_length_s = o.lambda_s;
  c.branching = o.branching;
  c.k = o.k;
  c.exclusion_s = o.exclusion_s;
  c.window_s = o.window_s;
  c.continuation_probes = !o.paper;
  c.drop_static = !o.keep_static;
  c.features.remove_heading = !o.no_heading;
  c.seed = o.seed;
  c.occurrence_bound = o.bound;
  c.index_params.lsh = o.lsh;
  c.index_params.seed = o.seed;
  if (o.epsilon == "paper") {
    c.epsilon_rule = EpsilonRule::kPaper;
  } else if (o.epsilon != "auto") {
    char* end = nullptr;
    const double v = std::strtod(o.epsilon.c_str(), &end);
    if (o.epsilon.empty() || end != o.epsilon.c_str() + o.epsilon.size() || !std::isfinite(v) || v <= 0) {
      return InvalidArgument("--epsilon: expected 'auto', 'paper' or a positive number, got '" + o.epsilon + "'");
    }
    c.epsilon = v;
  }
  if (o.groups != "auto") {
    char* end = nullptr;
    const long v = std::strtol(o.groups.c_str(), &end, 10);
    if (o.groups.empty() || end != o.groups.c_str() + o.groups.size() || v < 1 || v > 10000) {
      return InvalidArgument("--groups: expected 'auto' or a count in 1..10000, got '" + o.groups + "'");
    }
    c.groups = static_cast<int>(v);
  }
  auto kind = ParseIndexKind(o.index);
  if (!kind.ok()) return kind.error();
  c.index = *kind;
  if (!o.weights.empty()) {
    auto rules = ParseWeightRules(o.weights);
    if (!rules.ok()) {
      Error e = rules.error();
      e.message = "--weights: " + e.message;
      return e;
    }
    c.features.weight_overrides = *rules;
  }
  if (Status st = c.Validate(); !st.ok()) return st.error();
  return c;
}

CLI::App* AddMineCommand(CLI::App& app, MineOptions* opts) {
  CLI::App* cmd = app.add_subcommand("mine", "Find recurring motions in files (offline)");
  AddInputOptions(cmd, &opts->input);
  AddDetectorOptions(cmd, &opts->detector);
  cmd->add_option("--json", opts->json, "Write the result as JSON to PATH ('-' = stdout)");
  cmd->add_option("--events", opts->events, "Write every event as JSON lines to PATH ('-' = stdout)");
  cmd->add_option("--html", opts->html, "Write the HTML report to PATH (see motif report)");
  cmd->add_option("--export", opts->export_dir, "Write every motif as BVH clips into DIR (see motif export)");
  return cmd;
}

namespace {

std::size_t PeakRssBytes() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return static_cast<std::size_t>(std::stoull(line.substr(6))) * 1024;
  }
  return 0;
}

}  // namespace

int RunMine(const MineOptions& opts) {
  ExitOnInterrupt();
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  auto cfg = MakeDetectorConfig(opts.detector, 120);
  if (!cfg.ok()) return ReportError(cfg.error());
  if (!opts.events.empty() && opts.events != "-") {
    std::error_code ec;
    const auto parent = std::filesystem::path(opts.events).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      return ReportError("--events: folder '" + parent.string() + "' does not exist");
    }
  }
  for (const auto& [flag, path] : {std::pair{std::string("--json"), &opts.json}, std::pair{opts.html_flag, &opts.html}}) {
    if (path->empty() || *path == "-") continue;
    std::error_code ec;
    const auto parent = std::filesystem::path(*path).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      return ReportError(flag + ": folder '" + parent.string() + "' does not exist");
    }
  }
  auto inputs = LoadInputs(opts.input);
  if (!inputs.ok()) return ReportError(inputs.error());
  const auto t_parsed = Clock::now();
  std::vector<Clip> clips;
  clips.reserve(inputs->size());
  for (auto& in : *inputs) clips.push_back(std::move(in.clip));

  std::vector<MotifEvent> events;
  const auto t_detect = Clock::now();
  auto result = Mine(clips, *cfg, opts.events.empty() ? nullptr : &events);
  const auto t_done = Clock::now();
  if (!result.ok()) return ReportError(result.error());
  const MineResult& r = *result;
  const double parse_s = std::chrono::duration<double>(t_parsed - t_start).count();
  const double detect_s = std::chrono::duration<double>(t_done - t_detect).count();
  const double total_s = std::chrono::duration<double>(t_done - t_start).count();

  std::string err;
  if (!opts.events.empty()) {
    std::string text;
    for (const MotifEvent& e : events) {
      stream::AppendEventJson(e, r.fps, &text);
      text += '\n';
    }
    if (!WriteTo(opts.events, text, &err)) return ReportError(err);
  }
  if (!opts.json.empty() || !opts.html.empty() || !opts.export_dir.empty()) {
    nlohmann::ordered_json j;
    j["format"] = "motifstream.mine/2";
    j["inputs"] = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < clips.size(); ++i) {
      j["inputs"].push_back({{"path", (*inputs)[i].path},
                             {"frames", r.input_frames[i]},
                             {"fps", r.fps},
                             {"source_fps", clips[i].fps},
                             {"first_frame", r.first_frames[i]}});
    }
    const DetectorConfig& c = *cfg;
    j["params"] = {{"lambda_s", c.min_length_s},
                   {"branching", c.branching},
                   {"epsilon", r.epsilon},
                   {"epsilon_mode", opts.detector.epsilon == "auto" || opts.detector.epsilon == "paper" ? opts.detector.epsilon : "given"},
                   {"epsilon_mean", r.stats.epsilon_mean},
                   {"epsilon_stddev", r.stats.epsilon_stddev},
                   {"k", c.k},
                   {"exclusion_s", c.exclusion_s < 0 ? c.min_length_s : c.exclusion_s},
                   {"index", ToString(c.index)},
                   {"groups", opts.detector.groups},
                   {"bound", c.occurrence_bound},
                   {"window_s", c.window_s},
                   {"continuation_probes", c.continuation_probes},
                   {"drop_static", c.drop_static},
                   {"remove_heading", c.features.remove_heading},
                   {"seed", c.seed},
                   {"fps", r.fps}};
    j["frames"] = r.frames;
    j["groups"] = nlohmann::ordered_json::array();
    for (const MinedGroup& g : r.groups) {
      nlohmann::ordered_json gj = {{"id", g.id},
                                   {"rank", g.rank},
                                   {"part", "body"},
                                   {"significance", g.significance},
                                   {"duration_s", g.duration_s},
                                   {"mean_score", g.mean_score},
                                   {"total_s", g.total_s},
                                   {"exemplar", g.exemplar}};
      gj["instances"] = nlohmann::ordered_json::array();
      for (const MinedInstance& m : g.instances) {
        gj["instances"].push_back({{"id", m.id},
                                   {"input", m.input},
                                   {"start", m.start},
                                   {"end", m.end},
                                   {"global_start", m.global_start},
                                   {"global_end", m.global_end},
                                   {"start_s", m.start_s},
                                   {"end_s", m.end_s},
                                   {"score", m.score},
                                   {"distance", m.distance}});
      }
      j["groups"].push_back(gj);
    }
    const std::size_t rss = PeakRssBytes();
    j["stats"] = {{"seconds", total_s},
                  {"parse_seconds", parse_s},
                  {"detect_seconds", detect_s},
                  {"frames_per_second", detect_s > 0 ? static_cast<double>(r.frames) / detect_s : 0.0},
                  {"peak_rss_bytes", rss},
                  {"bytes_per_frame", r.frames > 0 ? static_cast<double>(r.stats.memory_bytes) / static_cast<double>(r.frames) : 0.0},
                  {"onsets", r.stats.onsets},
                  {"instances", r.stats.instances},
                  {"static_dropped", r.stats.static_dropped},
                  {"index_candidates", r.stats.index.candidates},
                  {"probes", r.stats.probes}};
    MakeJsonValidUtf8(&j);  // the report and the export read the same document
    if (!opts.json.empty() && !WriteTo(opts.json, j.dump(2) + "\n", &err)) return ReportError(err);
    std::vector<std::string> paths;
    for (const auto& in : *inputs) paths.push_back(in.path);
    if (!opts.html.empty()) {
      auto page = BuildReportHtml(j, clips, paths);
      if (!page.ok()) return ReportError(page.error());
      if (!WriteFileAtomically(opts.html, *page, &err)) return ReportError(err);
    }
    if (!opts.export_dir.empty()) {
      auto written = ExportMotifs(j, clips, paths, opts.export_dir);
      if (!written.ok()) return ReportError(written.error());
    }
  }
  if (opts.json != "-" && opts.events != "-") {
    std::printf("motif mine: %zu input%s, %lld frames (%.1f s at %g fps), epsilon %.3f (%s), %.2f s\n",
                clips.size(), clips.size() == 1 ? "" : "s", static_cast<long long>(r.frames),
                static_cast<double>(r.frames) / r.fps, r.fps, r.epsilon,
                opts.detector.epsilon == "auto" || opts.detector.epsilon == "paper" ? opts.detector.epsilon.c_str() : "given", total_s);
    std::size_t occurrences = 0;
    for (const MinedGroup& g : r.groups) occurrences += g.instances.size();
    std::printf("%zu group%s, %zu occurrences, %lld onsets (frames are 0-based, [start, end), at each input's rate)\n",
                r.groups.size(), r.groups.size() == 1 ? "" : "s", occurrences, static_cast<long long>(r.stats.onsets));
    for (const MinedGroup& g : r.groups) {
      std::printf("\ngroup %d (rank %d, body): %zu occurrences of %.2f s, score %.2f, significance %.2f\n", g.id,
                  g.rank, g.instances.size(), g.duration_s, g.mean_score, g.significance);
      for (const MinedInstance& m : g.instances) {
        const std::string& name = (*inputs)[static_cast<std::size_t>(m.input)].path;
        std::printf("  %-40s %7.2f - %7.2f s   frames %5lld - %-5lld  score %.2f%s\n", name.c_str(), m.start_s,
                    m.end_s, static_cast<long long>(m.start), static_cast<long long>(m.end), m.score,
                    m.id == g.exemplar ? "  (exemplar)" : "");
      }
    }
  }
  return kExitOk;
}

}  // namespace motif::cli
