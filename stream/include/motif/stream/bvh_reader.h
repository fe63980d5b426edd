// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "motif/motion/clip.h"
#include "motif/motion/rotation.h"
#include "motif/util/result.h"

namespace motif::stream {

// Values of BvhChannels::kinds.
inline constexpr int kBvhXposition = 0;
inline constexpr int kBvhYposition = 1;
inline constexpr int kBvhZposition = 2;
inline constexpr int kBvhXrotation = 3;
inline constexpr int kBvhYrotation = 4;
inline constexpr int kBvhZrotation = 5;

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
//
// Conventions:
//  * Joints are stored in file order (depth-first, parents first); every ROOT has parent -1.
//    End Sites go to Skeleton::end_site_parents/offsets, not to the joints.
//  * Rotation of a joint = IntrinsicEuler over its rotation channels in the listed order
//    (R = R_first * R_second * R_third), degrees; identity if it has none. Position channels
//    may sit anywhere among them and do not affect the order.
//  * Clip::root_positions: the first ROOT's OFFSET with every component that has a position
//    channel *replaced* by that channel's value (bvh11 semantics; the CMU and Bandai-Namco
//    files confirm replace, not add). A first ROOT without position channels gives its OFFSET
//    on every frame. Note that Bandai-Namco's first ROOT (joint_Root) is nearly static: the
//    walking translation is on its child Hips, whose position channels are not stored.
//  * fps = 1 / Frame Time. Exactly Frames x channel_count numbers must follow, in any line
//    layout; fewer is a "truncated" error, more is a Frames-count mismatch.
//  * Keywords and channel names are matched case-insensitively; "End Site"/"End site",
//    "ROOT Hips {" on one line, "Hips{", "Frames:\t3", "Frames:3" and "Frame Time:0.1" work.
//    Joint names may contain spaces if written on one line ("JOINT Bip01 L Thigh").
//  * Frames: N > 0 with no channels at all is rejected (nothing bounds the clip size), and so
//    is a clip of more than 2^28 rotations (kUnsupported). Values must fit a float.
// Every malformed input gives an Error (kParse) with the 1-based line; never partial data.
Result<Clip> ParseBvh(std::string_view text, const std::string& file_name);

// Parses only the HIERARCHY section (up to MOTION or the end).
Result<BvhHierarchy> ParseBvhHierarchy(std::string_view text, const std::string& file_name);

// Decodes one motion line's values into the root position and per-joint rotations (unit
// quaternions, appended to `rotations`). `values.size()` must equal channel_count.
// `root_position` may be null.
void DecodeBvhFrame(const BvhHierarchy& hierarchy, const double* values,
                    Eigen::Vector3f* root_position, std::vector<Eigen::Quaternionf>* rotations);

// Reads and parses a .bvh file; errors name `path`.
Result<Clip> ReadBvhFile(const std::string& path);

}  // namespace motif::stream
