// SPDX-License-Identifier: MIT
#include "motif/stream/asf_amc_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include "motif/motion/rotation.h"
#include "motif/stream/motion_file.h"
#include "motif/stream/text_scanner.h"

namespace motif::stream {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr int kMaxSegmentDofs = 7;  // tx ty tz rx ry rz l, each at most once
constexpr std::size_t kMaxRotations = std::size_t{1} << 28;  // same bound as the BVH reader
constexpr double kDefaultFps = 120.0;


// rx ry rz tx ty tz l (any case) -> kAsf* code, else -1.
int DofCode(std::string_view tok) {
  if (tok.size() == 1) return LowerAscii(tok[0]) == 'l' ? kAsfL : -1;
  if (tok.size() != 2) return -1;
  const char kind = LowerAscii(tok[0]);
  const char axis = LowerAscii(tok[1]);
  if (axis < 'x' || axis > 'z') return -1;
  const int offset = axis - 'x';
  if (kind == 't') return kAsfTx + offset;
  if (kind == 'r') return kAsfRx + offset;
  return -1;
}

const char* DofName(int code) {
  static constexpr const char* kNames[] = {"tx", "ty", "tz", "rx", "ry", "rz", "l"};
  return (code >= 0 && code <= kAsfL) ? kNames[code] : "?";
}

// "XYZ", "zyx", ... -> three axes.
std::optional<std::array<Axis, 3>> ParseAxisOrder(std::string_view tok) {
  if (tok.size() != 3) return std::nullopt;
  std::array<Axis, 3> axes{};
  for (std::size_t i = 0; i < 3; ++i) {
    const char c = LowerAscii(tok[i]);
    if (c < 'x' || c > 'z') return std::nullopt;
    axes[i] = static_cast<Axis>(c - 'x');
  }
  return axes;
}

bool IsLimitValue(std::string_view tok) {
  // Acclaim limits may be unbounded: "(-inf inf)".
  return ParseDouble(tok).has_value() || EqualsIgnoreCase(tok, "inf") || EqualsIgnoreCase(tok, "-inf") ||
         EqualsIgnoreCase(tok, "+inf");
}

// ---------------------------------------------------------------------------------------------
// ASF

// The ASF with comments and the Acclaim "whitespace" characters ',', '(' and ')' blanked out,
// newlines kept, so that TextScanner sees plain tokens and line numbers stay right. ASF files
// are small: one copy is cheaper than per-token special cases.
std::string CleanAsf(std::string_view text) {
  std::string out(text);
  bool comment = false;
  for (char& c : out) {
    if (c == '\n') {
      comment = false;
    } else if (comment || c == '#') {
      comment = true;
      c = ' ';
    } else if (c == ',' || c == '(' || c == ')') {
      c = ' ';
    }
  }
  return out;
}

struct AsfBone {
  std::string name;
  int line = 0;  // of `begin`
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  double length = 0;
  std::array<Axis, 3> axis_order{Axis::kX, Axis::kY, Axis::kZ};
  std::array<double, 3> axis_angles{};  // in the file's angle unit
  std::vector<int> dofs;
};

class AsfParser {
 public:
  AsfParser(std::string_view text, const std::string& file_name)
      : text_(text), clean_(CleanAsf(text)), s_(clean_, file_name) {}

  Result<AsfSkeleton> Parse();

 private:
  std::optional<Error> ParseUnits();
  std::optional<Error> ParseRoot();
  std::optional<Error> ParseBones();
  std::optional<Error> ParseHierarchy();
  std::optional<Error> ReadDoubles(std::span<double> out, std::string_view what);
  std::optional<Error> ReadDofList(std::vector<int>* dofs, bool root, std::string_view owner);
  // Skips the free text up to the next line that starts with ':'; returns it.
  std::string SkipFreeText();
  // The caller's text for a range of clean_: free text keeps its ',', '(' and ')'; a comment
  // is cut off.
  std::string Original(std::string_view clean_range) const;
  bool AtSectionEnd();
  // An unknown key that starts a line is skipped with the rest of its line (other ASF dialects
  // add keys such as bodymass); one in the middle of a line is an error (e.g. a typo in a dof
  // list), so that nothing is dropped silently.
  std::optional<Error> SkipUnknownKey(bool line_start, std::string_view key,
                                      std::string_view where);
  // Segment index for a name: 0 = root, 1.. = bones in :bonedata order; -1 if unknown.
  int Lookup(std::string_view name) const;

  std::string_view text_;  // as given
  std::string clean_;      // comments and Acclaim whitespace blanked, same length as text_
  TextScanner s_;

