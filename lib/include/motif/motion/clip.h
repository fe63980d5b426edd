// SPDX-License-Identifier: MIT
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "motif/motion/skeleton.h"

namespace motif {

// A motion clip, the common output of every reader: a skeleton, a frame rate, and per frame the
// root position (file units) and every joint's rotation relative to its parent as a unit
// quaternion. Rotations are stored frame-major: frame f, joint k at [f * joint_count + k].
struct Clip {
  Skeleton skeleton;
  double fps = 120.0;
  std::vector<Eigen::Vector3f> root_positions;
  std::vector<Eigen::Quaternionf> rotations;

  // Informational, filled by readers.
  std::string format;       // "bvh" or "asf/amc"
  int channel_count = 0;    // numbers per frame in the file (BVH channels, AMC dof values)
  int first_frame_number = 0;  // AMC frame number of the first frame (0 for BVH)

  std::size_t frame_count() const { return root_positions.size(); }
  double duration_seconds() const { return fps > 0 ? static_cast<double>(frame_count()) / fps : 0; }
  std::span<const Eigen::Quaternionf> Pose(std::size_t frame) const {
    const auto j = static_cast<std::size_t>(skeleton.joint_count());
    return {rotations.data() + frame * j, j};
  }
};

}  // namespace motif
