#pragma once
/// Volume, centre of mass and inertia of a union of spheres, overlaps counted once (never a sum
/// over spheres). Method: at each height z the cross-section is a union of discs, clipped to a
/// convex polygon; its area and moments are exact, from Green's theorem along the boundary arcs
/// and segments. The z-integral is adaptive Gauss–Kronrod (7/15) on panels between every height
/// where the cross-section's topology can change (sphere poles, the extreme heights of every
/// sphere–sphere and sphere–plane intersection circle, line–sphere crossings), so each panel's
/// integrand is smooth inside. The reported error is Σ|K15 − G7| over the final panels: the G7
/// error, a conservative estimate of the K15 result's (not a proof).
#include "geometry/sphere.hpp"
#include "math/vec.hpp"

namespace superdem {

struct UnionMoments {
  double volume = 0.0;           ///< in a^3
  double volume_error = 0.0;     ///< estimated absolute error of `volume`, in a^3
  Vec3 centroid = Vec3::Zero();  ///< centre of mass of the uniform union, in a
  Mat3 inertia = Mat3::Zero();   ///< density-1 inertia tensor about the centroid, in a^5
};

struct UnionOptions {
  double relative_tolerance = 1e-11;  ///< target for volume_error / volume
  bool adaptive = true;               ///< false: one 15-point Kronrod panel between breakpoints
  bool gauss_only = false;  ///< with !adaptive: 7-point Gauss panels, no error estimate (an
                            ///< optimiser's objective; about 1e-8 relative)
  bool moments = true;      ///< also integrate centroid and inertia
};

/// Any sphere list.
UnionMoments union_moments(const SphereList& spheres, const UnionOptions& options = {});

/// The union of the 48-fold orbits (signed axis permutations) of `generators`, every generator
/// centre in the closed chamber 0 <= z <= y <= x. Integrates only over the chamber, where a
/// point is covered by an orbit exactly when it is covered by the orbit's chamber member
/// (the chamber is a Dirichlet domain of the reflection group), and multiplies by 48.
/// The centroid is the origin and the inertia isotropic by construction.
UnionMoments symmetric_union_moments(const SphereList& generators,
                                     const UnionOptions& options = {});

/// Shorthand: the union volume of `spheres`, to 1e-11 relative.
double union_volume(const SphereList& spheres);

/// Analytic volume of the intersection (lens) of two spheres with centre distance d.
double lens_volume(double r1, double r2, double d);

}  // namespace superdem
