// SPDX-License-Identifier: MIT
#include "motif/motion/features.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "support/motion_gen.h"

namespace motif {
namespace {

using testing::CmuLikeSkeleton;
using testing::RandomPose;

Skeleton Named(std::initializer_list<const char*> names) {
  Skeleton s;
  int i = 0;
  for (const char* n : names) {
    s.names.push_back(n);
    s.parents.push_back(i - 1);
    s.offsets.emplace_back(0.f, 0.f, 0.f);
    ++i;
  }
  return s;
}

int WeightedCount(const Skeleton& s) {
  int n = 0;
  for (float w : ResolveJointWeights(s, {})) n += w > 0;
  return n;
}

TEST(GlobMatch, CaseInsensitiveWithWildcards) {
  EXPECT_TRUE(GlobMatch("LeftArm", "leftarm"));
  EXPECT_TRUE(GlobMatch("*LeftArm", "mixamorig:LeftArm"));
  EXPECT_FALSE(GlobMatch("*LeftArm", "LeftArmRoll"));
  EXPECT_TRUE(GlobMatch("l?umerus", "lhumerus"));
  EXPECT_TRUE(GlobMatch("*spine*", "Spine1"));
  EXPECT_FALSE(GlobMatch("hips", "hip"));
  EXPECT_TRUE(GlobMatch("*", ""));
}

TEST(WeightPresets, CmuAsfNamesGiveThePapersTwelveJoints) {
  const Skeleton s = Named({"root", "lhipjoint", "lfemur", "ltibia", "lfoot", "ltoes", "rhipjoint",
                            "rfemur", "rtibia", "rfoot", "rtoes", "lowerback", "upperback",
                            "thorax", "lowerneck", "upperneck", "head", "lclavicle", "lhumerus",
                            "lradius", "lwrist", "lhand", "lfingers", "lthumb", "rclavicle",
                            "rhumerus", "rradius", "rwrist", "rhand", "rfingers", "rthumb"});
  EXPECT_EQ(PresetWeights(s).rig, "cmu-asf");
  EXPECT_EQ(WeightedCount(s), 12);
  const auto w = ResolveJointWeights(s, {});
  EXPECT_EQ(w[static_cast<std::size_t>(s.Find("lwrist"))], 0.f);
  EXPECT_EQ(w[static_cast<std::size_t>(s.Find("ltoes"))], 0.f);
  EXPECT_EQ(w[static_cast<std::size_t>(s.Find("rtibia"))], 1.f);
}

TEST(WeightPresets, CmuBvhRig) {
  const Skeleton s = Named({"Hips", "LHipJoint", "LeftHip", "LeftKnee", "LeftAnkle", "LeftToe",
                            "RHipJoint", "RightHip", "RightKnee", "RightAnkle", "RightToe",
                            "lowerback", "Chest", "Chest2", "lowerneck", "Neck", "Head",
                            "LeftCollar", "LeftShoulder", "LeftElbow", "LeftWrist", "lhand",
                            "LFingers", "LThumb", "RightCollar", "RightShoulder", "RightElbow",
                            "RightWrist", "rhand", "RFingers", "RThumb"});
  EXPECT_EQ(PresetWeights(s).rig, "cmu-bvh");
  EXPECT_EQ(WeightedCount(s), 12);
}

TEST(WeightPresets, BandaiNamcoRig) {
  const Skeleton s = Named({"joint_Root", "Hips", "Spine", "Chest", "Neck", "Head", "Shoulder_L",
                            "UpperArm_L", "LowerArm_L", "Hand_L", "Shoulder_R", "UpperArm_R",
                            "LowerArm_R", "Hand_R", "UpperLeg_L", "LowerLeg_L", "Foot_L",
                            "Toes_L", "UpperLeg_R", "LowerLeg_R", "Foot_R", "Toes_R"});
  EXPECT_EQ(PresetWeights(s).rig, "bandai-namco");
  EXPECT_EQ(WeightedCount(s), 11);
  EXPECT_EQ(ResolveJointWeights(s, {})[0], 0.f);  // joint_Root
}

TEST(WeightPresets, MixamoRig) {
  const Skeleton s = Named({"mixamorig:Hips", "mixamorig:Spine", "mixamorig:LeftShoulder",
                            "mixamorig:LeftArm", "mixamorig:LeftForeArm", "mixamorig:LeftHand",
                            "mixamorig:LeftUpLeg", "mixamorig:LeftLeg", "mixamorig:LeftFoot"});
  EXPECT_EQ(PresetWeights(s).rig, "mixamo");
  const auto w = ResolveJointWeights(s, {});
  EXPECT_EQ(w[2], 0.f);  // clavicle
  EXPECT_EQ(w[3], 1.f);
  EXPECT_EQ(w[5], 0.f);
}

TEST(WeightPresets, OverridesComeFirst) {
  const Skeleton s = CmuLikeSkeleton();
  const std::vector<JointWeightRule> o = {{"head", 0.5f}, {"l*", 2.f}};
  const auto w = ResolveJointWeights(s, o);
  EXPECT_EQ(w[static_cast<std::size_t>(s.Find("head"))], 0.5f);
  EXPECT_EQ(w[static_cast<std::size_t>(s.Find("lwrist"))], 2.f);
  EXPECT_EQ(w[static_cast<std::size_t>(s.Find("rradius"))], 1.f);
}

TEST(ParseWeightRules, GoodAndBad) {
  auto r = ParseWeightRules("head=0.5,l*=2");
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[1].pattern, "l*");
  EXPECT_FLOAT_EQ((*r)[1].weight, 2.f);
  for (const char* bad : {"head", "=1", "head=", "head=-1", "head=abc", "head=nan"}) {
    EXPECT_FALSE(ParseWeightRules(bad).ok()) << bad;
  }
}

TEST(FeatureEncoder, RejectsSkeletonWithoutWeightedJoints) {
  const Skeleton s = Named({"a", "b"});
  auto e = FeatureEncoder::Create(s, {});
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.error().message.find("--weights"), std::string::npos);
}

