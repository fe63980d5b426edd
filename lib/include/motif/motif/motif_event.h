// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>

#include "motif/index/neighbor_index.h"

namespace motif {

// What the Detector reports. Frames are stream frame ids; ranges are [start, end).
struct MotifEvent {
  enum class Type {
    kOnset,          // a move now playing repeats an earlier one: fired in the frame the path
                     // first reaches lambda (and once per new cycle of a periodic motion)
    kInstance,       // a finished occurrence: [start, end), with the earlier one it matched
    kGroupsUpdated,  // re-clustering changed group ids; `group` = number of groups
  };
  Type type = Type::kOnset;
  FrameId frame = 0;  // the frame in which the event fired
  double t = 0;       // that frame's stream time (s)
  int group = -1;     // motif group id (stable across re-clustering where possible)
  FrameId start = 0, end = 0;              // the current occurrence (onset: so far)
  FrameId match_start = 0, match_end = 0;  // the earlier occurrence it repeats
  std::int64_t instance = -1;              // kInstance: the instance id
  int cycle = 0;        // periodic motion: 1, 2, ... per cycle; 0 otherwise
  bool new_group = false;  // kOnset: the first recurrence of a new motif
  int changed = 0;      // kGroupsUpdated: instances whose group changed
};

const char* ToString(MotifEvent::Type type);

}  // namespace motif
