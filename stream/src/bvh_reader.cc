// SPDX-License-Identifier: MIT
#include "motif/stream/bvh_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "motif/stream/motion_file.h"
#include "motif/stream/text_scanner.h"

namespace motif::stream {
namespace {

constexpr int kMaxChannelsPerJoint = 6;
// Cap on decoded quaternions (4 GiB): a hierarchy of many channel-less joints could otherwise
// multiply an honest frame count into an impossible allocation.
constexpr std::uint64_t kMaxRotations = std::uint64_t{1} << 28;
constexpr double kDegToRad = std::numbers::pi / 180.0;

constexpr std::array<std::string_view, 6> kChannelNames = {"Xposition", "Yposition", "Zposition",
                                                           "Xrotation", "Yrotation", "Zrotation"};


bool StartsWithIgnoreCase(std::string_view s, std::string_view prefix) {
  return s.size() >= prefix.size() && EqualsIgnoreCase(s.substr(0, prefix.size()), prefix);
}

std::string Got(const std::optional<std::string_view>& token) {
  return token ? Quote(*token) : std::string("end of file");
}

// 0..5 (see kBvhXposition...), or -1 for an unknown name.
int ChannelKind(std::string_view name) {
  for (std::size_t i = 0; i < kChannelNames.size(); ++i) {
    if (EqualsIgnoreCase(name, kChannelNames[i])) return static_cast<int>(i);
  }
  return -1;
}

// Tokens that end a list of channel names early (a CHANNELS count larger than its names).
bool IsStructuralToken(std::string_view t) {
  return t == "{" || t == "}" || EqualsIgnoreCase(t, "OFFSET") || EqualsIgnoreCase(t, "CHANNELS") ||
         EqualsIgnoreCase(t, "JOINT") || EqualsIgnoreCase(t, "ROOT") ||
         EqualsIgnoreCase(t, "End") || EqualsIgnoreCase(t, "MOTION");
}

// Words that cannot continue a multi-word joint name: a missing '{' then gives a clear error
// instead of swallowing the line. Exact case, so joints may be called "root" or "end".
bool EndsJointName(std::string_view t) {
  return t == "{" || t == "}" || t == "OFFSET" || t == "CHANNELS" || t == "JOINT" || t == "ROOT" ||
         t == "End" || t == "MOTION";
}

// A finite double that also fits a float (positions and offsets are stored as float).
std::optional<double> ParseValue(std::string_view token) {
  const auto v = ParseDouble(token);
  if (!v || std::fabs(*v) > static_cast<double>(std::numeric_limits<float>::max())) {
    return std::nullopt;
  }
  return v;
}

std::string ToStr(long long v) { return std::to_string(v); }

// TextScanner plus the line of the last real token, so that an error at the end of the input
// points at the last line with content, not at the empty line after the final newline.
class Tokens {
 public:
  explicit Tokens(TextScanner* scanner) : s_(*scanner) {}

  std::optional<std::string_view> Next() {
    auto tok = s_.Next();
    if (tok) line_ = s_.line();
    return tok;
  }
  bool NextIsOnNewLine() { return s_.NextIsOnNewLine(); }
  int line() const { return line_; }
  Error Fail(std::string message) const { return s_.FailAt(line_, std::move(message)); }

 private:
  TextScanner& s_;
  int line_ = 1;
};

class HierarchyParser {
 public:
  explicit HierarchyParser(Tokens* tokens) : s_(*tokens) {}

  // Parses from HIERARCHY through MOTION (consumed) or the end of input.
  Result<BvhHierarchy> Parse();
  bool saw_motion() const { return saw_motion_; }

 private:
  struct Block {
    int index = 0;  // joint index, or end-site index when end_site
    bool end_site = false;
    int open_line = 0;
    bool has_offset = false;
    bool has_channels = false;
  };

  std::string Describe(const Block& b) const {
    if (b.end_site) {
      const int parent = h_.skeleton.end_site_parents[static_cast<std::size_t>(b.index)];
      return "End Site of joint '" + h_.skeleton.names[static_cast<std::size_t>(parent)] + "'";
    }
    return "joint '" + h_.skeleton.names[static_cast<std::size_t>(b.index)] + "'";
  }

