// SPDX-License-Identifier: MIT
// VMC protocol: https://protocol.vmc.info (Performer -> Marionette messages, V2.5).
#include "motif/stream/vmc.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string_view>
#include <utility>

#include "motif/stream/osc.h"
#include "motif/stream/text_scanner.h"

namespace motif {
namespace {

constexpr std::string_view kRootPosAddress = "/VMC/Ext/Root/Pos";
constexpr std::string_view kBonePosAddress = "/VMC/Ext/Bone/Pos";
constexpr std::string_view kTimeAddress = "/VMC/Ext/T";
constexpr std::string_view kOkAddress = "/VMC/Ext/OK";
constexpr std::size_t kHumanoidBones = 55;

// Unity <-> project frame: mirror X (see vmc.h). An involution.
Eigen::Vector3f FlipPosition(const Eigen::Vector3f& p) { return {-p.x(), p.y(), p.z()}; }
Eigen::Quaternionf FlipRotation(const Eigen::Quaternionf& q) {
  return Eigen::Quaternionf(q.w(), q.x(), -q.y(), -q.z());
}

struct BoneDef {
  const char* name;
  const char* parent;
  float x, y, z;  // offset from the parent, metres, right-handed, facing +Z, left = +X
};

// Unity HumanBodyBones, parents first. Fingers are generated below.
constexpr BoneDef kBody[] = {
    {"Hips", nullptr, 0, 0.95f, 0},
    {"LeftUpperLeg", "Hips", 0.09f, -0.05f, 0},
    {"LeftLowerLeg", "LeftUpperLeg", 0, -0.42f, 0},
    {"LeftFoot", "LeftLowerLeg", 0, -0.42f, 0},
    {"LeftToes", "LeftFoot", 0, -0.07f, 0.13f},
    {"RightUpperLeg", "Hips", -0.09f, -0.05f, 0},
    {"RightLowerLeg", "RightUpperLeg", 0, -0.42f, 0},
    {"RightFoot", "RightLowerLeg", 0, -0.42f, 0},
    {"RightToes", "RightFoot", 0, -0.07f, 0.13f},
    {"Spine", "Hips", 0, 0.10f, 0},
    {"Chest", "Spine", 0, 0.12f, 0},
    {"UpperChest", "Chest", 0, 0.12f, 0},
    {"Neck", "UpperChest", 0, 0.12f, 0},
    {"Head", "Neck", 0, 0.10f, 0},
    {"LeftEye", "Head", 0.03f, 0.07f, 0.08f},
    {"RightEye", "Head", -0.03f, 0.07f, 0.08f},
    {"Jaw", "Head", 0, -0.02f, 0.05f},
    {"LeftShoulder", "UpperChest", 0.03f, 0.09f, 0},
    {"LeftUpperArm", "LeftShoulder", 0.13f, 0, 0},
    {"LeftLowerArm", "LeftUpperArm", 0.27f, 0, 0},
    {"LeftHand", "LeftLowerArm", 0.25f, 0, 0},
    {"RightShoulder", "UpperChest", -0.03f, 0.09f, 0},
    {"RightUpperArm", "RightShoulder", -0.13f, 0, 0},
    {"RightLowerArm", "RightUpperArm", -0.27f, 0, 0},
    {"RightHand", "RightLowerArm", -0.25f, 0, 0},
};

Skeleton BuildHumanoid() {
  Skeleton s;
  auto add = [&s](const std::string& name, const std::string& parent, Eigen::Vector3f offset) {
    s.names.push_back(name);
    s.parents.push_back(parent.empty() ? -1 : s.Find(parent));
    s.offsets.push_back(offset);
  };
  for (const BoneDef& b : kBody) {
    add(b.name, b.parent ? b.parent : "", Eigen::Vector3f(b.x, b.y, b.z));
    const std::string name = b.name;
    if (name != "LeftHand" && name != "RightHand") continue;
    const std::string side = name == "LeftHand" ? "Left" : "Right";
    const float sx = name == "LeftHand" ? 1.0f : -1.0f;
    // Proximal offsets from the wrist, then the two further phalanges of each finger.
    const struct {
      const char* finger;
      float x, z, len;
    } fingers[] = {{"Thumb", 0.025f, 0.03f, 0.03f},
                   {"Index", 0.09f, 0.03f, 0.03f},
                   {"Middle", 0.095f, 0.01f, 0.033f},
                   {"Ring", 0.09f, -0.01f, 0.03f},
                   {"Little", 0.08f, -0.03f, 0.022f}};
    for (const auto& f : fingers) {
      const std::string base = side + f.finger;
      add(base + "Proximal", name, Eigen::Vector3f(sx * f.x, 0, f.z));
      add(base + "Intermediate", base + "Proximal", Eigen::Vector3f(sx * f.len, 0, 0));
      add(base + "Distal", base + "Intermediate", Eigen::Vector3f(sx * f.len * 0.8f, 0, 0));
    }
  }
  return s;
}

// Sorted (name, index) pairs over the humanoid names, for lookup without allocation.
const std::vector<std::pair<std::string_view, int>>& HumanoidIndex() {
  static const std::vector<std::pair<std::string_view, int>> index = [] {
    std::vector<std::pair<std::string_view, int>> v;
    const Skeleton& s = VmcHumanoidSkeleton();
    for (int j = 0; j < s.joint_count(); ++j) v.emplace_back(s.names[static_cast<std::size_t>(j)], j);
    std::sort(v.begin(), v.end());
    return v;
  }();
  return index;
}

int FindHumanoid(std::string_view name) {
  const auto& index = HumanoidIndex();
  const auto it = std::lower_bound(index.begin(), index.end(), name,
                                   [](const auto& e, std::string_view n) { return e.first < n; });
  return it != index.end() && it->first == name ? it->second : -1;
}

// ---------------------------------------------------------------------------------------------
// Decoder

enum class Kind { kOther, kRoot, kBone, kTime, kOk };

Kind Classify(std::string_view address) {
  if (address == kBonePosAddress) return Kind::kBone;
  if (address == kRootPosAddress) return Kind::kRoot;
  if (address == kTimeAddress) return Kind::kTime;
  if (address == kOkAddress) return Kind::kOk;
  return Kind::kOther;
}

// Positions are metres; beyond this a value is garbage, and root + rotated Hips could overflow.
constexpr float kMaxPosition = 1e6f;

// A transform message: name + 7 finite floats with a usable quaternion (extra args ignored).
bool ValidTransform(const osc::Message& m) {
  if (m.args.size() < 8) return false;
  if (m.args[0].type != 's' && m.args[0].type != 'S') return false;
  for (std::size_t k = 1; k < 8; ++k) {
    if (m.args[k].type != 'f' || !std::isfinite(m.args[k].f)) return false;
  }
  for (std::size_t k = 1; k < 4; ++k) {
    if (std::fabs(m.args[k].f) > kMaxPosition) return false;
  }
  const float n2 = m.args[4].f * m.args[4].f + m.args[5].f * m.args[5].f +
                   m.args[6].f * m.args[6].f + m.args[7].f * m.args[7].f;
  return n2 > 1e-12f && std::isfinite(n2);
}

void ReadTransform(const osc::Message& m, Eigen::Vector3f* p, Eigen::Quaternionf* q) {
  *p = FlipPosition(Eigen::Vector3f(m.args[1].f, m.args[2].f, m.args[3].f));
  *q = FlipRotation(Eigen::Quaternionf(m.args[7].f, m.args[4].f, m.args[5].f, m.args[6].f))
           .normalized();
}

class VmcDecoder final : public FrameDecoder {
 public:
  VmcDecoder() {
    const auto n = static_cast<std::size_t>(VmcHumanoidSkeleton().joint_count());
    MOTIF_CHECK(n == kHumanoidBones, "VMC humanoid bone count");
    current_.assign(n, Eigen::Quaternionf::Identity());
    pending_.assign(n, Eigen::Quaternionf::Identity());
    touched_.assign(n, 0);
  }

