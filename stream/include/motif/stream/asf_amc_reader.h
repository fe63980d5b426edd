// SPDX-License-Identifier: MIT
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "motif/motion/clip.h"
#include "motif/util/result.h"

namespace motif::stream {

// Values of AsfSkeleton::dofs.
inline constexpr int kAsfTx = 0;
inline constexpr int kAsfTy = 1;
inline constexpr int kAsfTz = 2;
inline constexpr int kAsfRx = 3;
inline constexpr int kAsfRy = 4;
inline constexpr int kAsfRz = 5;
inline constexpr int kAsfL = 6;  // bone length dof (parsed, takes a value slot, not stored)

// A parsed Acclaim ASF skeleton: per segment (root first, parents-first order) the motion
// layout (dof order) and the axis frame C, so that local rotation = C * R(dof) * C^-1.
struct AsfSkeleton {
  // All segments, root first, in depth-first order following the :hierarchy lines. Names as
  // written. offsets[j] = the parent bone's direction * length (file units, no :units length
  // scaling); zero for the root and its children. Every leaf bone also gets an end site at
  // its own direction * length, so that hand, foot and head tips are available.
  Skeleton skeleton;
  std::vector<std::vector<int>> dofs;    // per segment: 0..2 = TX TY TZ, 3..5 = RX RY RZ, 6 = L
  std::vector<Eigen::Quaterniond> axis;  // per segment: C
  bool degrees = true;        // :units angle (the AMC header :DEGREES/:RADIANS overrides it)
  double length_scale = 1.0;  // :units length
  double mass_scale = 1.0;    // :units mass
  int dof_total = 0;          // numbers per AMC frame
  std::string name;           // :name
  std::string version;        // :version
  std::string documentation;  // :documentation, lines joined by '\n', comments removed
  Eigen::Vector3d root_position = Eigen::Vector3d::Zero();  // :root position (file units)
};

// Parses an ASF text. `file_name` is used in errors.
//
// Conventions:
//  * Tokenised except for :hierarchy (one "parent child child ..." per line) and the free text
//    of :version, :name and :documentation (which ends at the next line starting with ':').
//    '#' starts a comment to the end of the line anywhere; ',', '(' and ')' are whitespace.
//  * Keywords, dof names and segment names match case-insensitively ("root" is the root).
//  * C = ExtrinsicEuler(axis order letters, axis angles), i.e. the i-th angle is about the i-th
//    letter's axis, applied about fixed axes in that order; the root's C comes from
//    `:root axis` + `orientation`. Angles follow `:units angle` (default deg).
//  * Root dofs = the `order` tokens (TX TY TZ RX RY RZ in any interleaving); a bone's dofs =
//    its `dof` tokens (rx ry rz tx ty tz l). A dof listed twice in one segment is an error.
//  * Unknown sections are skipped, and so are unknown keys in :units, :root and bone blocks
//    (to the end of their line), e.g. `bodymass`; `limits` are checked for count, not stored.
//  * Errors: empty text, missing :root or :bonedata, a bone without name, a duplicate name,
//    an unknown name in :hierarchy, a child listed twice, a segment not reachable from root.
Result<AsfSkeleton> ParseAsf(std::string_view text, const std::string& file_name);

// Parses an AMC motion against a skeleton. `fps` is stored in the Clip (AMC has none);
// fps <= 0 means 120, a non-finite fps is an error.
//
// Conventions:
//  * '#' lines are comments (the first line is one, often a non-UTF-8 Windows path). Lines
//    starting with ':' before the first frame are header lines; :DEGREES / :RADIANS there
//    decide the angle unit of the motion values, overriding the ASF's `angle` (absent: the
//    ASF's unit). Other header lines (e.g. :FULLY-SPECIFIED) are ignored.
//  * A frame is an integer alone on its line, then one line per segment with dof:
//    `name v1 v2 ...` with exactly that segment's dof count of values, in its dof order.
//    The first frame may have any number (Clip::first_frame_number); each later frame number
//    must be the previous one plus 1. A segment name that is an integer is not supported.
//  * Each frame must contain every segment with dof exactly once, in any order; a segment
//    without dof may appear with no values. Segments without rotation dofs get identity.
//  * Rotation of a segment = C * M * C^-1, M = ExtrinsicEuler(its rotation dofs in dof order,
//    values); stored normalized as float. Root position = its TX TY TZ values (file units);
//    a translation the root's `order` lacks comes from `:root position`. Bone tx/ty/tz/l
//    values are validated and dropped.
//  * Every malformed input gives an Error (kParse) with the 1-based line; never partial data.
//    Values must fit a float. More than 2^28 rotations is kUnsupported.
Result<Clip> ParseAmc(const AsfSkeleton& asf, std::string_view text, const std::string& file_name,
                      double fps);

// Finds the ASF for an AMC: the only .asf (any case) in the same folder, else an .asf whose
// stem is a case-insensitive prefix of the AMC's stem (the longest such, e.g. 05_01.amc ->
// 05.asf, charleston1.amc -> charleston.asf); otherwise a kNotFound error naming the AMC.
Result<std::string> FindAsfFor(const std::string& amc_path);

// Reads an AMC with its ASF (`asf_path` empty = FindAsfFor) at `fps` (<= 0 = 120).
// Errors name the file they occur in.
Result<Clip> ReadAsfAmc(const std::string& amc_path, const std::string& asf_path, double fps);

}  // namespace motif::stream