  AsfSkeleton out_;
  bool have_root_ = false;
  bool have_bones_ = false;
  bool have_hierarchy_ = false;
  std::vector<int> root_dofs_;
  std::array<Axis, 3> root_axis_order_{Axis::kX, Axis::kY, Axis::kZ};
  std::array<double, 3> root_orientation_{};
  std::vector<AsfBone> bones_;
  std::unordered_map<std::string, int> bone_index_;  // lower-case name -> segment index
  std::vector<int> parent_;                          // per segment, -1 = none yet
  std::vector<int> parent_line_;                     // :hierarchy line that set parent_
  std::vector<std::vector<int>> children_;           // per segment, in :hierarchy order
};

bool AsfParser::AtSectionEnd() {
  const auto tok = s_.Peek();
  return !tok || tok->front() == ':';
}

std::optional<Error> AsfParser::SkipUnknownKey(bool line_start, std::string_view key,
                                               std::string_view where) {
  if (!line_start) {
    return s_.Fail("unexpected " + Quote(key) + " in " + std::string(where));
  }
  s_.SkipLine();
  return std::nullopt;
}

int AsfParser::Lookup(std::string_view name) const {
  if (EqualsIgnoreCase(name, "root")) return 0;
  const auto it = bone_index_.find(ToLower(name));
  return it == bone_index_.end() ? -1 : it->second;
}

std::optional<Error> AsfParser::ReadDoubles(std::span<double> out, std::string_view what) {
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto tok = s_.Next();
    if (!tok) {
      return s_.Fail("expected " + std::to_string(out.size()) + " numbers after " +
                     std::string(what) + ", got " + std::to_string(i) + " before the end of file");
    }
    const auto v = ParseDouble(*tok);
    if (!v) {
      return s_.Fail("expected " + std::to_string(out.size()) + " numbers after " +
                     std::string(what) + ", got " + Quote(*tok) + NumberProblem(*tok));
    }
    out[i] = *v;
  }
  return std::nullopt;
}

std::optional<Error> AsfParser::ReadDofList(std::vector<int>* dofs, bool root,
                                            std::string_view owner) {
  const int first_line = s_.line();
  dofs->clear();
  while (const auto tok = s_.Peek()) {
    const int code = DofCode(*tok);
    if (code < 0 || (root && code == kAsfL)) break;
    s_.Next();
    if (std::find(dofs->begin(), dofs->end(), code) != dofs->end()) {
      return s_.Fail("dof " + Quote(*tok) + " listed twice for " + std::string(owner));
    }
    dofs->push_back(code);
  }
  if (dofs->empty()) {
    const auto tok = s_.Peek();
    return s_.FailAt(first_line, std::string("expected ") +
                                     (root ? "root order tokens (TX TY TZ RX RY RZ)"
                                           : "dof names (rx ry rz tx ty tz l)") +
                                     " for " + std::string(owner) + ", got " +
                                     (tok ? Quote(*tok) : std::string("end of file")));
  }
  return std::nullopt;
}

std::string AsfParser::Original(std::string_view clean_range) const {
  const auto offset = static_cast<std::size_t>(clean_range.data() - clean_.data());
  std::string_view v = text_.substr(offset, clean_range.size());
  v = v.substr(0, v.find('#'));
  while (!v.empty() && (v.back() == ' ' || v.back() == '\t' || v.back() == '\r')) {
    v.remove_suffix(1);
  }
  return std::string(v);
}

std::string AsfParser::SkipFreeText() {
  std::string text = Original(s_.RestOfLine());
  while (true) {
    if (!s_.NextIsOnNewLine()) break;  // end of file
    const auto tok = s_.Peek();
    if (!tok || tok->front() == ':') break;
    s_.Next();
    const std::string_view rest = s_.RestOfLine();
    const char* end = rest.empty() ? tok->data() + tok->size() : rest.data() + rest.size();
    if (!text.empty()) text += '\n';
    text += Original({tok->data(), static_cast<std::size_t>(end - tok->data())});
  }
  return text;
}

std::optional<Error> AsfParser::ParseUnits() {
  while (!AtSectionEnd()) {
    const bool line_start = s_.NextIsOnNewLine();
    const std::string_view key = *s_.Next();
    if (EqualsIgnoreCase(key, "mass") || EqualsIgnoreCase(key, "length")) {
      double v = 0;
      if (auto err = ReadDoubles({&v, 1}, Quote(key))) return err;
      if (!(v > 0)) return s_.Fail(Quote(key) + " must be positive, got " + std::to_string(v));
      (EqualsIgnoreCase(key, "mass") ? out_.mass_scale : out_.length_scale) = v;
    } else if (EqualsIgnoreCase(key, "angle")) {
      const auto unit = s_.Next();
      if (unit &&
          (EqualsIgnoreCase(*unit, "deg") || EqualsIgnoreCase(*unit, "degree") || EqualsIgnoreCase(*unit, "degrees"))) {
        out_.degrees = true;
      } else if (unit &&
                 (EqualsIgnoreCase(*unit, "rad") || EqualsIgnoreCase(*unit, "radian") || EqualsIgnoreCase(*unit, "radians"))) {
        out_.degrees = false;
      } else {
        return s_.Fail("expected 'deg' or 'rad' after 'angle', got " +
                       (unit ? Quote(*unit) : std::string("end of file")));
      }
    } else if (auto err = SkipUnknownKey(line_start, key, ":units")) {
      return err;
    }
  }
  return std::nullopt;
}

