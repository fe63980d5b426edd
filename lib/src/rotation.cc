// SPDX-License-Identifier: MIT
#include "motif/motion/rotation.h"

#include <cmath>

#include "motif/util/check.h"

namespace motif {

Eigen::Quaterniond AxisRotation(Axis axis, double radians) {
  const double h = 0.5 * radians;
  const double s = std::sin(h);
  Eigen::Quaterniond q(std::cos(h), 0, 0, 0);
  q.coeffs()[static_cast<int>(axis)] = s;  // coeffs() order is x, y, z, w
  return q;
}

Eigen::Quaterniond IntrinsicEuler(std::span<const Axis> axes, std::span<const double> radians) {
  MOTIF_CHECK(axes.size() == radians.size(), "one angle per axis");
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (std::size_t i = 0; i < axes.size(); ++i) q = q * AxisRotation(axes[i], radians[i]);
  return q.normalized();
}

Eigen::Quaterniond ExtrinsicEuler(std::span<const Axis> axes, std::span<const double> radians) {
  MOTIF_CHECK(axes.size() == radians.size(), "one angle per axis");
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (std::size_t i = 0; i < axes.size(); ++i) q = AxisRotation(axes[i], radians[i]) * q;
  return q.normalized();
}

Eigen::Quaternionf CanonicalSign(const Eigen::Quaternionf& q) {
  const float c[4] = {q.w(), q.x(), q.y(), q.z()};
  for (float v : c) {
    if (v > 0) return q;
    if (v < 0) return Eigen::Quaternionf(-q.w(), -q.x(), -q.y(), -q.z());
  }
  return q;
}

Eigen::Quaternionf RemoveHeading(const Eigen::Quaternionf& q, const Eigen::Vector3f& up) {
  // Swing-twist: the twist about `up` keeps w and the projection of (x,y,z) on `up`.
  const Eigen::Vector3f v(q.x(), q.y(), q.z());
  const float p = v.dot(up);
  Eigen::Quaternionf twist(q.w(), p * up.x(), p * up.y(), p * up.z());
  const float n = twist.norm();
  if (n < 1e-6f) return q;
  twist.coeffs() /= n;
  return (twist.conjugate() * q).normalized();
}

float HeadingAngle(const Eigen::Quaternionf& q, const Eigen::Vector3f& up) {
  const Eigen::Vector3f v(q.x(), q.y(), q.z());
  const float p = v.dot(up);
  return 2.0f * std::atan2(p, q.w());
}

}  // namespace motif
