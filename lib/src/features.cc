// SPDX-License-Identifier: MIT
// Pose features and the pose distance of "Mining Motifs from Human Motion" (Meng, Yuan, Hans,
// Wu; Eurographics 2008 short paper), section 2.1 step 1.
#include "motif/motion/features.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "motif/motion/rotation.h"

namespace motif {
namespace {

char Lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

std::vector<JointWeightRule> Rules(std::initializer_list<const char*> ones) {
  std::vector<JointWeightRule> r;
  for (const char* p : ones) r.push_back({p, 1.0f});
  return r;
}

bool HasJoint(const Skeleton& s, std::string_view name) {
  for (const auto& n : s.names) {
    if (GlobMatch(name, n)) return true;
  }
  return false;
}

}  // namespace

bool GlobMatch(std::string_view pattern, std::string_view name) {
  // Iterative glob with backtracking on the last '*'.
  std::size_t p = 0, n = 0, star = std::string_view::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || Lower(pattern[p]) == Lower(name[n]))) {
      ++p;
      ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = n;
    } else if (star != std::string_view::npos) {
      p = star + 1;
      n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

WeightPreset PresetWeights(const Skeleton& s) {
  if (HasJoint(s, "lhumerus") || HasJoint(s, "lfemur")) {
    return {"cmu-asf", Rules({"root", "lowerback", "upperback", "thorax", "lhumerus", "rhumerus",
                              "lradius", "rradius", "lfemur", "rfemur", "ltibia", "rtibia"})};
  }
  if (HasJoint(s, "LeftCollar") && HasJoint(s, "LeftElbow")) {
    // cgspeed "3dsMax-friendly" CMU rig: LeftShoulder is the upper arm, LeftHip the thigh.
    return {"cmu-bvh", Rules({"Hips", "lowerback", "Chest", "Chest2", "LeftShoulder",
                              "RightShoulder", "LeftElbow", "RightElbow", "LeftHip", "RightHip",
                              "LeftKnee", "RightKnee"})};
  }
  if (HasJoint(s, "UpperArm_L") && HasJoint(s, "LowerLeg_L")) {
    return {"bandai-namco", Rules({"Hips", "Spine", "Chest", "UpperArm_L", "UpperArm_R",
                                   "LowerArm_L", "LowerArm_R", "UpperLeg_L", "UpperLeg_R",
                                   "LowerLeg_L", "LowerLeg_R"})};
  }
  if (HasJoint(s, "*LeftForeArm") && HasJoint(s, "*LeftUpLeg")) {
    // Mixamo and the CMU MotionBuilder conversion: LeftShoulder is the clavicle, LeftArm the
    // upper arm. Names may carry a "mixamorig:" prefix.
    return {"mixamo", Rules({"*Hips", "*Spine", "*Spine1", "*Spine2", "*LeftArm", "*RightArm",
                             "*LeftForeArm", "*RightForeArm", "*LeftUpLeg", "*RightUpLeg",
                             "*LeftLeg", "*RightLeg"})};
  }
  if (HasJoint(s, "LeftUpperArm") && HasJoint(s, "LeftLowerLeg")) {
    // Unity HumanBodyBones as sent by VMC (VmcHumanoidSkeleton in motif::stream).
    return {"vmc-humanoid", Rules({"Hips", "Spine", "Chest", "LeftUpperArm", "RightUpperArm",
                                   "LeftLowerArm", "RightLowerArm", "LeftUpperLeg",
                                   "RightUpperLeg", "LeftLowerLeg", "RightLowerLeg"})};
  }
  return {"generic",
          Rules({"root", "hips", "pelvis", "*spine*", "*chest*", "*back*", "*upperarm*",
                 "*upper_arm*", "*humerus", "*forearm*", "*lowerarm*", "*lower_arm*", "*elbow*",
                 "*radius", "*upleg*", "*upperleg*", "*upper_leg*", "*thigh*", "*femur",
                 "*knee*", "*lowerleg*", "*lower_leg*", "*shin*", "*calf*", "*tibia"})};
}

std::vector<float> ResolveJointWeights(const Skeleton& skeleton,
                                       std::span<const JointWeightRule> overrides) {
  const WeightPreset preset = PresetWeights(skeleton);
  std::vector<float> w(skeleton.names.size(), 0.0f);
  for (std::size_t j = 0; j < w.size(); ++j) {
    bool done = false;
    for (const auto& r : overrides) {
      if (GlobMatch(r.pattern, skeleton.names[j])) {
        w[j] = r.weight;
        done = true;
        break;
      }
    }
    if (done) continue;
    for (const auto& r : preset.rules) {
      if (GlobMatch(r.pattern, skeleton.names[j])) {
        w[j] = r.weight;
        break;
      }
    }
  }
  return w;
}

Result<std::vector<JointWeightRule>> ParseWeightRules(const std::string& text) {
  std::vector<JointWeightRule> rules;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    const std::string item = text.substr(start, end - start);
    start = end + 1;
    if (item.empty()) {
      if (end == text.size()) break;
      continue;
    }
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      return InvalidArgument("weight rule '" + item + "': expected PATTERN=WEIGHT");
    }
    char* parse_end = nullptr;
    const std::string num = item.substr(eq + 1);
    const double w = std::strtod(num.c_str(), &parse_end);
    if (parse_end != num.c_str() + num.size() || !std::isfinite(w) || w < 0 || w > 1e3) {
      return InvalidArgument("weight rule '" + item + "': expected a weight between 0 and 1000");
    }
    rules.push_back({item.substr(0, eq), static_cast<float>(w)});
    if (end == text.size()) break;
  }
  return rules;
}