std::optional<Error> AsfParser::ParseRoot() {
  while (!AtSectionEnd()) {
    const bool line_start = s_.NextIsOnNewLine();
    const std::string_view key = *s_.Next();
    if (EqualsIgnoreCase(key, "order")) {
      if (auto err = ReadDofList(&root_dofs_, /*root=*/true, "the root")) return err;
    } else if (EqualsIgnoreCase(key, "axis")) {
      const auto tok = s_.Next();
      const auto order = tok ? ParseAxisOrder(*tok) : std::nullopt;
      if (!order) {
        return s_.Fail("expected an axis order such as XYZ after the root's 'axis', got " +
                       (tok ? Quote(*tok) : std::string("end of file")));
      }
      root_axis_order_ = *order;
    } else if (EqualsIgnoreCase(key, "position")) {
      std::array<double, 3> p{};
      if (auto err = ReadDoubles(p, "the root's 'position'")) return err;
      out_.root_position = Eigen::Vector3d(p[0], p[1], p[2]);
    } else if (EqualsIgnoreCase(key, "orientation")) {
      if (auto err = ReadDoubles(root_orientation_, "the root's 'orientation'")) return err;
    } else if (auto err = SkipUnknownKey(line_start, key, ":root")) {
      return err;
    }
  }
  return std::nullopt;
}

std::optional<Error> AsfParser::ParseBones() {
  while (!AtSectionEnd()) {
    const std::string_view begin = *s_.Next();
    if (!EqualsIgnoreCase(begin, "begin")) {
      return s_.Fail("expected 'begin' of a bone block in :bonedata, got " + Quote(begin));
    }
    AsfBone bone;
    bone.line = s_.line();
    bool closed = false;
    bool have_dofs = false;
    while (true) {
      const bool line_start = s_.NextIsOnNewLine();
      const auto tok = s_.Next();
      if (!tok) break;
      const std::string_view key = *tok;
      if (EqualsIgnoreCase(key, "end")) {
        closed = true;
        break;
      }
      if (key.front() == ':') {
        return s_.Fail("bone block that begins on line " + std::to_string(bone.line) +
                       " is not closed: expected 'end' before " + Quote(key));
      }
      const std::string owner = bone.name.empty()
                                    ? "the bone that begins on line " + std::to_string(bone.line)
                                    : "bone " + Quote(bone.name);
      if (EqualsIgnoreCase(key, "id")) {
        const auto id = s_.Next();
        if (!id || !ParseInt(*id)) {
          return s_.Fail("expected an integer after 'id', got " +
                         (id ? Quote(*id) : std::string("end of file")));
        }
      } else if (EqualsIgnoreCase(key, "name")) {
        const auto name = s_.Next();
        if (!name || EqualsIgnoreCase(*name, "end") || name->front() == ':') {
          return s_.Fail("expected a bone name after 'name', got " +
                         (name ? Quote(*name) : std::string("end of file")));
        }
        bone.name = std::string(*name);
      } else if (EqualsIgnoreCase(key, "direction")) {
        std::array<double, 3> d{};
        if (auto err = ReadDoubles(d, "'direction' of " + owner)) return err;
        bone.direction = Eigen::Vector3d(d[0], d[1], d[2]);
      } else if (EqualsIgnoreCase(key, "length")) {
        if (auto err = ReadDoubles({&bone.length, 1}, "'length' of " + owner)) return err;
      } else if (EqualsIgnoreCase(key, "axis")) {
        if (auto err = ReadDoubles(bone.axis_angles, "'axis' of " + owner)) return err;
        const auto order_tok = s_.Next();
        const auto order = order_tok ? ParseAxisOrder(*order_tok) : std::nullopt;
        if (!order) {
          return s_.Fail("expected an axis order such as XYZ after the 3 'axis' angles of " +
                         owner + ", got " +
                         (order_tok ? Quote(*order_tok) : std::string("end of file")));
        }
        bone.axis_order = *order;
      } else if (EqualsIgnoreCase(key, "dof")) {
        if (auto err = ReadDofList(&bone.dofs, /*root=*/false, owner)) return err;
        have_dofs = true;
      } else if (EqualsIgnoreCase(key, "limits")) {
        const int line = s_.line();
        std::size_t count = 0;
        while (const auto v = s_.Peek()) {
          if (!IsLimitValue(*v)) break;
          s_.Next();
          ++count;
        }
        // One (lo hi) pair per dof; limits are not used, but a wrong count means misparsing.
        if (count % 2 != 0 || count == 0 || (have_dofs && count != 2 * bone.dofs.size())) {
          return s_.FailAt(line, "expected " +
                                     (have_dofs ? std::to_string(bone.dofs.size())
                                                : std::string("one or more")) +
                                     " (min max) pairs after 'limits' of " + owner + ", got " +
                                     std::to_string(count) + " numbers");
        }
      } else if (auto err = SkipUnknownKey(line_start, key, owner)) {
        return err;  // (bodymass, cofmass, ... are skipped)
      }
    }
    if (!closed) {
      return s_.FailAt(bone.line,
                       "bone block is not closed: expected 'end' before the end of file");
    }
    if (bone.name.empty()) return s_.FailAt(bone.line, "bone block without a 'name'");
    if ((bone.direction * bone.length).cwiseAbs().maxCoeff() > std::numeric_limits<float>::max()) {
      return s_.FailAt(bone.line, "bone " + Quote(bone.name) + " is too long to store as float");
    }
    const std::string lower = ToLower(bone.name);
    if (lower == "root") {
      return s_.FailAt(bone.line, "a bone may not be named 'root' (the name of the :root segment)");
    }
    const int index = static_cast<int>(bones_.size()) + 1;
    const auto [it, inserted] = bone_index_.emplace(lower, index);
    if (!inserted) {
      return s_.FailAt(
          bone.line, "bone " + Quote(bone.name) + " is defined twice (first in the block on line " +
                         std::to_string(bones_[static_cast<std::size_t>(it->second - 1)].line) +
                         ")");
    }
    bones_.push_back(std::move(bone));
  }
  return std::nullopt;
}