class DistanceProperty : public ::testing::TestWithParam<int> {};

TEST_P(DistanceProperty, SymmetricZeroSignInvariantAndLiftBound) {
  std::mt19937 rng(static_cast<unsigned>(GetParam()));
  const Skeleton s = CmuLikeSkeleton();
  FeatureConfig cfg;
  cfg.weight_overrides = {{"head", 0.7f}};
  auto enc = FeatureEncoder::Create(s, cfg);
  ASSERT_TRUE(enc.ok());
  const int d = enc->dims();
  std::vector<float> a(static_cast<std::size_t>(d)), b(a.size()), a2(a.size());
  std::vector<float> la(static_cast<std::size_t>(enc->lift_dims())), lb(la.size());
  for (int trial = 0; trial < 200; ++trial) {
    auto pa = RandomPose(rng, s.joint_count());
    auto pb = RandomPose(rng, s.joint_count(), trial % 2 ? 0.3f : 3.14f);
    enc->Encode(pa, a);
    enc->Encode(pb, b);
    const float dab = PoseDistance(a.data(), b.data(), enc->weights_squared());
    EXPECT_FLOAT_EQ(dab, PoseDistance(b.data(), a.data(), enc->weights_squared()));
    EXPECT_NEAR(PoseDistance(a.data(), a.data(), enc->weights_squared()), 0.f, 2e-3f);
    // q -> -q on every joint leaves the feature and the distance unchanged.
    for (auto& q : pa) q.coeffs() = -q.coeffs();
    enc->Encode(pa, a2);
    for (int i = 0; i < d; ++i) EXPECT_NEAR(a[static_cast<std::size_t>(i)], a2[static_cast<std::size_t>(i)], 1e-6f);
    // Flipping the stored sign of one joint's block keeps D.
    std::vector<float> bflip = b;
    for (int c = 0; c < 4; ++c) bflip[static_cast<std::size_t>(4 + c)] *= -1.f;
    EXPECT_NEAR(PoseDistance(a.data(), bflip.data(), enc->weights_squared()), dab, 1e-4f);
    // The lift's L2 never exceeds D.
    enc->Lift(a, la);
    enc->Lift(b, lb);
    double l2 = 0;
    for (std::size_t i = 0; i < la.size(); ++i) l2 += (la[i] - lb[i]) * (la[i] - lb[i]);
    EXPECT_LE(std::sqrt(l2), dab + 1e-4);
    // The 4-d feature L2 is bounded by D where each joint's signs agree (x.y >= 0).
    double f2 = 0;
    bool agree = true;
    for (int k = 0; k < enc->weighted_joint_count(); ++k) {
      double dot = 0;
      for (int c = 0; c < 4; ++c) {
        const auto i = static_cast<std::size_t>(4 * k + c);
        dot += a[i] * b[i];
        f2 += (a[i] - b[i]) * (a[i] - b[i]);
      }
      agree = agree && dot >= 0;
    }
    if (agree) {
      EXPECT_LE(std::sqrt(f2), dab + 1e-4);
    }
    // Bounded variant agrees below the limit and exceeds it above.
    EXPECT_NEAR(PoseDistanceBounded(a.data(), b.data(), enc->weights_squared(), 1e9f), dab, 1e-5f);
    EXPECT_GT(PoseDistanceBounded(a.data(), b.data(), enc->weights_squared(), dab * 0.5f), dab * 0.5f);
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, DistanceProperty, ::testing::Values(1, 2, 3, 4, 5));

TEST(PoseDistance, MatchesTheDefinitionForEveryJointCount) {
  // The kernel works on blocks of four joints; 1..13 joints cover full and short last blocks.
  std::mt19937 rng(7);
  std::normal_distribution<float> normal(0.f, 1.f);
  std::uniform_real_distribution<float> weight(0.f, 2.f);
  for (int joints = 1; joints <= 13; ++joints) {
    for (int trial = 0; trial < 50; ++trial) {
      std::vector<float> a(static_cast<std::size_t>(4 * joints)), b(a.size()), w2(static_cast<std::size_t>(joints));
      double want = 0;
      for (int k = 0; k < joints; ++k) {
        const float w = trial % 5 == 0 && k % 3 == 0 ? 0.f : weight(rng);
        w2[static_cast<std::size_t>(k)] = w * w;
        float qa[4], qb[4], na = 0, nb = 0;
        for (int c = 0; c < 4; ++c) {
          qa[c] = normal(rng);
          // Near neighbours as well as far poses: the square roots near 0 are the hard part.
          qb[c] = trial % 2 == 0 ? qa[c] + 0.05f * normal(rng) : normal(rng);
          na += qa[c] * qa[c];
          nb += qb[c] * qb[c];
        }
        double plus = 0, minus = 0;
        for (int c = 0; c < 4; ++c) {
          const auto i = static_cast<std::size_t>(4 * k + c);
          a[i] = w * qa[c] / std::sqrt(na);
          b[i] = w * qb[c] / std::sqrt(nb);
          minus += (static_cast<double>(a[i]) - b[i]) * (static_cast<double>(a[i]) - b[i]);
          plus += (static_cast<double>(a[i]) + b[i]) * (static_cast<double>(a[i]) + b[i]);
        }
        want += std::sqrt(std::min(minus, plus));
      }
      const float got = PoseDistance(a.data(), b.data(), w2);
      EXPECT_NEAR(got, want, 2e-3 * joints) << joints << " joints, trial " << trial;
      EXPECT_EQ(got, PoseDistanceBounded(a.data(), b.data(), w2, got));
      if (got > 0) {
        EXPECT_GT(PoseDistanceBounded(a.data(), b.data(), w2, 0.5f * got), 0.5f * got);
      }
    }
  }
}

TEST(FeatureEncoder, HeadingRemovalMakesFacingIrrelevant) {
  std::mt19937 rng(9);
  const Skeleton s = CmuLikeSkeleton();
  auto on = FeatureEncoder::Create(s, {});
  FeatureConfig off_cfg;
  off_cfg.remove_heading = false;
  auto off = FeatureEncoder::Create(s, off_cfg);
  ASSERT_TRUE(on.ok() && off.ok());
  std::vector<float> a(static_cast<std::size_t>(on->dims())), b(a.size());
  for (int trial = 0; trial < 50; ++trial) {
    auto p = RandomPose(rng, s.joint_count(), 1.0f);
    auto turned = p;
    turned[0] = Eigen::Quaternionf(Eigen::AngleAxisf(2.0f, Eigen::Vector3f::UnitY())) * p[0];
    on->Encode(p, a);
    on->Encode(turned, b);
    EXPECT_LT(PoseDistance(a.data(), b.data(), on->weights_squared()), 1e-2f);
    off->Encode(p, a);
    off->Encode(turned, b);
    EXPECT_GT(PoseDistance(a.data(), b.data(), off->weights_squared()), 0.5f);
  }
}

TEST(FeatureEncoder, PelvisBelowUnweightedRootUsesGlobalHeading) {
  // Bandai-style: an unweighted "joint_Root" carries the heading; Hips carries the tilt.
  Skeleton s;
  s.names = {"joint_Root", "Hips", "UpperLeg_L", "LowerLeg_L", "UpperArm_L"};
  s.parents = {-1, 0, 1, 2, 1};
  s.offsets.assign(5, Eigen::Vector3f::Zero());
  auto enc = FeatureEncoder::Create(s, {});
  ASSERT_TRUE(enc.ok());
  EXPECT_EQ(enc->pelvis(), 1);
  std::mt19937 rng(4);
  auto p = RandomPose(rng, 5, 1.0f);
  auto turned = p;
  turned[0] = Eigen::Quaternionf(Eigen::AngleAxisf(1.3f, Eigen::Vector3f::UnitY())) * p[0];
  std::vector<float> a(static_cast<std::size_t>(enc->dims())), b(a.size());
  enc->Encode(p, a);
  enc->Encode(turned, b);
  EXPECT_LT(PoseDistance(a.data(), b.data(), enc->weights_squared()), 1e-2f);
}

TEST(EstimateEpsilon, MeanMinusTwoSigmaAndSeeded) {
  std::mt19937 rng(5);
  const Skeleton s = CmuLikeSkeleton();
  auto enc = FeatureEncoder::Create(s, {});
  ASSERT_TRUE(enc.ok());
  const int n = 300;
  std::vector<float> f(static_cast<std::size_t>(n * enc->dims()));
  for (int i = 0; i < n; ++i) {
    auto p = RandomPose(rng, s.joint_count(), 1.5f);
    enc->Encode(p, std::span<float>(f.data() + i * enc->dims(), static_cast<std::size_t>(enc->dims())));
  }
  const auto e1 = EstimateEpsilon(f, enc->dims(), enc->weights_squared(), 5000, 42);
  const auto e2 = EstimateEpsilon(f, enc->dims(), enc->weights_squared(), 5000, 42);
  EXPECT_EQ(e1.epsilon, e2.epsilon);
  EXPECT_EQ(e1.pairs, 5000);
  EXPECT_GT(e1.mean, 0);
  EXPECT_NEAR(e1.paper, e1.mean - 2 * e1.stddev, 1e-12);
  const auto ep = EstimateEpsilon(f, enc->dims(), enc->weights_squared(), 5000, 42, EpsilonRule::kPaper);
  EXPECT_NEAR(ep.epsilon, ep.paper > 0 ? ep.paper : ep.mean / 4, 1e-12);
  // The default rule is the 2.28% quantile of the sample: ~2.3% of the sampled pairs lie below.
  EXPECT_EQ(e1.epsilon, e1.quantile);
  // Brute-force mean over all pairs agrees with the sample within a few percent.
  double sum = 0;
  int cnt = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++cnt)
      sum += PoseDistance(f.data() + i * enc->dims(), f.data() + j * enc->dims(), enc->weights_squared());
  EXPECT_NEAR(e1.mean, sum / cnt, 0.03 * sum / cnt);
  int below = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      below += PoseDistance(f.data() + i * enc->dims(), f.data() + j * enc->dims(), enc->weights_squared()) <= e1.quantile;
  EXPECT_NEAR(static_cast<double>(below) / cnt, 0.02275, 0.01);
}

