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

namespace motif::testing {

// Smooth synthetic motion on a skeleton: per joint a rotation whose axis-angle follows a smooth
// random process. `Wander` never repeats (drifting random walk); `Cyclic` repeats with `period_s`.
class MotionGen {
 public:
  MotionGen(int joints, double fps) : joints_(joints), fps_(fps) {}

  // Non-repeating smooth motion: each joint's rotation vector integrates a mean-reverting
  // random angular velocity.
  std::vector<std::vector<Eigen::Quaternionf>> Wander(double seconds, unsigned seed,
                                                      float speed = 0.5f) const {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0, 1);
    const int frames = static_cast<int>(seconds * fps_);
    std::vector<Eigen::Vector3f> rot(static_cast<std::size_t>(joints_)), vel(rot.size());
    for (auto& r : rot) r = 0.3f * Eigen::Vector3f(n(rng), n(rng), n(rng));
    for (auto& v : vel) v = Eigen::Vector3f::Zero();
    const float dt = static_cast<float>(1.0 / fps_);
    std::vector<std::vector<Eigen::Quaternionf>> out;
    for (int f = 0; f < frames; ++f) {
      std::vector<Eigen::Quaternionf> pose;
      for (std::size_t j = 0; j < rot.size(); ++j) {
        vel[j] += dt * (-2.0f * vel[j] - 4.0f * rot[j]) +
                  std::sqrt(dt) * speed * 3.0f * Eigen::Vector3f(n(rng), n(rng), n(rng));
        rot[j] += dt * vel[j];
        pose.push_back(ToQuat(rot[j]));
      }
      out.push_back(std::move(pose));
    }
    return out;
  }

  // A move: a fixed smooth trajectory (seeded), `seconds` long, played at `tempo` (2 = faster).
  std::vector<std::vector<Eigen::Quaternionf>> Move(double seconds, unsigned seed, double tempo) const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1, 1);
    struct Wave { Eigen::Vector3f a, b; float w; };
    std::vector<std::vector<Wave>> waves(static_cast<std::size_t>(joints_));
    for (auto& jw : waves) {
      for (int k = 0; k < 3; ++k) {
        jw.push_back({0.3f * Eigen::Vector3f(u(rng), u(rng), u(rng)),
                      0.3f * Eigen::Vector3f(u(rng), u(rng), u(rng)),
                      static_cast<float>(2 * 3.14159 * (0.3 + 0.5 * (u(rng) + 1)))});
      }
    }
    const int frames = static_cast<int>(seconds / tempo * fps_);
    std::vector<std::vector<Eigen::Quaternionf>> out;
    for (int f = 0; f < frames; ++f) {
      const float s = static_cast<float>(f * tempo / fps_);
      std::vector<Eigen::Quaternionf> pose;
      for (const auto& jw : waves) {
        Eigen::Vector3f r = Eigen::Vector3f::Zero();
        for (const auto& w : jw) r += w.a * std::sin(w.w * s) + w.b * std::cos(w.w * s);
        pose.push_back(ToQuat(r));
      }
      out.push_back(std::move(pose));
    }
    return out;
  }

  // A periodic motion: `cycles` repetitions of a seeded cycle of `period_s` seconds.
  std::vector<std::vector<Eigen::Quaternionf>> Cyclic(double period_s, int cycles, unsigned seed) const {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> amp;
    for (int j = 0; j < joints_; ++j) {
      amp.push_back({0.5f * Eigen::Vector3f(u(rng), u(rng), u(rng)), 0.25f * Eigen::Vector3f(u(rng), u(rng), u(rng))});
    }
    const int frames = static_cast<int>(period_s * cycles * fps_);
    std::vector<std::vector<Eigen::Quaternionf>> out;
    for (int f = 0; f < frames; ++f) {
      const float ph = static_cast<float>(2 * 3.14159265 * f / (period_s * fps_));
      std::vector<Eigen::Quaternionf> pose;
      for (const auto& [a, b] : amp) pose.push_back(ToQuat(a * std::sin(ph) + b * std::sin(2 * ph + 1)));
      out.push_back(std::move(pose));
    }
    return out;
  }

  std::vector<std::vector<Eigen::Quaternionf>> Hold(double seconds, unsigned seed) const {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0, 0.3f);
    std::vector<Eigen::Quaternionf> pose;
    for (int j = 0; j < joints_; ++j) pose.push_back(ToQuat(Eigen::Vector3f(n(rng), n(rng), n(rng))));
    return std::vector<std::vector<Eigen::Quaternionf>>(static_cast<std::size_t>(seconds * fps_), pose);
  }

  static Eigen::Quaternionf ToQuat(const Eigen::Vector3f& r) {
    const float a = r.norm();
    if (a < 1e-8f) return Eigen::Quaternionf::Identity();
    return Eigen::Quaternionf(Eigen::AngleAxisf(a, r / a));
  }

 private:
  int joints_;
  double fps_;
};

}  // namespace motif::testing
