// SPDX-License-Identifier: MIT
#pragma once

#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "motif/motion/skeleton.h"

namespace motif::testing {

// A CMU-ASF-like chain skeleton (names match the cmu-asf weight preset).
inline Skeleton CmuLikeSkeleton() {
  Skeleton s;
  const std::vector<std::pair<std::string, int>> joints = {
      {"root", -1},     {"lowerback", 0}, {"upperback", 1}, {"thorax", 2},  {"lhumerus", 3},
      {"lradius", 4},   {"lwrist", 5},    {"rhumerus", 3},  {"rradius", 7}, {"lfemur", 0},
      {"ltibia", 9},    {"lfoot", 10},    {"rfemur", 0},    {"rtibia", 12}, {"head", 3}};
  for (const auto& [n, p] : joints) {
    s.names.push_back(n);
    s.parents.push_back(p);
    s.offsets.emplace_back(0.f, 1.f, 0.f);
  }
  return s;
}

inline Eigen::Quaternionf RandomRotation(std::mt19937& rng, float max_angle = 3.14159f) {
  std::normal_distribution<float> n(0, 1);
  std::uniform_real_distribution<float> a(-max_angle, max_angle);
  Eigen::Vector3f axis(n(rng), n(rng), n(rng));
  axis.normalize();
  return Eigen::Quaternionf(Eigen::AngleAxisf(a(rng), axis));
}

inline std::vector<Eigen::Quaternionf> RandomPose(std::mt19937& rng, int joints,
                                                  float max_angle = 3.14159f) {
  std::vector<Eigen::Quaternionf> p;
  for (int j = 0; j < joints; ++j) p.push_back(RandomRotation(rng, max_angle));
  return p;
}

}  // namespace motif::testing