std::optional<Error> AsfParser::ParseHierarchy() {
  const std::size_t segments = bones_.size() + 1;
  parent_.assign(segments, -1);
  parent_line_.assign(segments, 0);
  children_.assign(segments, {});
  const auto begin = s_.Next();
  if (!begin || !EqualsIgnoreCase(*begin, "begin")) {
    return s_.Fail("expected 'begin' after ':hierarchy', got " +
                   (begin ? Quote(*begin) : std::string("end of file")));
  }
  while (true) {
    const auto tok = s_.Next();
    if (!tok || tok->front() == ':') {
      return s_.Fail("':hierarchy' is not closed: expected 'end' before " +
                     (tok ? Quote(*tok) : std::string("the end of file")));
    }
    if (EqualsIgnoreCase(*tok, "end")) break;
    const int line = s_.line();
    const int parent = Lookup(*tok);
    if (parent < 0) {
      return s_.Fail("unknown segment " + Quote(*tok) + " in :hierarchy (not in :bonedata)");
    }
    // Line-oriented: the children are the other tokens of this line.
    while (!s_.NextIsOnNewLine() && !s_.AtEnd()) {
      const std::string_view name = *s_.Next();
      const int child = Lookup(name);
      if (child < 0) {
        return s_.Fail("unknown segment " + Quote(name) + " in :hierarchy (not in :bonedata)");
      }
      if (child == 0) return s_.Fail("the root cannot be the child of " + Quote(*tok));
      if (child == parent) return s_.Fail("segment " + Quote(name) + " is listed as its own child");
      const auto c = static_cast<std::size_t>(child);
      if (parent_[c] >= 0) {
        return s_.Fail("segment " + Quote(name) + " is listed twice as a child (first on line " +
                       std::to_string(parent_line_[c]) + ")");
      }
      parent_[c] = parent;
      parent_line_[c] = line;
      children_[static_cast<std::size_t>(parent)].push_back(child);
    }
  }
  return std::nullopt;
}

