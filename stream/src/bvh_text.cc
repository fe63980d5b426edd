// SPDX-License-Identifier: MIT
#include "motif/stream/bvh_text.h"

#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string_view>
#include <system_error>

#include "motif/stream/atomic_file.h"
#include "motif/stream/bvh_reader.h"
#include "motif/stream/motion_file.h"

namespace motif {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

// A finite number that also fits a float (the root position is stored as float), as in files.
bool ParseNumber(std::string_view tok, double* out) {
  const char* end = tok.data() + tok.size();
  const auto r = std::from_chars(tok.data(), end, *out);
  return r.ec == std::errc() && r.ptr == end && std::fabs(*out) <= static_cast<double>(std::numeric_limits<float>::max());
}

class BvhTextDecoder final : public FrameDecoder {
 public:
  explicit BvhTextDecoder(stream::BvhHierarchy h) : h_(std::move(h)) {
    const auto n = static_cast<std::size_t>(h_.channel_count);
    values_.resize(n);
    rotations_.reserve(static_cast<std::size_t>(h_.skeleton.joint_count()));
  }

  const Skeleton& skeleton() const override { return h_.skeleton; }
  const DecoderStats& stats() const override { return stats_; }
  const char* name() const override { return "bvh-text"; }

  void Feed(std::span<const std::uint8_t> datagram, FrameSink& sink) override {
    ++stats_.datagrams;
    const std::string_view text(reinterpret_cast<const char*>(datagram.data()), datagram.size());
    // Pass 1 validates every line so a bad line drops the datagram whole; pass 2 delivers.
    int lines = 0;
    for (int pass = 0; pass < 2; ++pass) {
      std::size_t start = 0;
      while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view line = text.substr(start, end - start);
        start = end + 1;
        if (IsBlank(line)) continue;
        if (!ParseLine(line)) {
          ++stats_.bad_packets;
          return;
        }
        if (pass == 0) {
          ++lines;
          continue;
        }
        rotations_.clear();
        Eigen::Vector3f root = Eigen::Vector3f::Zero();
        stream::DecodeBvhFrame(h_, values_.data(), &root, &rotations_);
        LiveFrame frame;
        frame.root_position = root;
        frame.rotations = rotations_;
        ++stats_.frames;
        sink.OnFrame(frame);
      }
      if (lines == 0) {  // nothing but whitespace
        ++stats_.bad_packets;
        return;
      }
    }
  }

 private:
  static bool IsBlank(std::string_view line) {
    for (const char c : line) {
      if (!IsSpace(c)) return false;
    }
    return true;
  }

  // Tokenises one line into values_; false on a wrong count or a bad number.
  bool ParseLine(std::string_view line) {
    const auto want = static_cast<std::size_t>(h_.channel_count);
    std::size_t n = 0;          // values stored
    std::size_t tokens = 0;     // tokens seen
    std::size_t skipped = 0;    // leading header tokens skipped
    bool ended = false;         // saw "||"
    std::size_t pos = 0;
    while (pos < line.size()) {
      while (pos < line.size() && IsSpace(line[pos])) ++pos;
      if (pos >= line.size()) break;
      std::size_t e = pos;
      while (e < line.size() && !IsSpace(line[e])) ++e;
      std::string_view tok = line.substr(pos, e - pos);
      pos = e;
      if (ended) return false;  // tokens after "||"
      if (tok.size() >= 2 && tok.substr(tok.size() - 2) == "||") {
        ended = true;
        tok.remove_suffix(2);
        if (tok.empty()) continue;
      }
      ++tokens;
      double v = 0;
      if (!ParseNumber(tok, &v)) {
        // Axis header: "0 AvatarName" (index, then a name) or a bare name, before any value.
        if (tokens == 1 && skipped == 0) {
          skipped = 1;
          continue;
        }
        if (tokens == 2 && skipped == 0 && n == 1) {
          skipped = 2;
          n = 0;
          continue;
        }
        return false;
      }
      if (n >= want) return false;
      values_[n++] = v;
    }
    return n == want;
  }

  stream::BvhHierarchy h_;
  DecoderStats stats_;
  std::vector<double> values_;
  std::vector<Eigen::Quaternionf> rotations_;
};

void AppendNumber(std::string* out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, r.ptr);
}

void AppendNumber(std::vector<std::uint8_t>* out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out->insert(out->end(), buf, r.ptr);
}

bool ValidName(const std::string& name) {
  if (name.empty() || IsSpace(name.front()) || IsSpace(name.back())) return false;
  for (const char c : name) {
    if (c == '{' || c == '}' || c == '\n' || c == '\0') return false;
  }
  return true;
}

}  // namespace

