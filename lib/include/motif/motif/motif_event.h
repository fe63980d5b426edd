// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

#include "motif/motion/frame_id.h"

namespace motif {

// What the Detector reports. Frames are 0-based stream frame ids; ranges are [start, end).
// The occurrences of the final result are exactly what the kInstance and kRetracted events leave:
// the last kInstance of each id that no kRetracted removed (a consumer can rebuild it).
struct MotifEvent {
  enum class Type {
    kOnset,          // a move now playing repeats an earlier one: fired in the frame the path
                     // first reaches lambda (and once per new cycle of a periodic motion)
    kInstance,       // an occurrence, new or changed (bounds, group or score), by `instance` id
    kRetracted,      // occurrence `instance` is gone (a duplicate of another one after a merge)
    kGroupsUpdated,  // consolidation finished; `group` = number of groups, `changed` = moves
  };
  Type type = Type::kOnset;
  FrameId frame = 0;  // the frame in which the event fired
  double t = 0;       // that frame's stream time (s)
  int group = -1;     // motif group id (stable across consolidation where possible)
  FrameId start = 0, end = 0;              // the current occurrence (onset: so far)
  FrameId match_start = 0, match_end = 0;  // the earlier segment the path matched
  std::int64_t instance = -1;              // kInstance, kRetracted: the occurrence id
  int cycle = 0;        // periodic motion: 1, 2, ... per cycle; 0 otherwise
  bool new_group = false;  // kOnset: the first recurrence of a new motif
  int changed = 0;      // kGroupsUpdated: occurrences whose group changed
  float distance = 0;   // kInstance: mean D to the exemplar along the alignment, units of eps
  float score = 0;      // kInstance: 1 - distance / bound, in [0, 1]
};

const char* ToString(MotifEvent::Type type);

}  // namespace motif