Result<AsfSkeleton> AsfParser::Parse() {
  if (s_.AtEnd()) return Error{ErrorCode::kParse, "empty ASF file", s_.file(), 0};
  while (const auto tok = s_.Next()) {
    const std::string_view key = *tok;
    if (key.front() != ':') {
      return s_.Fail("expected a section keyword such as ':root' or ':bonedata', got " +
                     Quote(key));
    }
    std::optional<Error> err;
    if (EqualsIgnoreCase(key, ":version")) {
      out_.version = Original(s_.RestOfLine());
    } else if (EqualsIgnoreCase(key, ":name")) {
      out_.name = Original(s_.RestOfLine());
    } else if (EqualsIgnoreCase(key, ":units")) {
      err = ParseUnits();
    } else if (EqualsIgnoreCase(key, ":documentation")) {
      out_.documentation = SkipFreeText();
    } else if (EqualsIgnoreCase(key, ":root")) {
      if (have_root_) return s_.Fail("second ':root' section");
      have_root_ = true;
      err = ParseRoot();
    } else if (EqualsIgnoreCase(key, ":bonedata")) {
      if (have_bones_) return s_.Fail("second ':bonedata' section");
      have_bones_ = true;
      err = ParseBones();
    } else if (EqualsIgnoreCase(key, ":hierarchy")) {
      if (have_hierarchy_) return s_.Fail("second ':hierarchy' section");
      if (!have_bones_) return s_.Fail("':hierarchy' before ':bonedata'");
      have_hierarchy_ = true;
      err = ParseHierarchy();
    } else {
      SkipFreeText();  // unknown section (e.g. :skin): tolerated
    }
    if (err) return *std::move(err);
  }
  if (!have_root_) return Error{ErrorCode::kParse, "missing ':root' section", s_.file(), 0};
  if (!have_bones_) return Error{ErrorCode::kParse, "missing ':bonedata' section", s_.file(), 0};
  const std::size_t segments = bones_.size() + 1;
  if (!have_hierarchy_) {
    parent_.assign(segments, -1);
    children_.assign(segments, {});
  }

  // Depth-first from the root, children in :hierarchy order; iterative (deep chains are legal).
  std::vector<int> order;
  order.reserve(segments);
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int seg = stack.back();
    stack.pop_back();
    order.push_back(seg);
    const auto& kids = children_[static_cast<std::size_t>(seg)];
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
  }
  if (order.size() != segments) {
    std::vector<bool> reached(segments, false);
    for (int seg : order) reached[static_cast<std::size_t>(seg)] = true;
    for (std::size_t b = 0; b < bones_.size(); ++b) {
      if (!reached[b + 1]) {
        return s_.FailAt(bones_[b].line, "bone " + Quote(bones_[b].name) +
                                             " is not reachable from the root in :hierarchy" +
                                             (have_hierarchy_ ? "" : " (no ':hierarchy' section)"));
      }
    }
  }

  std::vector<int> new_index(segments, -1);
  for (std::size_t k = 0; k < order.size(); ++k) {
    new_index[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
  }
  const double angle_scale = out_.degrees ? kDegToRad : 1.0;
  Skeleton& sk = out_.skeleton;
  sk.names.reserve(segments);
  sk.parents.reserve(segments);
  sk.offsets.reserve(segments);
  out_.dofs.reserve(segments);
  out_.axis.reserve(segments);
  for (int seg : order) {
    const auto s = static_cast<std::size_t>(seg);
    const int parent = parent_[s];
    sk.parents.push_back(parent < 0 ? -1 : new_index[static_cast<std::size_t>(parent)]);
    Eigen::Vector3f offset = Eigen::Vector3f::Zero();
    if (parent > 0) {
      const AsfBone& pb = bones_[static_cast<std::size_t>(parent - 1)];
      offset = (pb.direction * pb.length).cast<float>();
    }
    sk.offsets.push_back(offset);
    std::array<double, 3> radians{};
    if (seg == 0) {
      sk.names.emplace_back("root");
      out_.dofs.push_back(root_dofs_);
      for (std::size_t i = 0; i < 3; ++i) radians[i] = root_orientation_[i] * angle_scale;
      out_.axis.push_back(ExtrinsicEuler(root_axis_order_, radians));
    } else {
      const AsfBone& bone = bones_[s - 1];
      sk.names.push_back(bone.name);
      out_.dofs.push_back(bone.dofs);
      for (std::size_t i = 0; i < 3; ++i) radians[i] = bone.axis_angles[i] * angle_scale;
      out_.axis.push_back(ExtrinsicEuler(bone.axis_order, radians));
      if (children_[s].empty()) {
        sk.end_site_parents.push_back(new_index[s]);
        sk.end_site_offsets.push_back((bone.direction * bone.length).cast<float>());
      }
    }
    out_.dof_total += static_cast<int>(out_.dofs.back().size());
  }
  return std::move(out_);
}

// ---------------------------------------------------------------------------------------------
// AMC

// Text after '#' is a comment. Returns the token with any comment part cut off (skipping the
// rest of the line), or nullopt if the token is all comment.
std::optional<std::string_view> CutComment(TextScanner& s, std::string_view tok) {
  const std::size_t hash = tok.find('#');
  if (hash == std::string_view::npos) return tok;
  s.SkipLine();
  if (hash == 0) return std::nullopt;
  return tok.substr(0, hash);
}

// First token of the next line that is not blank or a comment.
std::optional<std::string_view> NextLineStart(TextScanner& s) {
  while (const auto tok = s.Next()) {
    if (const auto cut = CutComment(s, *tok)) return cut;
  }
  return std::nullopt;
}

// Next token on the current line, or nullopt when the line (up to any comment) is done.
std::optional<std::string_view> NextOnLine(TextScanner& s) {
  if (s.NextIsOnNewLine() || s.AtEnd()) return std::nullopt;
  return CutComment(s, *s.Next());
}

// Plain-double quaternions for the per-value hot path: Eigen's expression templates are slow
// in Debug builds, and the tests decode ~60 MB of AMC. Same convention as motif::ExtrinsicEuler
// (R = ... * R_axes[1] * R_axes[0]); the tests check the result against explicit matrices.
struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};

