// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace motif {

// A joint hierarchy. Joints are stored parents-first (parent index < child index); roots have
// parent -1. Offsets are rest translations relative to the parent, in file units.
struct Skeleton {
  std::vector<std::string> names;
  std::vector<int> parents;
  std::vector<Eigen::Vector3f> offsets;
  // Leaf markers without rotation (BVH "End Site"), kept for completeness: parent joint + offset.
  std::vector<int> end_site_parents;
  std::vector<Eigen::Vector3f> end_site_offsets;

  int joint_count() const { return static_cast<int>(names.size()); }
  // Index of the joint named `name` (exact match), or -1.
  int Find(const std::string& name) const;
  // Validates sizes and parents-first order; false on a malformed description.
  bool IsValid() const;

  bool operator==(const Skeleton&) const = default;
};

}  // namespace motif
