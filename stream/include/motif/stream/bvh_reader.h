// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "motif/motion/clip.h"
#include "motif/motion/rotation.h"
#include "motif/util/result.h"

namespace motif::stream {

// One joint's channel layout in a BVH hierarchy.
struct BvhChannels {
  int first = 0;  // index of the joint's first value in a motion line
  int count = 0;  // 0..6
  // For each channel: 0..2 = X/Y/Z position, 3..5 = X/Y/Z rotation.
  std::vector<int> kinds;
};

// The HIERARCHY part of a BVH file: skeleton plus per-joint channel layout. Also used for
// Axis-Neuron-style live BVH lines, which carry one motion line per datagram.
struct BvhHierarchy {
  Skeleton skeleton;
  std::vector<BvhChannels> channels;  // per joint
  int channel_count = 0;
  int first_root = 0;  // joint whose position channels give Clip::root_positions
};

// Parses a whole BVH text (tokenised, any per-joint channel order, 0/3/6 channels on any joint,
// several ROOTs, End Site, CRLF/tabs, locale-independent numbers). `file_name` is used in errors.
// Non-root position channels are parsed and validated but not stored (Clip keeps the root only).
Result<Clip> ParseBvh(std::string_view text, const std::string& file_name);

// Parses only the HIERARCHY section (up to MOTION or the end).
Result<BvhHierarchy> ParseBvhHierarchy(std::string_view text, const std::string& file_name);

// Decodes one motion line's values into the root position and per-joint rotations (unit
// quaternions, appended to `rotations`). `values.size()` must equal channel_count.
void DecodeBvhFrame(const BvhHierarchy& hierarchy, const double* values,
                    Eigen::Vector3f* root_position, std::vector<Eigen::Quaternionf>* rotations);

Result<Clip> ReadBvhFile(const std::string& path);

}  // namespace motif::stream
