// SPDX-License-Identifier: MIT
#include "motif/motion/skeleton.h"

namespace motif {

int Skeleton::Find(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  return -1;
}

bool Skeleton::IsValid() const {
  if (parents.size() != names.size() || offsets.size() != names.size()) return false;
  if (end_site_parents.size() != end_site_offsets.size()) return false;
  for (std::size_t i = 0; i < parents.size(); ++i) {
    if (parents[i] < -1 || parents[i] >= static_cast<int>(i)) return false;
  }
  for (int p : end_site_parents) {
    if (p < 0 || p >= joint_count()) return false;
  }
  return true;
}

}  // namespace motif