  const Skeleton& skeleton() const override { return VmcHumanoidSkeleton(); }
  const DecoderStats& stats() const override { return stats_; }
  const char* name() const override { return "vmc"; }

  void Feed(std::span<const std::uint8_t> datagram, FrameSink& sink) override {
    ++stats_.datagrams;
    if (!reader_.Read(datagram).ok()) {
      ++stats_.bad_packets;
      return;
    }
    // Validate first so that a bad message drops the datagram whole.
    for (const osc::Message& m : reader_.messages()) {
      const Kind k = Classify(m.address);
      if ((k == Kind::kRoot || k == Kind::kBone) && !ValidTransform(m)) {
        ++stats_.bad_packets;
        return;
      }
      if (k == Kind::kTime &&
          (m.args.empty() || m.args[0].type != 'f' || !std::isfinite(m.args[0].f))) {
        ++stats_.bad_packets;
        return;
      }
    }
    const bool bundle = datagram[0] == '#';
    const double t_before = pending_t_;
    bool bone_data = false;
    for (const osc::Message& m : reader_.messages()) {
      switch (Classify(m.address)) {
        case Kind::kRoot:
          ReadTransform(m, &pending_root_p_, &pending_root_q_);
          has_pending_ = bone_data = true;
          break;
        case Kind::kBone: {
          const int j = FindHumanoid(m.args[0].s);
          if (j < 0) {
            ++stats_.ignored_messages;
            break;
          }
          Eigen::Vector3f p;
          const auto u = static_cast<std::size_t>(j);
          ReadTransform(m, &p, &pending_[u]);
          touched_[u] = 1;
          if (j == 0) pending_hips_p_ = p;
          has_pending_ = bone_data = true;
          break;
        }
        case Kind::kTime:
          pending_t_ = m.args[0].f;
          break;
        case Kind::kOk:
          if (!bundle && has_pending_) EndFrame(sink);
          break;
        case Kind::kOther:
          ++stats_.ignored_messages;
          break;
      }
    }
    if (bundle && bone_data) {
      EndFrame(sink);
    } else if (bundle) {
      pending_t_ = t_before;  // a bundle without bones (e.g. only T) must not stamp the next frame
    }
  }

