// SPDX-License-Identifier: MIT
#pragma once

#include "motif/motion/clip.h"

namespace motif {

// Resamples a clip to `out_fps`, played at `speed` (2 = twice as fast, so half the frames):
// output frame k shows source time k * speed / out_fps; rotations by slerp, root positions
// linearly. The last source frame bounds the output. speed and out_fps must be > 0.
Clip Resample(const Clip& clip, double out_fps, double speed = 1.0);

}  // namespace motif