Quat Mul(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

// Left-multiplies q by the rotation of `radians` about a coordinate axis (a fixed-axis step).
Quat RotateAbout(int axis, double radians, const Quat& q) {
  const double h = 0.5 * radians;
  Quat r{std::cos(h), 0, 0, 0};
  const double s = std::sin(h);
  if (axis == 0) {
    r.x = s;
  } else if (axis == 1) {
    r.y = s;
  } else {
    r.z = s;
  }
  return Mul(r, q);
}

// Per-segment decoding plan, derived once from the AsfSkeleton.
struct SegmentPlan {
  int dof_count = 0;
  std::array<int, kMaxSegmentDofs> dofs{};
  Quat c;      // C
  Quat c_inv;  // C^-1
};

std::size_t CountLines(std::string_view text) {
  std::size_t n = 1;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    const void* hit = std::memchr(p, '\n', static_cast<std::size_t>(end - p));
    if (hit == nullptr) break;
    ++n;
    p = static_cast<const char*>(hit) + 1;
  }
  return n;
}

}  // namespace

Result<AsfSkeleton> ParseAsf(std::string_view text, const std::string& file_name) {
  AsfParser parser(text, file_name);
  return parser.Parse();
}

Result<Clip> ParseAmc(const AsfSkeleton& asf, std::string_view text, const std::string& file_name,
                      double fps) {
  if (!std::isfinite(fps)) {
    return Error{ErrorCode::kInvalidArgument, "frame rate must be finite", file_name, 0};
  }
  if (fps <= 0) fps = kDefaultFps;
  const Skeleton& sk = asf.skeleton;
  const auto joints = static_cast<std::size_t>(sk.joint_count());
  // AsfSkeleton is a plain struct: validate it rather than trust it.
  if (joints == 0 || !sk.IsValid() || asf.dofs.size() != joints || asf.axis.size() != joints) {
    return Error{ErrorCode::kInvalidArgument, "empty or inconsistent ASF skeleton", file_name, 0};
  }
  std::vector<SegmentPlan> plan(joints);
  std::size_t moving = 0;           // segments with dof
  std::size_t min_frame_bytes = 2;  // lower bound of one frame's text, for the reservation
  for (std::size_t k = 0; k < joints; ++k) {
    const auto& dofs = asf.dofs[k];
    if (dofs.size() > static_cast<std::size_t>(kMaxSegmentDofs)) {
      return Error{ErrorCode::kInvalidArgument,
                   "segment " + Quote(sk.names[k]) + " has too many dofs", file_name, 0};
    }
    SegmentPlan& p = plan[k];
    p.dof_count = static_cast<int>(dofs.size());
    for (std::size_t i = 0; i < dofs.size(); ++i) {
      if (dofs[i] < kAsfTx || dofs[i] > kAsfL) {
        return Error{ErrorCode::kInvalidArgument,
                     "segment " + Quote(sk.names[k]) + " has an invalid dof code", file_name, 0};
      }
      p.dofs[i] = dofs[i];
    }
    const Eigen::Quaterniond c = asf.axis[k].normalized();
    p.c = {c.w(), c.x(), c.y(), c.z()};
    p.c_inv = {c.w(), -c.x(), -c.y(), -c.z()};
    if (!dofs.empty()) {
      ++moving;
      min_frame_bytes += sk.names[k].size() + 1 + 2 * dofs.size();
    }
  }

  TextScanner s(text, file_name);
  Clip clip;
  clip.skeleton = sk;
  clip.fps = fps;
  clip.format = "asf/amc";
  clip.channel_count = asf.dof_total;

  // Reserve from the line count (one line per moving segment plus the frame number), bounded
  // by the text size so bad input cannot ask for much more memory than it occupies.
  {
    std::size_t frames = CountLines(text) / (moving + 1) + 1;
    frames = std::min(frames, text.size() / min_frame_bytes + 1);
    frames = std::min(frames, kMaxRotations / joints);
    clip.root_positions.reserve(frames);
    clip.rotations.reserve(frames * joints);
  }

  bool degrees = asf.degrees;
  double angle_scale = degrees ? kDegToRad : 1.0;
  const Eigen::Vector3f root_default = asf.root_position.cast<float>();
  std::vector<long long> seen(joints, -1);  // frame index that last had the segment
  long long frame_index = -1;
  long long frame_number = 0;
  int frame_line = 0;
  std::size_t seen_count = 0;
  // Bones usually come in the same order in every frame: remember which segment followed
  // which (index `joints` = the frame number line) and try that one first.
  std::vector<std::size_t> next_after(joints + 1, 0);
  std::size_t prev_seg = joints;
  std::unordered_map<std::string, std::size_t> by_name;  // lower-case name -> first segment
  std::string lowered;

  // Checks that the current frame has every moving segment.
  auto check_frame = [&](bool at_end) -> std::optional<Error> {
    if (frame_index < 0 || seen_count == moving) return std::nullopt;
    for (std::size_t k = 0; k < joints; ++k) {
      if (plan[k].dof_count > 0 && seen[k] != frame_index) {
        return s.FailAt(frame_line, "frame " + std::to_string(frame_number) +
                                        " has no line for bone " + Quote(sk.names[k]) +
                                        " (every bone with dof must appear once per frame)" +
                                        (at_end ? "; the file ends inside this frame" : ""));
      }
    }
    return std::nullopt;
  };

  std::array<double, kMaxSegmentDofs> values{};
  int last_line = 1;  // of the last non-comment line, for "no frames" (EOF is past it)
  while (const auto first = NextLineStart(s)) {
    const std::string_view tok = *first;
    const int line = s.line();
    last_line = line;
    if (tok.front() == ':') {
      if (frame_index >= 0) {
        return s.Fail("header line " + Quote(tok) + " after the first frame");
      }
      if (EqualsIgnoreCase(tok, ":DEGREES")) {
        degrees = true;
      } else if (EqualsIgnoreCase(tok, ":RADIANS")) {
        degrees = false;
      }
      angle_scale = degrees ? kDegToRad : 1.0;
      s.SkipLine();
      continue;
    }

    if (const auto number = ParseInt(tok)) {
      if (const auto extra = NextOnLine(s)) {
        return s.Fail("expected the frame number " + Quote(tok) + " alone on its line, got " +
                      Quote(*extra) + " after it");
      }
      if (*number < std::numeric_limits<int>::min() || *number > std::numeric_limits<int>::max()) {
        return s.FailAt(line, "frame number " + Quote(tok) + " is out of range");
      }
      if (auto err = check_frame(false)) return *std::move(err);  // the previous frame
      if (frame_index >= 0 && *number != frame_number + 1) {
        return s.FailAt(line, "expected frame number " + std::to_string(frame_number + 1) +
                                  " after frame " + std::to_string(frame_number) + ", got " +
                                  Quote(tok) + " (frame numbers must increase by 1)");
      }
      if (clip.rotations.size() + joints > kMaxRotations) {
        return Error{ErrorCode::kUnsupported,
                     "motion too large: more than 2^28 rotations (" +
                         std::to_string(frame_index + 1) + " frames)",
                     file_name, line};
      }
      ++frame_index;
      frame_number = *number;
      frame_line = line;
      seen_count = 0;
      prev_seg = joints;
      if (frame_index == 0) clip.first_frame_number = static_cast<int>(*number);
      clip.root_positions.push_back(root_default);
      clip.rotations.resize(clip.rotations.size() + joints, Eigen::Quaternionf::Identity());
      continue;
    }

    if (frame_index < 0) {
      const bool digits = tok.find_first_not_of("+-0123456789") == std::string_view::npos;
      return s.Fail("expected a frame number (an integer alone on its line), got " + Quote(tok) +
                    (digits ? " (out of range)" : ""));
    }
    // A bone line: find its segment.
    std::size_t seg = joints;
    if (const std::size_t guess = next_after[prev_seg]; EqualsIgnoreCase(sk.names[guess], tok)) {
      seg = guess;
    } else {
      // A hash lookup, built on the first miss: a linear scan per bone line would be
      // quadratic in the bone count (100,000 bones: minutes).
      if (by_name.empty()) {
        for (std::size_t k = 0; k < joints; ++k) by_name.emplace(ToLower(sk.names[k]), k);
      }
      lowered.assign(tok);
      for (char& c : lowered) c = LowerAscii(c);
      if (const auto it = by_name.find(lowered); it != by_name.end()) seg = it->second;
    }
    if (seg == joints) {
      return s.Fail("unknown bone " + Quote(tok) + " in frame " + std::to_string(frame_number) +
                    " (not in the ASF)");
    }
    if (seen[seg] == frame_index) {
      return s.Fail("bone " + Quote(tok) + " appears twice in frame " +
                    std::to_string(frame_number));
    }
    seen[seg] = frame_index;
    next_after[prev_seg] = seg;
    prev_seg = seg;
    const SegmentPlan& p = plan[seg];
    if (p.dof_count > 0) ++seen_count;

    const auto expected_values = [&](std::size_t got) {
      return "expected " + std::to_string(p.dof_count) + " value" + (p.dof_count == 1 ? "" : "s") +
             " for bone " + Quote(sk.names[seg]) + " in frame " + std::to_string(frame_number) +
             ", got " + std::to_string(got);
    };
    std::size_t count = 0;
    while (const auto v = NextOnLine(s)) {
      if (count == static_cast<std::size_t>(p.dof_count)) {
        ++count;
        while (NextOnLine(s)) ++count;
        return s.FailAt(line, expected_values(count));
      }
      const auto x = ParseDouble(*v);
      if (!x) {
        return s.Fail("expected a number for value " + std::to_string(count + 1) + " (" +
                      DofName(p.dofs[count]) + ") of bone " + Quote(sk.names[seg]) + " in frame " +
                      std::to_string(frame_number) + ", got " + Quote(*v) + NumberProblem(*v));
      }
      if (std::fabs(*x) > std::numeric_limits<float>::max()) {  // stored as float
        return s.Fail("value " + Quote(*v) + " of bone " + Quote(sk.names[seg]) + " in frame " +
                      std::to_string(frame_number) + " does not fit a float");
      }
      values[count++] = *x;
    }
    if (count < static_cast<std::size_t>(p.dof_count)) {
      return s.FailAt(line, expected_values(count));
    }

    // Decode: rotations in dof order about fixed axes; the root's translations are kept.
    const std::size_t f = static_cast<std::size_t>(frame_index);
    Quat m;
    bool rotates = false;
    for (std::size_t i = 0; i < count; ++i) {
      const int code = p.dofs[i];
      if (code >= kAsfRx && code <= kAsfRz) {
        m = RotateAbout(code - kAsfRx, values[i] * angle_scale, m);
        rotates = true;
      } else if (code <= kAsfTz && seg == 0) {
        clip.root_positions[f][code] = static_cast<float>(values[i]);
      }
    }
    if (rotates) {
      const Quat q = Mul(Mul(p.c, m), p.c_inv);
      const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
      if (!std::isfinite(n) || n < 0.5) {
        return s.FailAt(line, "angles of bone " + Quote(sk.names[seg]) + " in frame " +
                                  std::to_string(frame_number) + " cannot be decoded");
      }
      clip.rotations[f * joints + seg] =
          Eigen::Quaternionf(static_cast<float>(q.w / n), static_cast<float>(q.x / n),
                             static_cast<float>(q.y / n), static_cast<float>(q.z / n));
    }
  }
  if (frame_index < 0) {
    return s.FailAt(last_line, "no frames: expected a frame number (an integer alone on its line)");
  }
  if (auto err = check_frame(true)) return *std::move(err);
  return clip;
}

