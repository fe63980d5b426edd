// SPDX-License-Identifier: MIT
#include "motif/motion/rotation.h"

#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace motif {
namespace {

// Independent reference: explicit rotation matrices written out element by element.
Eigen::Matrix3d Rx(double a) {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return m;
}
Eigen::Matrix3d Ry(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return m;
}
Eigen::Matrix3d Rz(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}
Eigen::Matrix3d R(Axis ax, double a) {
  switch (ax) {
    case Axis::kX: return Rx(a);
    case Axis::kY: return Ry(a);
    case Axis::kZ: return Rz(a);
  }
  return Eigen::Matrix3d::Identity();
}

class EulerOrderTest : public ::testing::TestWithParam<std::array<Axis, 3>> {};

TEST_P(EulerOrderTest, IntrinsicMatchesMatrixProduct) {
  const auto axes = GetParam();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-3.5, 3.5);
  for (int trial = 0; trial < 50; ++trial) {
    const std::array<double, 3> a{ang(rng), ang(rng), ang(rng)};
    const Eigen::Matrix3d expected = R(axes[0], a[0]) * R(axes[1], a[1]) * R(axes[2], a[2]);
    const Eigen::Matrix3d got = IntrinsicEuler(axes, a).toRotationMatrix();
    EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST_P(EulerOrderTest, ExtrinsicMatchesReversedMatrixProduct) {
  const auto axes = GetParam();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ang(-3.5, 3.5);
  for (int trial = 0; trial < 50; ++trial) {
    const std::array<double, 3> a{ang(rng), ang(rng), ang(rng)};
    const Eigen::Matrix3d expected = R(axes[2], a[2]) * R(axes[1], a[1]) * R(axes[0], a[0]);
    const Eigen::Matrix3d got = ExtrinsicEuler(axes, a).toRotationMatrix();
    EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllOrders, EulerOrderTest,
    ::testing::Values(std::array{Axis::kX, Axis::kY, Axis::kZ}, std::array{Axis::kX, Axis::kZ, Axis::kY},
                      std::array{Axis::kY, Axis::kX, Axis::kZ}, std::array{Axis::kY, Axis::kZ, Axis::kX},
                      std::array{Axis::kZ, Axis::kX, Axis::kY}, std::array{Axis::kZ, Axis::kY, Axis::kX},
                      std::array{Axis::kX, Axis::kY, Axis::kX}, std::array{Axis::kZ, Axis::kX, Axis::kZ}));

TEST(AxisRotation, QuarterTurnAboutYMapsXToMinusZ) {
  const Eigen::Vector3d v = AxisRotation(Axis::kY, M_PI / 2) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(v.z(), -1.0, 1e-12);
}

TEST(CanonicalSign, PicksPositiveWAndKeepsRotation) {
  const Eigen::Quaternionf q(-0.5f, 0.5f, -0.5f, 0.5f);
  const Eigen::Quaternionf c = CanonicalSign(q);
  EXPECT_GT(c.w(), 0);
  EXPECT_NEAR(std::fabs(c.dot(q)), 1.0f, 1e-6f);
  const Eigen::Quaternionf z(0, 0, -1, 0);
  EXPECT_GT(CanonicalSign(z).y(), 0);
}

TEST(RemoveHeading, RemovesYawKeepsTilt) {
  const Eigen::Vector3f up(0, 1, 0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> ang(-1.2f, 1.2f);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Quaternionf tilt(Eigen::AngleAxisf(ang(rng), Eigen::Vector3f::UnitX()) *
                                  Eigen::AngleAxisf(ang(rng), Eigen::Vector3f::UnitZ()));
    const float yaw1 = 3 * ang(rng), yaw2 = 3 * ang(rng);
    const Eigen::Quaternionf a = Eigen::Quaternionf(Eigen::AngleAxisf(yaw1, up)) * tilt;
    const Eigen::Quaternionf b = Eigen::Quaternionf(Eigen::AngleAxisf(yaw2, up)) * tilt;
    const Eigen::Quaternionf ra = RemoveHeading(a, up), rb = RemoveHeading(b, up);
    EXPECT_NEAR(std::fabs(ra.dot(rb)), 1.0f, 1e-5f);
    // What is left has no twist about up.
    EXPECT_NEAR(HeadingAngle(ra, up), 0.0f, 1e-4f);
  }
}

}  // namespace
}  // namespace motif
