// SPDX-License-Identifier: MIT
#pragma once

#include <string>

#include "common.h"
#include "motif/motif/detector.h"

namespace motif::cli {

// Detector options shared by mine and listen.
struct DetectorOptions {
  double lambda_s = 0.5;
  int branching = 3;
  std::string epsilon = "auto";
  int k = 32;
  double exclusion_s = -1;
  std::string index = "lsh";
  std::string groups = "auto";
  double bound = 1.5;
  double window_s = 0;
  bool paper = false;
  bool keep_static = false;
  bool no_heading = false;
  std::string weights;
  std::uint64_t seed = 1;
  LshParams lsh;  // --lsh-* (0 / -1 = derived)
};
void AddDetectorOptions(CLI::App* cmd, DetectorOptions* opts);
// Builds a validated config (fps filled in later by the caller or the Miner).
Result<DetectorConfig> MakeDetectorConfig(const DetectorOptions& opts, double fps);

struct MineOptions {
  InputOptions input;
  DetectorOptions detector;
  std::string json;    // "" = none, "-" = stdout
  std::string events;  // JSON lines path
  std::string html;    // report page path (report.h), "" = none
  std::string html_flag = "--html";  // how errors name it
  std::string export_dir;  // BVH clips folder (export.h), "" = none
};
CLI::App* AddMineCommand(CLI::App& app, MineOptions* opts);
int RunMine(const MineOptions& opts);

}  // namespace motif::cli