Result<std::string> FindAsfFor(const std::string& amc_path) {
  namespace fs = std::filesystem;
  const fs::path amc(amc_path);
  const fs::path dir = amc.parent_path().empty() ? fs::path(".") : amc.parent_path();
  const std::string hint = "; pass the skeleton with --asf";
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  std::vector<fs::path> found;
  for (; !ec && it != fs::directory_iterator(); it.increment(ec)) {
    std::error_code file_ec;
    if (!it->is_regular_file(file_ec)) continue;
    if (ToLower(it->path().extension().string()) != ".asf") continue;
    found.push_back(amc.parent_path() / it->path().filename());
  }
  if (ec) {
    return Error{ErrorCode::kNotFound,
                 "cannot list folder '" + dir.string() + "' to find the ASF skeleton (" +
                     ec.message() + ")" + hint,
                 amc_path, 0};
  }
  std::sort(found.begin(), found.end());
  if (found.size() == 1) return found.front().string();
  if (found.empty()) {
    return Error{ErrorCode::kNotFound,
                 "no .asf skeleton found in folder '" + dir.string() + "'" + hint, amc_path, 0};
  }
  // Several: the longest stem that is a prefix of the AMC's stem (05.asf for 05_01.amc).
  const std::string amc_stem = ToLower(amc.stem().string());
  const fs::path* best = nullptr;
  std::size_t best_len = 0;
  bool tie = false;
  for (const fs::path& p : found) {
    const std::string stem = ToLower(p.stem().string());
    if (stem.empty() || amc_stem.compare(0, stem.size(), stem) != 0) continue;
    if (stem.size() > best_len) {
      best = &p;
      best_len = stem.size();
      tie = false;
    } else if (stem.size() == best_len) {
      tie = true;
    }
  }
  std::string names;
  for (const fs::path& p : found) {
    if (!names.empty()) names += ", ";
    names += p.filename().string();
  }
  if (best == nullptr) {
    return Error{ErrorCode::kNotFound,
                 "found " + std::to_string(found.size()) + " .asf files in folder '" +
                     dir.string() + "' (" + names + ") but none whose name starts the AMC's name" +
                     hint,
                 amc_path, 0};
  }
  if (tie) {
    return Error{ErrorCode::kNotFound,
                 "several .asf files in folder '" + dir.string() + "' match the AMC's name (" +
                     names + ")" + hint,
                 amc_path, 0};
  }
  return best->string();
}

Result<Clip> ReadAsfAmc(const std::string& amc_path, const std::string& asf_path, double fps) {
  // Read the AMC first: a missing AMC should be reported as such, not as a missing ASF.
  auto amc_text = ReadTextFile(amc_path);
  if (!amc_text.ok()) return amc_text.error();
  std::string asf_file = asf_path;
  if (asf_file.empty()) {
    auto found = FindAsfFor(amc_path);
    if (!found.ok()) return found.error();
    asf_file = std::move(found).value();
  }
  auto asf_text = ReadTextFile(asf_file);
  if (!asf_text.ok()) return asf_text.error();
  auto asf = ParseAsf(*asf_text, asf_file);
  if (!asf.ok()) return asf.error();
  return ParseAmc(*asf, *amc_text, amc_path, fps);
}

}  // namespace motif::stream
