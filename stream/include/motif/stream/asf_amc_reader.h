// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "motif/motion/clip.h"
#include "motif/util/result.h"

namespace motif::stream {

// A parsed Acclaim ASF skeleton: per segment (root first, parents-first order) the motion
// layout (dof order) and the axis frame C, so that local rotation = C * R(dof) * C^-1.
struct AsfSkeleton {
  Skeleton skeleton;          // all segments, root first; offsets = length * direction * units
  std::vector<std::vector<int>> dofs;  // per segment: 0..2 = TX TY TZ, 3..5 = RX RY RZ, 6 = L
  std::vector<Eigen::Quaterniond> axis;  // per segment: C
  bool degrees = true;
  double length_scale = 1.0;  // :units length
  int dof_total = 0;          // numbers per AMC frame
};

Result<AsfSkeleton> ParseAsf(std::string_view text, const std::string& file_name);

// Parses an AMC motion against a skeleton. `fps` is stored in the Clip (AMC has none).
Result<Clip> ParseAmc(const AsfSkeleton& asf, std::string_view text, const std::string& file_name,
                      double fps);

// Finds the ASF for an AMC: the only .asf in the same folder, else an .asf whose stem is a
// prefix of the AMC's stem (the longest such); otherwise a kNotFound error naming the AMC.
Result<std::string> FindAsfFor(const std::string& amc_path);

// Reads an AMC with its ASF (`asf_path` empty = FindAsfFor) at `fps` (<= 0 = 120).
Result<Clip> ReadAsfAmc(const std::string& amc_path, const std::string& asf_path, double fps);

}  // namespace motif::stream