 private:
  static constexpr std::size_t kSteps = 16;

  double MedianStep() const {
    std::array<double, kSteps> v{};
    std::copy_n(steps_.begin(), step_count_, v.begin());
    auto mid = v.begin() + static_cast<std::ptrdiff_t>(step_count_ / 2);
    std::nth_element(v.begin(), mid, v.begin() + static_cast<std::ptrdiff_t>(step_count_));
    return *mid;
  }

  void Discard() {
    std::fill(touched_.begin(), touched_.end(), std::uint8_t{0});
    pending_root_p_ = root_p_;
    pending_root_q_ = root_q_;
    pending_hips_p_ = hips_p_;
    has_pending_ = false;
  }

  void EndFrame(FrameSink& sink) {
    const double t = pending_t_;
    pending_t_ = -1;
    if (t >= 0 && last_t_ >= 0) {
      if (t == last_t_) {
        ++stats_.duplicates;
        Discard();
        return;
      }
      if (t < last_t_) {
        ++stats_.reordered;
        Discard();
        return;
      }
      const double step = t - last_t_;
      if (step_count_ >= 3) {
        const double median = MedianStep();
        if (median > 0 && step > 1.5 * median) {
          stats_.gaps += std::max<std::int64_t>(0, std::llround(step / median) - 1);
        }
      }
      steps_[step_next_] = step;
      step_next_ = (step_next_ + 1) % kSteps;
      step_count_ = std::min(step_count_ + 1, kSteps);
    }
    if (t >= 0) last_t_ = t;
    for (std::size_t j = 0; j < current_.size(); ++j) {
      if (touched_[j]) current_[j] = pending_[j];
      touched_[j] = 0;
    }
    root_p_ = pending_root_p_;
    root_q_ = pending_root_q_;
    hips_p_ = pending_hips_p_;
    has_pending_ = false;
    // The skeleton has no separate root joint: fold the root transform into Hips.
    hips_out_ = (root_q_ * current_[0]).normalized();
    std::copy(current_.begin(), current_.end(), out_.begin());
    out_[0] = hips_out_;
    LiveFrame frame;
    frame.t = t;
    frame.sequence = -1;
    frame.root_position = root_p_ + root_q_ * hips_p_;
    frame.rotations = out_;
    ++stats_.frames;
    sink.OnFrame(frame);
  }

