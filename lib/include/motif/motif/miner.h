// SPDX-License-Identifier: MIT
#pragma once

#include <span>
#include <string>
#include <vector>

#include "motif/motif/detector.h"
#include "motif/motion/clip.h"
#include "motif/util/result.h"

namespace motif {

// One found occurrence, located in its input: frames [start, end) of input `input` (0-based),
// [global_start, global_end) of the concatenated stream, and seconds within the input.
struct MinedInstance {
  std::int64_t id = -1;  // the occurrence id of the events
  int input = 0;
  FrameId start = 0, end = 0;
  FrameId global_start = 0, global_end = 0;
  double start_s = 0, end_s = 0;
  double distance = 0;  // mean D to the exemplar along the alignment, units of eps
  double score = 0;     // 1 - distance / bound, in [0, 1]
};

struct MinedGroup {
  int id = 0;
  int rank = 0;  // 1 = most significant
  double total_s = 0;
  double duration_s = 0;      // canonical duration: the exemplar's
  double mean_score = 0;
  double significance = 0;    // (occurrences - 1) x duration_s x mean_score: the rank rule
  std::int64_t exemplar = -1; // occurrence the exemplar was taken from (-1 if it left the result)
  FrameId exemplar_start = 0, exemplar_end = 0;  // the exemplar's frames (global)
  std::vector<MinedInstance> instances;  // by start
};

struct MineResult {
  std::vector<MinedGroup> groups;  // sorted by rank
  std::vector<FrameId> first_frames;  // global id of each input's first frame
  std::vector<FrameId> input_frames;  // frames per input (after resampling)
  FrameId frames = 0;
  double fps = 0;
  double epsilon = 0;
  DetectorStats stats;
};

// Offline mining: runs the Detector over several clips as one stream (the paper concatenates
// clips), with a discontinuity between inputs, then re-clusters. With epsilon = 0 the radius is
// estimated over all inputs (the paper's mu - 2 sigma on the whole database). Inputs must share
// the weighted joints (same rig); clips at another frame rate are resampled to the first's.
// Groups are ranked by significance (repetitions beyond the first x duration x mean score), then
// by id; `config.groups` > 0 keeps that many. `events` (optional)
// receives every event in stream order.
Result<MineResult> Mine(std::span<const Clip> clips, DetectorConfig config,
                        std::vector<MotifEvent>* events = nullptr);

}  // namespace motif
