#pragma once
/// The superball |x|^s + |y|^s + |z|^s <= a^s (PHYSICS.md §2), s >= 2, centred at the origin with
/// its faces normal to the axes. Guarantees: the volume and the principal moment are closed forms
/// (exact to rounding); the support function is exact; the signed distance, closest point and
/// inscribed radius come from a bounded 2-D maximisation over normals that is accurate to about
/// 1e-14 a (see superball.cpp). Everything here is a pure function of (point, s, a).
#include "math/vec.hpp"

namespace superdem {

/// V(s) = 8 a^3 Γ(1+1/s)^3 / Γ(1+3/s): the exact volume (4π/3 a^3 for s = 2, to the last bit).
double superball_volume(double s, double a = 1.0);

/// Moment of inertia about a principal (coordinate) axis of the uniform, density-1 superball:
/// I = ∫(y²+z²) dV, in a^5. Closed form from Dirichlet's integral (superball.cpp).
double superball_principal_moment(double s, double a = 1.0);

/// The implicit function F(p) = |x/a|^s + |y/a|^s + |z/a|^s: inside iff F <= 1.
double superball_implicit(const Vec3& p, double s, double a = 1.0);

/// Support function h(n) = max over the body of n·x = a ||n||_q, q = s/(s-1).
double superball_support(const Vec3& n, double s, double a = 1.0);

/// The boundary point in direction d from the origin (d need not be unit).
Vec3 superball_radial_point(const Vec3& d, double s, double a = 1.0);

/// Closest boundary point and signed distance (negative inside), from the convex duality
/// sd(p) = max over unit n of (n·p − h(n)); the maximising n is the outward normal at the
/// closest point, which is p − sd n.
struct SurfaceProjection {
  double signed_distance;  ///< in a; < 0 inside
  Vec3 closest_point;      ///< on the boundary, in a
  Vec3 normal;             ///< unit outward normal there
};
SurfaceProjection superball_project(const Vec3& p, double s, double a = 1.0);
double superball_signed_distance(const Vec3& p, double s, double a = 1.0);

/// Radius of the largest sphere centred at p inside the superball (= −sd), 0 if p is outside.
double superball_inscribed_radius(const Vec3& p, double s, double a = 1.0);

}  // namespace superdem