Result<std::unique_ptr<FrameDecoder>> MakeBvhTextDecoder(const std::string& skeleton_bvh_path) {
  auto text = stream::ReadTextFile(skeleton_bvh_path);
  if (!text.ok()) return text.error();
  auto h = stream::ParseBvhHierarchy(*text, skeleton_bvh_path);
  if (!h.ok()) return h.error();
  if (h->skeleton.joint_count() == 0) {
    return Error{ErrorCode::kParse, "BVH skeleton has no joints", skeleton_bvh_path, 0};
  }
  if (h->channel_count == 0) {
    return Error{ErrorCode::kParse, "BVH skeleton declares no channels: nothing to stream",
                 skeleton_bvh_path, 0};
  }
  return std::unique_ptr<FrameDecoder>(std::make_unique<BvhTextDecoder>(std::move(*h)));
}

Result<BvhTextEncoder> BvhTextEncoder::Create(const Skeleton& source) {
  if (!source.IsValid() || source.joint_count() == 0) {
    return InvalidArgument("BVH text encoder: the source skeleton is empty or malformed");
  }
  for (const auto& n : source.names) {
    if (!ValidName(n)) return InvalidArgument("BVH text encoder: joint name '" + n + "' cannot be written to BVH");
  }
  BvhTextEncoder enc;
  enc.joint_count_ = source.joint_count();
  const auto count = static_cast<std::size_t>(source.joint_count());
  std::vector<std::vector<int>> children(count);
  std::vector<std::vector<int>> ends(count);
  std::vector<int> roots;
  for (std::size_t j = 0; j < count; ++j) {
    const int p = source.parents[j];
    if (p < 0) {
      roots.push_back(static_cast<int>(j));
    } else {
      children[static_cast<std::size_t>(p)].push_back(static_cast<int>(j));
    }
  }
  for (std::size_t e = 0; e < source.end_site_parents.size(); ++e) {
    const int p = source.end_site_parents[e];
    if (p >= 0 && static_cast<std::size_t>(p) < count) ends[static_cast<std::size_t>(p)].push_back(static_cast<int>(e));
  }
  enc.first_root_ = roots.front();
  std::string& t = enc.text_;
  t = "HIERARCHY\n";
  auto offset = [&t](const Eigen::Vector3f& o) {
    t += "OFFSET ";
    AppendNumber(&t, o.x());
    t += ' ';
    AppendNumber(&t, o.y());
    t += ' ';
    AppendNumber(&t, o.z());
    t += '\n';
  };
  std::function<void(int, int)> write = [&](int j, int depth) {
    const std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
    const auto u = static_cast<std::size_t>(j);
    enc.order_.push_back(j);
    t += indent + (source.parents[u] < 0 ? "ROOT " : "JOINT ") + source.names[u] + "\n";
    t += indent + "{\n" + indent + "  ";
    offset(source.offsets[u]);
    t += indent + (j == enc.first_root_
                       ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                       : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
    for (int c : children[u]) write(c, depth + 1);
    for (int e : ends[u]) {
      t += indent + "  End Site\n" + indent + "  {\n" + indent + "    ";
      offset(source.end_site_offsets[static_cast<std::size_t>(e)]);
      t += indent + "  }\n";
    }
    t += indent + "}\n";
  };
  for (int r : roots) write(r, 0);
  t += "MOTION\nFrames: 0\nFrame Time: 0.0083333\n";
  return enc;
}

Status BvhTextEncoder::WriteSkeleton(const std::string& path) const {
  return stream::WriteFileAtomic(path, text_);
}

void BvhTextEncoder::EncodeFrame(const Clip& clip, std::size_t frame,
                                 std::vector<std::uint8_t>* out) const {
  MOTIF_CHECK(clip.skeleton.joint_count() == joint_count_, "BVH text encoder: clip of another rig");
  MOTIF_CHECK(frame < clip.frame_count(), "BVH text encoder: frame out of range");
  out->clear();
  const std::span<const Eigen::Quaternionf> pose = clip.Pose(frame);
  bool first = true;
  auto put = [&](double v) {
    if (!first) out->push_back(' ');
    first = false;
    AppendNumber(out, v);
  };
  for (const int j : order_) {
    if (j == first_root_) {
      const Eigen::Vector3f& p = clip.root_positions[frame];
      put(p.x());
      put(p.y());
      put(p.z());
    }
    // R = Rz(a) Rx(b) Ry(c), the ZXY channel order above.
    const Eigen::Vector3d a =
        pose[static_cast<std::size_t>(j)].cast<double>().normalized().toRotationMatrix().eulerAngles(2, 0, 1);
    put(a[0] * kRadToDeg);
    put(a[1] * kRadToDeg);
    put(a[2] * kRadToDeg);
  }
  out->push_back('\n');
}

}  // namespace motif