  std::optional<Error> OpenJoint(std::string_view keyword, int parent);
  // After "End" (site_pending) or a glued "EndSite".
  std::optional<Error> OpenEndSite(int parent, bool site_pending);
  std::optional<Error> ParseOffset(const Block& b, Eigen::Vector3f* offset);
  std::optional<Error> ParseChannels(int joint);
  std::optional<Error> CloseBlock();

  Tokens& s_;
  BvhHierarchy h_;
  std::vector<Block> stack_;  // explicit stack: deep nesting must not overflow the call stack
  bool saw_motion_ = false;
};

std::optional<Error> HierarchyParser::OpenJoint(std::string_view keyword, int parent) {
  const int keyword_line = s_.line();
  auto tok = s_.Next();
  if (!tok || *tok == "{" || *tok == "}") {
    return s_.Fail("expected a joint name after " + std::string(keyword) + ", got " + Got(tok));
  }
  std::string name;
  while (true) {
    std::string_view word = *tok;
    const bool glued_brace = word.size() > 1 && word.back() == '{';  // "Hips{"
    if (glued_brace) word.remove_suffix(1);
    if (!name.empty()) name += ' ';
    name.append(word);
    if (glued_brace) break;
    // Names may contain spaces ("Bip01 L Thigh"), but only on the name's own line.
    const bool new_line = s_.NextIsOnNewLine();
    tok = s_.Next();
    if (tok && *tok == "{") break;
    if (!tok || new_line || EndsJointName(*tok)) {
      return s_.Fail("expected '{' after joint name '" + name + "', got " + Got(tok));
    }
  }
  const int index = h_.skeleton.joint_count();
  h_.skeleton.names.push_back(std::move(name));
  h_.skeleton.parents.push_back(parent);
  h_.skeleton.offsets.push_back(Eigen::Vector3f::Zero());
  BvhChannels channels;
  channels.first = h_.channel_count;
  h_.channels.push_back(std::move(channels));
  stack_.push_back(Block{index, false, keyword_line, false, false});
  return std::nullopt;
}

std::optional<Error> HierarchyParser::OpenEndSite(int parent, bool site_pending) {
  const int keyword_line = s_.line();
  auto tok = s_.Next();
  if (site_pending) {
    // "End Site" in any case; "Site{" glued to its brace also works.
    if (tok && EqualsIgnoreCase(*tok, "Site{")) {
      tok = std::string_view("{");
    } else if (tok && EqualsIgnoreCase(*tok, "Site")) {
      tok = s_.Next();
    } else {
      return s_.Fail("expected 'Site' after 'End', got " + Got(tok));
    }
  }
  if (!tok || *tok != "{") return s_.Fail("expected '{' after End Site, got " + Got(tok));
  const int index = static_cast<int>(h_.skeleton.end_site_parents.size());
  h_.skeleton.end_site_parents.push_back(parent);
  h_.skeleton.end_site_offsets.push_back(Eigen::Vector3f::Zero());
  stack_.push_back(Block{index, true, keyword_line, false, false});
  return std::nullopt;
}

std::optional<Error> HierarchyParser::ParseOffset(const Block& b, Eigen::Vector3f* offset) {
  static constexpr char kAxis[] = {'x', 'y', 'z'};
  for (int i = 0; i < 3; ++i) {
    auto tok = s_.Next();
    const auto v = tok ? ParseValue(*tok) : std::nullopt;
    if (!v) {
      return s_.Fail("expected a number for OFFSET " + std::string(1, kAxis[i]) + " of " +
                     Describe(b) + ", got " + Got(tok) + (tok ? NumberProblem(*tok) : ""));
    }
    (*offset)[i] = static_cast<float>(*v);
  }
  return std::nullopt;
}

std::optional<Error> HierarchyParser::ParseChannels(int joint) {
  const std::string who = "joint '" + h_.skeleton.names[static_cast<std::size_t>(joint)] + "'";
  auto tok = s_.Next();
  const auto count = tok ? ParseInt(*tok) : std::nullopt;
  if (!count) {
    return s_.Fail("expected a channel count after CHANNELS of " + who + ", got " + Got(tok));
  }
  if (*count < 0 || *count > kMaxChannelsPerJoint) {
    return s_.Fail("CHANNELS count of " + who + " must be 0..6, got " + ToStr(*count));
  }
  if (h_.channel_count > std::numeric_limits<int>::max() - kMaxChannelsPerJoint) {
    return s_.Fail("too many channels in the hierarchy");
  }
  BvhChannels& ch = h_.channels[static_cast<std::size_t>(joint)];
  ch.first = h_.channel_count;
  ch.count = static_cast<int>(*count);
  ch.kinds.reserve(static_cast<std::size_t>(ch.count));
  unsigned seen = 0;
  for (int i = 0; i < ch.count; ++i) {
    tok = s_.Next();
    const int kind = tok ? ChannelKind(*tok) : -1;
    if (kind < 0) {
      if (!tok || IsStructuralToken(*tok)) {
        return s_.Fail("CHANNELS " + ToStr(ch.count) + " of " + who + " lists only " + ToStr(i) +
                       " channel names: expected channel name " + ToStr(i + 1) + ", got " +
                       Got(tok));
      }
      return s_.Fail(
          "unknown channel name " + Quote(*tok) + " in CHANNELS of " + who +
          ", expected one of Xposition Yposition Zposition Xrotation Yrotation Zrotation");
    }
    const unsigned bit = 1u << static_cast<unsigned>(kind);
    if ((seen & bit) != 0) {
      return s_.Fail("duplicate channel " + Quote(*tok) + " in CHANNELS of " + who);
    }
    seen |= bit;
    ch.kinds.push_back(kind);
  }
  h_.channel_count += ch.count;
  return std::nullopt;
}

std::optional<Error> HierarchyParser::CloseBlock() {
  const Block b = stack_.back();
  if (!b.has_offset) return s_.Fail("expected OFFSET in " + Describe(b) + " before '}'");
  stack_.pop_back();
  return std::nullopt;
}

Result<BvhHierarchy> HierarchyParser::Parse() {
  auto first = s_.Next();
  if (!first) return s_.Fail("empty file: expected HIERARCHY");
  if (!EqualsIgnoreCase(*first, "HIERARCHY")) {
    return s_.Fail("expected HIERARCHY at the start of a BVH file, got " + Quote(*first));
  }
  while (true) {
    auto tok = s_.Next();
    if (!tok) {
      if (!stack_.empty()) {
        const Block& b = stack_.back();
        return s_.Fail("truncated hierarchy: expected '}' to close " + Describe(b) +
                       " (opened on line " + ToStr(b.open_line) + "), got end of file");
      }
      break;
    }
    const std::string_view t = *tok;
    std::optional<Error> err;
    if (stack_.empty()) {
      if (EqualsIgnoreCase(t, "ROOT")) {
        err = OpenJoint("ROOT", -1);
      } else if (EqualsIgnoreCase(t, "MOTION")) {
        saw_motion_ = true;
        break;
      } else if (t == "}") {
        return s_.Fail("unbalanced braces: '}' without a matching '{'");
      } else {
        return s_.Fail("expected ROOT or MOTION, got " + Quote(t));
      }
    } else if (EqualsIgnoreCase(t, "MOTION")) {
      const Block& b = stack_.back();
      return s_.Fail("unbalanced braces: expected '}' to close " + Describe(b) +
                     " (opened on line " + ToStr(b.open_line) + ") before MOTION");
    } else if (stack_.back().end_site) {
      Block& b = stack_.back();
      if (EqualsIgnoreCase(t, "OFFSET") && !b.has_offset) {
        b.has_offset = true;
        err = ParseOffset(b, &h_.skeleton.end_site_offsets[static_cast<std::size_t>(b.index)]);
      } else if (t == "}") {
        err = CloseBlock();
      } else {
        return s_.Fail("expected " + std::string(b.has_offset ? "" : "OFFSET or ") + "'}' in " +
                       Describe(b) + ", got " + Quote(t));
      }
    } else {
      Block& b = stack_.back();
      const int joint = b.index;
      if (EqualsIgnoreCase(t, "OFFSET")) {
        if (b.has_offset) return s_.Fail("second OFFSET in " + Describe(b));
        b.has_offset = true;
        err = ParseOffset(b, &h_.skeleton.offsets[static_cast<std::size_t>(joint)]);
      } else if (EqualsIgnoreCase(t, "CHANNELS")) {
        if (b.has_channels) return s_.Fail("second CHANNELS in " + Describe(b));
        b.has_channels = true;
        err = ParseChannels(joint);
      } else if (EqualsIgnoreCase(t, "JOINT")) {
        err = OpenJoint("JOINT", joint);  // invalidates b
      } else if (EqualsIgnoreCase(t, "End")) {
        err = OpenEndSite(joint, /*site_pending=*/true);
      } else if (EqualsIgnoreCase(t, "EndSite")) {
        err = OpenEndSite(joint, /*site_pending=*/false);
      } else if (t == "}") {
        err = CloseBlock();
      } else if (ChannelKind(t) >= 0) {
        if (!b.has_channels) {
          return s_.Fail("unexpected channel name " + Quote(t) + " in " + Describe(b) +
                         ": expected CHANNELS <count> before channel names");
        }
        return s_.Fail("unexpected channel name " + Quote(t) + " in " + Describe(b) +
                       ": more names than its CHANNELS count " +
                       ToStr(h_.channels[static_cast<std::size_t>(joint)].count));
      } else {
        return s_.Fail("expected OFFSET, CHANNELS, JOINT, End Site or '}' in " + Describe(b) +
                       ", got " + Quote(t));
      }
    }
    if (err) return std::move(*err);
  }
  if (h_.skeleton.joint_count() == 0) {
    return s_.Fail("expected at least one ROOT joint in the HIERARCHY, found none");
  }
  h_.first_root = 0;  // file order: joint 0 is the first ROOT
  return std::move(h_);
}

// Value token of a "Label: value" header entry whose label was already consumed; `rest` is what
// followed the label inside its token (":" or ":128" when glued, or empty).
std::optional<std::string_view> LabelValue(Tokens* s, std::string_view rest) {
  if (!rest.empty() && rest.front() == ':') rest.remove_prefix(1);
  if (!rest.empty()) return rest;
  auto tok = s->Next();
  if (tok && *tok == ":") tok = s->Next();
  return tok;
}

// Joint and channel of motion-line value `index`, e.g. "Xrotation of joint 'Spine'".
std::string DescribeChannel(const BvhHierarchy& h, int index) {
  for (std::size_t j = 0; j < h.channels.size(); ++j) {
    const BvhChannels& ch = h.channels[j];
    if (index >= ch.first && index < ch.first + ch.count) {
      const int kind = ch.kinds[static_cast<std::size_t>(index - ch.first)];
      return std::string(kChannelNames[static_cast<std::size_t>(kind)]) + " of joint '" +
             h.skeleton.names[j] + "'";
    }
  }
  return "?";
}

}  // namespace

void DecodeBvhFrame(const BvhHierarchy& hierarchy, const double* values,
                    Eigen::Vector3f* root_position, std::vector<Eigen::Quaternionf>* rotations) {
  const std::size_t joints = static_cast<std::size_t>(hierarchy.skeleton.joint_count());
  for (std::size_t j = 0; j < joints; ++j) {
    std::array<Axis, 3> axes{};
    std::array<double, 3> radians{};
    std::size_t n = 0;
    if (j < hierarchy.channels.size()) {
      const BvhChannels& ch = hierarchy.channels[j];
      for (std::size_t i = 0; i < ch.kinds.size() && n < axes.size(); ++i) {
        const int kind = ch.kinds[i];
        if (kind < kBvhXrotation || kind > kBvhZrotation) continue;
        axes[n] = static_cast<Axis>(kind - kBvhXrotation);
        radians[n] = values[static_cast<std::size_t>(ch.first) + i] * kDegToRad;
        ++n;
      }
    }
    if (n == 0) {
      rotations->push_back(Eigen::Quaternionf::Identity());
    } else {
      const Eigen::Quaterniond q = IntrinsicEuler(std::span<const Axis>(axes.data(), n),
                                                  std::span<const double>(radians.data(), n));
      rotations->push_back(q.cast<float>().normalized());
    }
  }
  if (root_position == nullptr) return;
  const auto root = static_cast<std::size_t>(hierarchy.first_root);
  if (hierarchy.first_root < 0 || root >= joints) {
    *root_position = Eigen::Vector3f::Zero();
    return;
  }
  // Position channels replace the OFFSET component they name (bvh11 semantics).
  Eigen::Vector3f p = hierarchy.skeleton.offsets[root];
  if (root < hierarchy.channels.size()) {
    const BvhChannels& ch = hierarchy.channels[root];
    for (std::size_t i = 0; i < ch.kinds.size(); ++i) {
      const int kind = ch.kinds[i];
      if (kind >= kBvhXposition && kind <= kBvhZposition) {
        p[kind] = static_cast<float>(values[static_cast<std::size_t>(ch.first) + i]);
      }
    }
  }
  *root_position = p;
}

Result<BvhHierarchy> ParseBvhHierarchy(std::string_view text, const std::string& file_name) {
  TextScanner scanner(text, file_name);
  Tokens s(&scanner);
  HierarchyParser parser(&s);
  return parser.Parse();
}

Result<Clip> ParseBvh(std::string_view text, const std::string& file_name) {
  TextScanner scanner(text, file_name);
  Tokens s(&scanner);
  HierarchyParser parser(&s);
  auto parsed = parser.Parse();
  if (!parsed.ok()) return parsed.error();
  if (!parser.saw_motion()) return s.Fail("expected MOTION after the hierarchy, got end of file");
  BvhHierarchy& h = *parsed;

  // MOTION header: "Frames: N" and "Frame Time: dt", in either order.
  std::optional<long long> frames;
  std::optional<double> frame_time;
  std::string_view last = text.substr(text.size());  // last header token, for `remaining`
  for (int entry = 0; entry < 2; ++entry) {
    auto tok = s.Next();
    if (!tok) {
      return s.Fail(std::string("truncated MOTION header: expected ") +
                    (frames ? "'Frame Time:'" : "'Frames:'") + ", got end of file");
    }
    std::string_view label = *tok;
    if (StartsWithIgnoreCase(label, "Frames")) {
      if (frames) return s.Fail("second 'Frames:' in the MOTION header");
      auto value = LabelValue(&s, label.substr(6));
      frames = value ? ParseInt(*value) : std::nullopt;
      if (!frames) {
        const bool digits = value && !value->empty() &&
                            value->find_first_not_of("+0123456789") == std::string_view::npos;
        return s.Fail("expected a whole number after 'Frames:', got " + Got(value) +
                      (digits ? " (too large)" : ""));
      }
      if (*frames < 0) return s.Fail("Frames must not be negative, got " + ToStr(*frames));
      last = *value;
    } else if (StartsWithIgnoreCase(label, "Frame")) {
      std::string_view rest = label.substr(5);
      std::optional<std::string_view> time_tok = rest;
      if (rest.empty()) time_tok = s.Next();  // "Frame Time:" (two tokens) or "FrameTime:"
      if (!time_tok || !StartsWithIgnoreCase(*time_tok, "Time")) {
        return s.Fail("expected 'Frame Time:', got 'Frame' followed by " + Got(time_tok));
      }
      if (frame_time) return s.Fail("second 'Frame Time:' in the MOTION header");
      auto value = LabelValue(&s, time_tok->substr(4));
      frame_time = value ? ParseDouble(*value) : std::nullopt;
      if (!frame_time || !(*frame_time > 0) || !std::isfinite(1.0 / *frame_time)) {
        return s.Fail("expected a positive number of seconds after 'Frame Time:', got " +
                      Got(value));
      }
      last = *value;
    } else {
      return s.Fail(std::string("expected ") + (frames ? "'Frame Time:'" : "'Frames:'") +
                    " in the MOTION header, got " + Quote(label));
    }
  }
  const int header_line = s.line();

  const int channel_count = h.channel_count;
  const auto joints = static_cast<std::uint64_t>(h.skeleton.joint_count());
  if (channel_count == 0 && *frames > 0) {
    return s.Fail("Frames: " + ToStr(*frames) +
                  " but the hierarchy declares no channels, expected Frames: 0");
  }
  // Reserve from Frames:, but never more than the rest of the text could hold (a value needs a
  // character and a separator), so a lying header cannot allocate gigabytes.
  const auto remaining =
      static_cast<std::uint64_t>(text.data() + text.size() - (last.data() + last.size()));
  const std::uint64_t possible =
      channel_count == 0 ? 0 : (remaining + 1) / (2 * static_cast<std::uint64_t>(channel_count));
  const std::uint64_t reserve_frames = std::min(static_cast<std::uint64_t>(*frames), possible);
  if (joints > 0 && reserve_frames > kMaxRotations / joints) {
    return Error{ErrorCode::kUnsupported,
                 "clip too large: " + ToStr(*frames) + " frames x " +
                     ToStr(static_cast<long long>(joints)) +
                     " joints exceeds the reader's limit of 2^28 rotations",
                 file_name, header_line};
  }

  Clip clip;
  clip.format = "bvh";
  clip.channel_count = channel_count;
  clip.fps = 1.0 / *frame_time;
  clip.root_positions.reserve(static_cast<std::size_t>(reserve_frames));
  clip.rotations.reserve(static_cast<std::size_t>(reserve_frames * joints));

  std::vector<double> values(static_cast<std::size_t>(channel_count));
  for (long long f = 0; f < *frames; ++f) {
    for (int c = 0; c < channel_count; ++c) {
      auto tok = s.Next();
      if (!tok) {
        return s.Fail("truncated frame " + ToStr(f + 1) + " of " + ToStr(*frames) + ": expected " +
                      ToStr(channel_count) + " numbers, got " + ToStr(c) + " before end of file");
      }
      const auto v = ParseValue(*tok);
      if (!v) {
        return s.Fail("expected a number for channel " + ToStr(c + 1) + " of frame " +
                      ToStr(f + 1) + " (" + DescribeChannel(h, c) + "), got " + Quote(*tok) +
                      NumberProblem(*tok));
      }
      values[static_cast<std::size_t>(c)] = *v;
    }
    Eigen::Vector3f root;
    DecodeBvhFrame(h, values.data(), &root, &clip.rotations);
    clip.root_positions.push_back(root);
  }

  if (auto extra = s.Next()) {
    const int extra_line = s.line();
    if (!ParseDouble(*extra)) {
      return s.Fail("expected end of file after frame " + ToStr(*frames) +
                    " (Frames: " + ToStr(*frames) + "), got " + Quote(*extra));
    }
    long long more = 1;
    while (s.Next()) ++more;
    std::string msg = "Frames: " + ToStr(*frames) + " disagrees with the data: " + ToStr(more) +
                      " more numbers follow the last frame";
    if (channel_count > 0 && more % channel_count == 0) {
      msg += " (" + ToStr(more / channel_count) + " more frames)";
    }
    return Error{ErrorCode::kParse, std::move(msg), file_name, extra_line};
  }

  clip.skeleton = std::move(h.skeleton);
  return clip;
}

Result<Clip> ReadBvhFile(const std::string& path) {
  auto text = ReadTextFile(path);
  if (!text.ok()) return text.error();
  return ParseBvh(*text, path);
}

}  // namespace motif::stream
