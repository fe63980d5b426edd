// SPDX-License-Identifier: MIT
#include "motif/motion/resample.h"

#include <cmath>

#include "motif/util/check.h"

namespace motif {

Clip Resample(const Clip& clip, double out_fps, double speed) {
  MOTIF_CHECK(out_fps > 0 && speed > 0 && clip.fps > 0, "Resample: rates must be positive");
  Clip out;
  out.skeleton = clip.skeleton;
  out.fps = out_fps;
  out.format = clip.format;
  out.channel_count = clip.channel_count;
  out.first_frame_number = clip.first_frame_number;
  const std::size_t n = clip.frame_count();
  if (n == 0) return out;
  const double step = speed * clip.fps / out_fps;  // source frames per output frame
  const auto count = static_cast<std::size_t>(std::floor(static_cast<double>(n - 1) / step)) + 1;
  const auto j = static_cast<std::size_t>(clip.skeleton.joint_count());
  out.root_positions.reserve(count);
  out.rotations.reserve(count * j);
  for (std::size_t k = 0; k < count; ++k) {
    const double u = static_cast<double>(k) * step;
    const auto a = std::min(static_cast<std::size_t>(u), n - 1);
    const std::size_t b = std::min(a + 1, n - 1);
    const float f = static_cast<float>(u - static_cast<double>(a));
    out.root_positions.push_back((1 - f) * clip.root_positions[a] + f * clip.root_positions[b]);
    for (std::size_t q = 0; q < j; ++q) {
      out.rotations.push_back(clip.rotations[a * j + q].slerp(f, clip.rotations[b * j + q]).normalized());
    }
  }
  return out;
}

}  // namespace motif
