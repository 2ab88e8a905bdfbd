#pragma once
/// Quaternion helpers for rigid-body rotation. Conventions: unit quaternions (w, x, y, z) map
/// body-frame vectors to the space frame, v_space = q v_body q*. Every function here returns a
/// unit quaternion when given one; renormalisation is left to the integrator (once per step).
#include <cmath>

#include "math/vec.hpp"

namespace superdem {

/// The rotation by angle |theta| about theta/|theta| (the exponential map), exact for any angle.
/// Below 0.02 rad (every time step of a stable run) cos(h) and sin(h)/h, h = |theta|/2, come
/// from their Taylor series to h^8: the truncation error, h^10/10!, is under 1e-29, below
/// rounding, and the step needs no sin or cos.
inline Quat rotation_quaternion(const Vec3& theta) {
  const double angle2 = theta.squaredNorm();
  double cos_half, sinc_half;  // cos(h) and sin(h) / |theta|
  if (angle2 < 4e-4) {
    const double h2 = 0.25 * angle2;
    cos_half = 1.0 - h2 / 2.0 * (1.0 - h2 / 12.0 * (1.0 - h2 / 30.0 * (1.0 - h2 / 56.0)));
    sinc_half = 0.5 * (1.0 - h2 / 6.0 * (1.0 - h2 / 20.0 * (1.0 - h2 / 42.0 * (1.0 - h2 / 72.0))));
  } else {
    const double angle = std::sqrt(angle2);
    cos_half = std::cos(0.5 * angle);
    sinc_half = std::sin(0.5 * angle) / angle;
  }
  return Quat(cos_half, sinc_half * theta.x(), sinc_half * theta.y(), sinc_half * theta.z());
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