TEST(EstimateEpsilon, QuantileStaysPositiveOnSkewedSamples) {
  // 90% of frames hold one pose, 10% are far away: mu - 2 sigma is negative, the quantile not.
  std::vector<float> f;
  for (int i = 0; i < 200; ++i) {
    const float a = i % 10 == 0 ? 1.4f : 0.01f * static_cast<float>(i % 7);
    const Eigen::Quaternionf q(Eigen::AngleAxisf(a, Eigen::Vector3f::UnitX()));
    f.insert(f.end(), {q.x(), q.y(), q.z(), q.w()});
  }
  const std::vector<float> wsq = {1.0f};
  const auto e = EstimateEpsilon(f, 4, wsq, 4000, 3);
  EXPECT_GT(e.epsilon, 0);
  EXPECT_LT(e.epsilon, 0.1);
}

TEST(EstimateEpsilon, IdenticalFramesFallBack) {
  std::vector<float> f(40, 0.5f);  // 10 identical frames of dims 4 (weight 1)
  const std::vector<float> wsq = {1.0f};
  const auto e = EstimateEpsilon(f, 4, wsq, 100, 1);
  EXPECT_GE(e.epsilon, 0);
  EXPECT_NEAR(e.mean, 0, 1e-3);
}

}  // namespace
}  // namespace motif
