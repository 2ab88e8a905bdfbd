#pragma once
/// Quaternion helpers for rigid-body rotation. Conventions: unit quaternions (w, x, y, z) map
/// body-frame vectors to the space frame, v_space = q v_body q*. Every function here returns a
/// unit quaternion when given one; renormalisation is left to the integrator (once per step).
#include <cmath>

#include "math/vec.hpp"

namespace superdem {

/// The rotation by angle |theta| about theta/|theta| (the exponential map), exact for any angle.
/// Uses sin(x)/x expanded to fourth order below 1e-4 rad so tiny rotations stay accurate.
inline Quat rotation_quaternion(const Vec3& theta) {
  const double angle = theta.norm();
  const double half = 0.5 * angle;
  double sinc_half;  // sin(half) / angle
  if (angle < 1e-4) {
    const double h2 = half * half;
    sinc_half = 0.5 * (1.0 - h2 / 6.0 + h2 * h2 / 120.0);
  } else {
    sinc_half = std::sin(half) / angle;
  }
  return Quat(std::cos(half), sinc_half * theta.x(), sinc_half * theta.y(), sinc_half * theta.z());
}

/// Rotation angle (radians, in [0, pi]) between two orientations.
inline double rotation_angle_between(const Quat& a, const Quat& b) {
  const double c = std::abs(a.dot(b));
  return 2.0 * std::acos(std::min(1.0, c));
}

/// Upper bound on |R(a) d - R(b) d| for any body vector |d| <= reach: 2 sin(theta/2) reach.
inline double rotation_displacement_bound(const Quat& a, const Quat& b, double reach) {
  const double c = std::min(1.0, std::abs(a.dot(b)));  // cos(theta/2)
  return 2.0 * std::sqrt(std::max(0.0, 1.0 - c * c)) * reach;
}

}  // namespace superdem