Result<FeatureEncoder> FeatureEncoder::Create(const Skeleton& skeleton,
                                              const FeatureConfig& config) {
  if (!skeleton.IsValid() || skeleton.joint_count() == 0) {
    return InvalidArgument("skeleton is empty or malformed");
  }
  const float up_norm = config.up.norm();
  if (!(up_norm > 0.5f && up_norm < 2.0f)) return InvalidArgument("up axis must be a unit vector");
  for (const auto& r : config.weight_overrides) {
    if (!(r.weight >= 0) || !std::isfinite(r.weight)) {
      return InvalidArgument("joint weight for '" + r.pattern + "' must be finite and >= 0");
    }
  }
  FeatureEncoder enc;
  enc.rig_ = PresetWeights(skeleton).rig;
  enc.joint_count_ = skeleton.joint_count();
  enc.remove_heading_ = config.remove_heading;
  enc.up_ = config.up / up_norm;
  const std::vector<float> w = ResolveJointWeights(skeleton, config.weight_overrides);
  std::vector<bool> weighted_ancestor(w.size(), false);
  for (std::size_t j = 0; j < w.size(); ++j) {
    const int p = skeleton.parents[j];
    weighted_ancestor[j] = p >= 0 && (weighted_ancestor[p] || w[p] > 0);
    if (w[j] <= 0) continue;
    if (enc.pelvis_ < 0 && !weighted_ancestor[j]) enc.pelvis_ = static_cast<int>(j);
    enc.joints_.push_back(static_cast<int>(j));
    enc.weights_.push_back(w[j]);
    enc.weights_sq_.push_back(w[j] * w[j]);
  }
  if (enc.joints_.empty()) {
    return InvalidArgument("no joint has a positive weight (rig '" + enc.rig_ +
                           "'); give weights with --weights PATTERN=W,...");
  }
  for (int j = enc.pelvis_; j >= 0; j = skeleton.parents[j]) enc.pelvis_chain_.push_back(j);
  std::reverse(enc.pelvis_chain_.begin(), enc.pelvis_chain_.end());
  return enc;
}

void FeatureEncoder::Encode(std::span<const Eigen::Quaternionf> pose, std::span<float> out) const {
  MOTIF_DCHECK(static_cast<int>(pose.size()) == joint_count_, "pose size");
  MOTIF_DCHECK(static_cast<int>(out.size()) == dims(), "feature size");
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const int j = joints_[i];
    Eigen::Quaternionf q;
    if (j == pelvis_) {
      q = Eigen::Quaternionf::Identity();
      for (int c : pelvis_chain_) q = q * pose[static_cast<std::size_t>(c)];
      if (remove_heading_) q = RemoveHeading(q.normalized(), up_);
    } else {
      q = pose[static_cast<std::size_t>(j)];
    }
    q = CanonicalSign(q.normalized());
    const float wk = weights_[i];
    float* o = out.data() + 4 * i;
    o[0] = wk * q.x();
    o[1] = wk * q.y();
    o[2] = wk * q.z();
    o[3] = wk * q.w();
  }
}

void FeatureEncoder::Lift(std::span<const float> feature, std::span<float> out) const {
  constexpr float kInvSqrt2 = 0.70710678118654752f;
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    const float* x = feature.data() + 4 * i;
    const float wk = weights_[i];
    const float inv = wk > 0 ? 1.0f / wk : 0.0f;
    const float q[4] = {x[0] * inv, x[1] * inv, x[2] * inv, x[3] * inv};
    float* o = out.data() + 10 * i;
    int n = 0;
    for (int a = 0; a < 4; ++a) {
      o[n++] = wk * kInvSqrt2 * q[a] * q[a];
      for (int b = a + 1; b < 4; ++b) o[n++] = wk * q[a] * q[b];  // sqrt(2)/sqrt(2) = 1
    }
  }
}