  osc::PacketReader reader_;
  DecoderStats stats_;
  std::vector<Eigen::Quaternionf> current_;  // last delivered local rotations (Hips without root)
  std::vector<Eigen::Quaternionf> pending_;
  std::vector<std::uint8_t> touched_;
  std::array<Eigen::Quaternionf, kHumanoidBones> out_ = [] {
    std::array<Eigen::Quaternionf, kHumanoidBones> a;
    a.fill(Eigen::Quaternionf::Identity());
    return a;
  }();
  Eigen::Quaternionf hips_out_ = Eigen::Quaternionf::Identity();
  Eigen::Vector3f root_p_ = Eigen::Vector3f::Zero(), pending_root_p_ = Eigen::Vector3f::Zero();
  Eigen::Quaternionf root_q_ = Eigen::Quaternionf::Identity(),
                     pending_root_q_ = Eigen::Quaternionf::Identity();
  Eigen::Vector3f hips_p_ = Eigen::Vector3f::Zero(), pending_hips_p_ = Eigen::Vector3f::Zero();
  bool has_pending_ = false;
  double pending_t_ = -1;
  double last_t_ = -1;
  std::array<double, kSteps> steps_{};
  std::size_t step_next_ = 0;
  std::size_t step_count_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Encoder rig tables: humanoid bone -> source joint name. Hips and the four leg bones are
// required; the rest is optional.

struct MapEntry {
  const char* humanoid;
  const char* source;
};

constexpr MapEntry kCmuAsf[] = {
    {"Hips", "root"}, {"Spine", "lowerback"}, {"Chest", "upperback"}, {"UpperChest", "thorax"},
    {"Neck", "lowerneck"}, {"Head", "head"},
    {"LeftShoulder", "lclavicle"}, {"LeftUpperArm", "lhumerus"}, {"LeftLowerArm", "lradius"},
    {"LeftHand", "lhand"}, {"LeftThumbProximal", "lthumb"}, {"LeftIndexProximal", "lfingers"},
    {"RightShoulder", "rclavicle"}, {"RightUpperArm", "rhumerus"}, {"RightLowerArm", "rradius"},
    {"RightHand", "rhand"}, {"RightThumbProximal", "rthumb"}, {"RightIndexProximal", "rfingers"},
    {"LeftUpperLeg", "lfemur"}, {"LeftLowerLeg", "ltibia"}, {"LeftFoot", "lfoot"},
    {"LeftToes", "ltoes"},
    {"RightUpperLeg", "rfemur"}, {"RightLowerLeg", "rtibia"}, {"RightFoot", "rfoot"},
    {"RightToes", "rtoes"},
};

// cgspeed "3dsMax-friendly" CMU BVH (tests/data/131_01.bvh): LeftShoulder is the upper arm.
constexpr MapEntry kCmuBvh[] = {
    {"Hips", "Hips"}, {"Spine", "lowerback"}, {"Chest", "Chest"}, {"UpperChest", "Chest2"},
    {"Neck", "lowerneck"}, {"Head", "Head"},
    {"LeftShoulder", "LeftCollar"}, {"LeftUpperArm", "LeftShoulder"}, {"LeftLowerArm", "LeftElbow"},
    {"LeftHand", "lhand"}, {"LeftThumbProximal", "LThumb"}, {"LeftIndexProximal", "LFingers"},
    {"RightShoulder", "RightCollar"}, {"RightUpperArm", "RightShoulder"},
    {"RightLowerArm", "RightElbow"}, {"RightHand", "rhand"}, {"RightThumbProximal", "RThumb"},
    {"RightIndexProximal", "RFingers"},
    {"LeftUpperLeg", "LeftHip"}, {"LeftLowerLeg", "LeftKnee"}, {"LeftFoot", "LeftAnkle"},
    {"LeftToes", "LeftToe"},
    {"RightUpperLeg", "RightHip"}, {"RightLowerLeg", "RightKnee"}, {"RightFoot", "RightAnkle"},
    {"RightToes", "RightToe"},
};

// cgspeed "MotionBuilder-friendly" CMU BVH: LeftShoulder is the clavicle, LeftArm the upper arm.
constexpr MapEntry kCmuBvhMb[] = {
    {"Hips", "Hips"}, {"Spine", "LowerBack"}, {"Chest", "Spine"}, {"UpperChest", "Spine1"},
    {"Neck", "Neck"}, {"Head", "Head"},
    {"LeftShoulder", "LeftShoulder"}, {"LeftUpperArm", "LeftArm"}, {"LeftLowerArm", "LeftForeArm"},
    {"LeftHand", "LeftHand"}, {"LeftThumbProximal", "LThumb"},
    {"LeftIndexProximal", "LeftHandIndex1"},
    {"RightShoulder", "RightShoulder"}, {"RightUpperArm", "RightArm"},
    {"RightLowerArm", "RightForeArm"}, {"RightHand", "RightHand"},
    {"RightThumbProximal", "RThumb"}, {"RightIndexProximal", "RightHandIndex1"},
    {"LeftUpperLeg", "LeftUpLeg"}, {"LeftLowerLeg", "LeftLeg"}, {"LeftFoot", "LeftFoot"},
    {"LeftToes", "LeftToeBase"},
    {"RightUpperLeg", "RightUpLeg"}, {"RightLowerLeg", "RightLeg"}, {"RightFoot", "RightFoot"},
    {"RightToes", "RightToeBase"},
};

// Mixamo (names may carry a "mixamorig:" prefix); fingers are generated in MixamoTable().
constexpr MapEntry kMixamoBody[] = {
    {"Hips", "Hips"}, {"Spine", "Spine"}, {"Chest", "Spine1"}, {"UpperChest", "Spine2"},
    {"Neck", "Neck"}, {"Head", "Head"},
    {"LeftShoulder", "LeftShoulder"}, {"LeftUpperArm", "LeftArm"}, {"LeftLowerArm", "LeftForeArm"},
    {"LeftHand", "LeftHand"},
    {"RightShoulder", "RightShoulder"}, {"RightUpperArm", "RightArm"},
    {"RightLowerArm", "RightForeArm"}, {"RightHand", "RightHand"},
    {"LeftUpperLeg", "LeftUpLeg"}, {"LeftLowerLeg", "LeftLeg"}, {"LeftFoot", "LeftFoot"},
    {"LeftToes", "LeftToeBase"},
    {"RightUpperLeg", "RightUpLeg"}, {"RightLowerLeg", "RightLeg"}, {"RightFoot", "RightFoot"},
    {"RightToes", "RightToeBase"},
};

// Bandai-Namco Research Motiondataset (joint_Root -> Hips ...; no upper chest, no fingers).
constexpr MapEntry kBandaiNamco[] = {
    {"Hips", "Hips"}, {"Spine", "Spine"}, {"Chest", "Chest"}, {"Neck", "Neck"}, {"Head", "Head"},
    {"LeftShoulder", "Shoulder_L"}, {"LeftUpperArm", "UpperArm_L"}, {"LeftLowerArm", "LowerArm_L"},
    {"LeftHand", "Hand_L"},
    {"RightShoulder", "Shoulder_R"}, {"RightUpperArm", "UpperArm_R"},
    {"RightLowerArm", "LowerArm_R"}, {"RightHand", "Hand_R"},
    {"LeftUpperLeg", "UpperLeg_L"}, {"LeftLowerLeg", "LowerLeg_L"}, {"LeftFoot", "Foot_L"},
    {"LeftToes", "Toes_L"},
    {"RightUpperLeg", "UpperLeg_R"}, {"RightLowerLeg", "LowerLeg_R"}, {"RightFoot", "Foot_R"},
    {"RightToes", "Toes_R"},
};

constexpr const char* kRequired[] = {"Hips", "LeftUpperLeg", "RightUpperLeg", "LeftLowerLeg",
                                     "RightLowerLeg"};

// Exact name, else case-insensitive, else "<prefix>:<name>" (Mixamo's "mixamorig:Hips").
int FindSource(const Skeleton& s, std::string_view name) {
  for (int j = 0; j < s.joint_count(); ++j) {
    if (s.names[static_cast<std::size_t>(j)] == name) return j;
  }
  for (int j = 0; j < s.joint_count(); ++j) {
    if (stream::EqualsIgnoreCase(s.names[static_cast<std::size_t>(j)], name)) return j;
  }
  for (int j = 0; j < s.joint_count(); ++j) {
    const std::string_view n = s.names[static_cast<std::size_t>(j)];
    const std::size_t colon = n.rfind(':');
    if (colon != std::string_view::npos && stream::EqualsIgnoreCase(n.substr(colon + 1), name)) return j;
  }
  return -1;
}

std::vector<std::pair<std::string, std::string>> Table(std::span<const MapEntry> entries) {
  std::vector<std::pair<std::string, std::string>> t;
  for (const MapEntry& e : entries) t.emplace_back(e.humanoid, e.source);
  return t;
}

std::vector<std::pair<std::string, std::string>> MixamoTable() {
  auto t = Table(kMixamoBody);
  const std::pair<const char*, const char*> fingers[] = {
      {"Thumb", "Thumb"}, {"Index", "Index"}, {"Middle", "Middle"}, {"Ring", "Ring"}, {"Little", "Pinky"}};
  const char* phalanx[] = {"Proximal", "Intermediate", "Distal"};
  for (const char* side : {"Left", "Right"}) {
    for (const auto& [unity, mixamo] : fingers) {
      for (int k = 0; k < 3; ++k) {
        t.emplace_back(std::string(side) + unity + phalanx[k],
                       std::string(side) + "Hand" + mixamo + std::to_string(k + 1));
      }
    }
  }
  return t;
}

// Source joints from the root down to j (inclusive), root first.
std::vector<int> PathFromRoot(const Skeleton& s, int j) {
  std::vector<int> p;
  for (; j >= 0; j = s.parents[static_cast<std::size_t>(j)]) p.push_back(j);
  std::reverse(p.begin(), p.end());
  return p;
}

float PathLength(const Skeleton& s, int from, int to) {
  float len = 0;
  for (int j = to; j >= 0 && j != from; j = s.parents[static_cast<std::size_t>(j)]) {
    len += s.offsets[static_cast<std::size_t>(j)].norm();
  }
  return len;
}

}  // namespace

const Skeleton& VmcHumanoidSkeleton() {
  static const Skeleton skeleton = BuildHumanoid();
  return skeleton;
}

std::unique_ptr<FrameDecoder> MakeVmcDecoder() { return std::make_unique<VmcDecoder>(); }

Result<VmcEncoder> VmcEncoder::Create(const Skeleton& source) {
  if (!source.IsValid() || source.joint_count() == 0) {
    return InvalidArgument("VMC encoder: the source skeleton is empty or malformed");
  }
  const Skeleton& human = VmcHumanoidSkeleton();
  VmcEncoder enc;
  std::vector<std::pair<std::string, std::string>> table;
  auto has = [&source](const char* n) { return FindSource(source, n) >= 0; };
  if (has("Hips") && has("LeftUpperLeg") && has("LeftLowerLeg")) {
    enc.rig_ = "vmc-humanoid";
    for (const auto& n : human.names) table.emplace_back(n, n);
  } else if (has("lfemur") || has("lhumerus")) {
    enc.rig_ = "cmu-asf";
    table = Table(kCmuAsf);
  } else if (has("LeftCollar") && has("LeftElbow")) {
    enc.rig_ = "cmu-bvh";
    table = Table(kCmuBvh);
  } else if (has("UpperArm_L") && has("LowerLeg_L")) {
    enc.rig_ = "bandai-namco";
    table = Table(kBandaiNamco);
  } else if (has("LeftForeArm") && has("LeftUpLeg")) {
    if (has("LowerBack")) {
      enc.rig_ = "cmu-bvh-mb";
      table = Table(kCmuBvhMb);
    } else {
      enc.rig_ = "mixamo";
      table = MixamoTable();
    }
  } else {
    return InvalidArgument(
        "VMC encoder: unknown rig (expected CMU ASF/BVH, Bandai-Namco, Mixamo or humanoid joint "
        "names; none of lfemur, LeftHip+LeftCollar, UpperLeg_L, LeftUpLeg found)");
  }
  enc.source_joint_count_ = source.joint_count();
  enc.source_joint_.assign(static_cast<std::size_t>(human.joint_count()), -1);
  for (const auto& [h, src] : table) {
    const int hj = human.Find(h);
    MOTIF_CHECK(hj >= 0, "VMC rig table names an unknown humanoid bone");
    enc.source_joint_[static_cast<std::size_t>(hj)] = FindSource(source, src);
  }
  for (const char* req : kRequired) {
    if (enc.source_joint_[static_cast<std::size_t>(human.Find(req))] < 0) {
      std::string src;
      for (const auto& [h, s] : table) {
        if (h == req) src = s;
      }
      return InvalidArgument("VMC encoder: rig '" + enc.rig_ + "' has no joint '" + src +
                             "' for the humanoid " + req);
    }
  }
  // Two humanoid bones on one source joint would double its rotation.
  for (std::size_t a = 0; a < enc.source_joint_.size(); ++a) {
    for (std::size_t b = a + 1; b < enc.source_joint_.size(); ++b) {
      if (enc.source_joint_[a] >= 0 && enc.source_joint_[a] == enc.source_joint_[b]) {
        return InvalidArgument("VMC encoder: source joint '" +
                               source.names[static_cast<std::size_t>(enc.source_joint_[a])] +
                               "' maps to both " + human.names[a] + " and " + human.names[b]);
      }
    }
  }
  for (int h = 0; h < human.joint_count(); ++h) {
    const int s = enc.source_joint_[static_cast<std::size_t>(h)];
    if (s < 0) continue;
    int anchor = human.parents[static_cast<std::size_t>(h)];
    while (anchor >= 0 && enc.source_joint_[static_cast<std::size_t>(anchor)] < 0) {
      anchor = human.parents[static_cast<std::size_t>(anchor)];
    }
    const std::vector<int> down = PathFromRoot(source, s);
    const std::vector<int> up =
        anchor >= 0 ? PathFromRoot(source, enc.source_joint_[static_cast<std::size_t>(anchor)])
                    : std::vector<int>{};
    std::size_t common = 0;
    while (common < up.size() && common < down.size() && up[common] == down[common]) ++common;
    Chain c;
    c.bone = h;
    c.up_begin = static_cast<std::uint32_t>(enc.chain_.size());
    enc.chain_.insert(enc.chain_.end(), up.begin() + static_cast<std::ptrdiff_t>(common), up.end());
    c.up_end = c.down_begin = static_cast<std::uint32_t>(enc.chain_.size());
    enc.chain_.insert(enc.chain_.end(), down.begin() + static_cast<std::ptrdiff_t>(common),
                      down.end());
    c.down_end = static_cast<std::uint32_t>(enc.chain_.size());
    enc.chains_.push_back(c);
  }
  // Metres: the hip-to-ankle length of the source is taken as 0.85 m.
  const int upper = enc.source_joint_[static_cast<std::size_t>(human.Find("LeftUpperLeg"))];
  const int foot = enc.source_joint_[static_cast<std::size_t>(human.Find("LeftFoot"))];
  const float leg = foot >= 0 ? PathLength(source, upper, foot) : 0.0f;
  enc.scale_ = leg > 1e-6f && std::isfinite(leg) ? 0.85f / leg : 1.0f;
  return enc;
}

void VmcEncoder::MapFrame(const Clip& clip, std::size_t frame, Eigen::Vector3f* root_position,
                          std::span<Eigen::Quaternionf> rotations) const {
  MOTIF_CHECK(clip.skeleton.joint_count() == source_joint_count_, "VMC encoder: clip of another rig");
  MOTIF_CHECK(frame < clip.frame_count(), "VMC encoder: frame out of range");
  MOTIF_CHECK(rotations.size() == source_joint_.size(), "VMC encoder: rotations size");
  const std::span<const Eigen::Quaternionf> pose = clip.Pose(frame);
  std::fill(rotations.begin(), rotations.end(), Eigen::Quaternionf::Identity());
  for (const Chain& c : chains_) {
    Eigen::Quaternionf up = Eigen::Quaternionf::Identity();
    for (std::uint32_t k = c.up_begin; k < c.up_end; ++k) up = up * pose[static_cast<std::size_t>(chain_[k])];
    Eigen::Quaternionf down = Eigen::Quaternionf::Identity();
    for (std::uint32_t k = c.down_begin; k < c.down_end; ++k) {
      down = down * pose[static_cast<std::size_t>(chain_[k])];
    }
    rotations[static_cast<std::size_t>(c.bone)] = (up.conjugate() * down).normalized();
  }
  if (root_position != nullptr) *root_position = clip.root_positions[frame] * scale_;
}

void VmcEncoder::Write(const Clip& clip, std::size_t frame, double t, bool bundle,
                       std::vector<std::uint8_t>* out,
                       std::vector<std::vector<std::uint8_t>>* list) const {
  std::array<Eigen::Quaternionf, kHumanoidBones> rot;
  Eigen::Vector3f root = Eigen::Vector3f::Zero();
  MapFrame(clip, frame, &root, rot);
  const Skeleton& human = VmcHumanoidSkeleton();
  std::optional<osc::Writer> bundle_writer;
  if (bundle) {
    out->clear();
    bundle_writer.emplace(out);
    bundle_writer->BeginBundle(osc::kImmediately);
  }
  std::size_t next = 0;
  // Bundle mode: every message goes into the one bundle. Message mode: one datagram each
  // (the inner buffers are reused, so no allocation once they have grown).
  auto emit = [&](auto&& body) {
    if (bundle) {
      body(*bundle_writer);
      return;
    }
    if (list->size() <= next) list->emplace_back();
    std::vector<std::uint8_t>* buf = &(*list)[next++];
    buf->clear();
    osc::Writer w(buf);
    body(w);
  };
  auto transform = [](osc::Writer& w, const Eigen::Vector3f& p, const Eigen::Quaternionf& q) {
    const Eigen::Vector3f up = FlipPosition(p);
    const Eigen::Quaternionf uq = FlipRotation(q);
    w.Float(up.x()).Float(up.y()).Float(up.z());
    w.Float(uq.x()).Float(uq.y()).Float(uq.z()).Float(uq.w());
  };
  emit([&](osc::Writer& w) {
    w.BeginMessage(kRootPosAddress).String("root");
    transform(w, Eigen::Vector3f::Zero(), Eigen::Quaternionf::Identity());
    w.EndMessage();
  });
  for (const Chain& c : chains_) {
    const auto b = static_cast<std::size_t>(c.bone);
    emit([&](osc::Writer& w) {
      w.BeginMessage(kBonePosAddress).String(human.names[b]);
      transform(w, c.bone == 0 ? root : human.offsets[b], rot[b]);
      w.EndMessage();
    });
  }
  emit([&](osc::Writer& w) { w.BeginMessage(kTimeAddress).Float(static_cast<float>(t)).EndMessage(); });
  // loaded = 1, calibration state = 3 (calibrated), calibration mode = 0 (normal).
  emit([&](osc::Writer& w) { w.BeginMessage(kOkAddress).Int(1).Int(3).Int(0).EndMessage(); });
  if (bundle) {
    bundle_writer->EndBundle();
  } else {
    list->resize(next);
  }
}

void VmcEncoder::EncodeFrame(const Clip& clip, std::size_t frame, double t,
                             std::vector<std::uint8_t>* out) const {
  Write(clip, frame, t, true, out, nullptr);
}

void VmcEncoder::EncodeFrameMessages(const Clip& clip, std::size_t frame, double t,
                                     std::vector<std::vector<std::uint8_t>>* datagrams) const {
  Write(clip, frame, t, false, nullptr, datagrams);
}

}  // namespace motif
