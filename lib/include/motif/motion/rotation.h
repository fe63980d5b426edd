// SPDX-License-Identifier: MIT
#pragma once

#include <array>
#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace motif {

enum class Axis { kX = 0, kY = 1, kZ = 2 };

// Quaternion of a rotation by `radians` about one coordinate axis.
Eigen::Quaterniond AxisRotation(Axis axis, double radians);

// Composes rotations about coordinate axes as *intrinsic* rotations in the given order
// (R = R_axes[0] * R_axes[1] * ...), the BVH convention. Angles in radians.
Eigen::Quaterniond IntrinsicEuler(std::span<const Axis> axes, std::span<const double> radians);

// Composes rotations about fixed (extrinsic) axes, applied in the given order
// (R = ... * R_axes[1] * R_axes[0]), the ASF/AMC convention. Angles in radians.
Eigen::Quaterniond ExtrinsicEuler(std::span<const Axis> axes, std::span<const double> radians);

// Returns q or -q so that w > 0 (ties broken by the first non-zero of x, y, z): q and -q are the
// same rotation, and a canonical sign makes features deterministic.
Eigen::Quaternionf CanonicalSign(const Eigen::Quaternionf& q);

// Splits q into twist about `up` (unit) and swing: q = twist * swing. Returns swing, i.e. q with
// its heading about `up` removed. A rotation by exactly pi about a horizontal axis has no defined
// twist; it is returned unchanged.
Eigen::Quaternionf RemoveHeading(const Eigen::Quaternionf& q, const Eigen::Vector3f& up);

// Heading angle (radians) of q about `up`.
float HeadingAngle(const Eigen::Quaternionf& q, const Eigen::Vector3f& up);

}  // namespace motif