float PoseDistanceBounded(const float* a, const float* b, std::span<const float> weights_sq,
                          float limit) {
  // Four joints at a time, with the early exit between blocks. Every dot product is summed as
  // (x0 y0 + x2 y2) + (x1 y1 + x3 y3) and every block as (s0 + s1) + (s2 + s3) on both paths, so
  // the SIMD and the portable code give the same bits. A short last block counts absent joints
  // as weight 0 (term 0).
  const std::size_t n = weights_sq.size();
  float d = 0;
#if defined(__SSE2__)
  const __m128 sign = _mm_set1_ps(-0.0f);
  const __m128 zero = _mm_setzero_ps();
  auto block = [&](__m128 p0, __m128 p1, __m128 p2, __m128 p3, __m128 w) {
    // (p_j0 + p_j2, p_j1 + p_j3) per joint, then the two halves: four dot products.
    const __m128 s01 = _mm_add_ps(_mm_unpacklo_ps(p0, p1), _mm_unpackhi_ps(p0, p1));
    const __m128 s23 = _mm_add_ps(_mm_unpacklo_ps(p2, p3), _mm_unpackhi_ps(p2, p3));
    const __m128 dot = _mm_add_ps(_mm_movelh_ps(s01, s23), _mm_movehl_ps(s23, s01));
    const __m128 diff = _mm_sub_ps(w, _mm_andnot_ps(sign, dot));
    const __m128 t = _mm_sqrt_ps(_mm_max_ps(zero, _mm_add_ps(diff, diff)));
    // (t0 + t1) + (t2 + t3)
    const __m128 h = _mm_add_ps(t, _mm_shuffle_ps(t, t, _MM_SHUFFLE(2, 3, 0, 1)));
    return _mm_cvtss_f32(_mm_add_ss(h, _mm_movehl_ps(h, h)));
  };
  auto mul = [&](std::size_t j) { return _mm_mul_ps(_mm_loadu_ps(a + 4 * j), _mm_loadu_ps(b + 4 * j)); };
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    d += block(mul(k), mul(k + 1), mul(k + 2), mul(k + 3), _mm_loadu_ps(weights_sq.data() + k));
    if (d > limit) return d;
  }
  if (k < n) {
    const std::size_t m = n - k;
    alignas(16) float w[4] = {0, 0, 0, 0};
    for (std::size_t j = 0; j < m; ++j) w[j] = weights_sq[k + j];
    d += block(mul(k), m > 1 ? mul(k + 1) : zero, m > 2 ? mul(k + 2) : zero, zero, _mm_load_ps(w));
  }
#else
  for (std::size_t k = 0; k < n; k += 4) {
    const std::size_t m = std::min<std::size_t>(4, n - k);
    float t[4] = {0, 0, 0, 0};
    for (std::size_t j = 0; j < m; ++j) {
      const float* x = a + 4 * (k + j);
      const float* y = b + 4 * (k + j);
      const float dot = (x[0] * y[0] + x[2] * y[2]) + (x[1] * y[1] + x[3] * y[3]);
      const float diff = weights_sq[k + j] - std::fabs(dot);
      t[j] = std::sqrt(std::max(0.0f, diff + diff));
    }
    d += (t[0] + t[1]) + (t[2] + t[3]);
    if (d > limit) return d;
  }
#endif
  return d;
}

float PoseDistance(const float* a, const float* b, std::span<const float> weights_sq) {
  return PoseDistanceBounded(a, b, weights_sq, std::numeric_limits<float>::infinity());
}

EpsilonEstimate EstimateEpsilon(std::span<const float> features, int dims,
                                std::span<const float> weights_sq, int sample_pairs,
                                std::uint64_t seed, EpsilonRule rule, int min_gap) {
  EpsilonEstimate e;
  if (dims <= 0) return e;
  const std::size_t n = features.size() / static_cast<std::size_t>(dims);
  const std::size_t gap = static_cast<std::size_t>(std::max(1, min_gap));
  if (n < 2 || sample_pairs <= 0) return e;
  if (n <= gap) return EstimateEpsilon(features, dims, weights_sq, sample_pairs, seed, rule, 1);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  // j = i + gap + r (mod n), so |i - j| >= gap on the circle of frames, without rejection.
  std::uniform_int_distribution<std::size_t> offset(0, n - 2 * std::min(gap, n / 2));
  std::vector<float> d(static_cast<std::size_t>(sample_pairs));
  double sum = 0, sum_sq = 0;
  for (auto& v : d) {
    const std::size_t i = pick(rng);
    const std::size_t j = (i + std::min(gap, n / 2) + offset(rng)) % n;
    v = PoseDistance(features.data() + i * static_cast<std::size_t>(dims),
                     features.data() + j * static_cast<std::size_t>(dims), weights_sq);
    sum += v;
    sum_sq += static_cast<double>(v) * v;
  }
  const double count = static_cast<double>(d.size());
  e.pairs = sample_pairs;
  e.mean = sum / count;
  e.stddev = std::sqrt(std::max(0.0, sum_sq / count - e.mean * e.mean));
  e.paper = e.mean - 2.0 * e.stddev;
  // Phi(-2) = 0.02275: the quantile a normal sample puts at mu - 2 sigma.
  const auto q = static_cast<std::size_t>(0.02275 * count);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(q), d.end());
  e.quantile = d[q];
  e.epsilon = rule == EpsilonRule::kPaper ? e.paper : e.quantile;
  if (!(e.epsilon > 0)) e.epsilon = e.mean / 4.0;
  return e;
}

}  // namespace motif
