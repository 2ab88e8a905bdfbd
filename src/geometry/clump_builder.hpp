#pragma once
/// Builds a clump: a set of overlapping spheres inside a superball whose union fills a target
/// fraction of V(s) with as few spheres as possible (or fills the most with at most N spheres).
/// Guarantees: every sphere lies inside the superball (its radius is the inscribed radius at its
/// centre, less 1e-10 relative for s > 2); a symmetric build is invariant under the 48 cube
/// operations exactly, so its inertia is diagonal and isotropic; the same options give the same
/// spheres bit for bit (no randomness, fixed iteration orders, one thread).
///
/// Method (symmetric): spheres come in orbits of the cube group, represented by one generator
/// in the chamber 0 <= z <= y <= x (orbit sizes 1, 6, 8, 12, 24, 48 by the mirror planes the
/// generator lies on). A greedy adds the orbit with the most new union volume per sphere
/// (from a sampled coverage of the chamber); then a compass search polishes every generator's
/// position on its stratum, radius tied to the inscribed radius (a larger sphere never covers
/// less), with the exact union volume (union_volume.hpp) as objective; finally orbits are removed,
/// or replaced by orbits of fewer spheres, while the target still holds. Non-symmetric builds (and
/// the off-centre variant "2*", whose first sphere is placed off the centre and no later sphere may
/// be larger) use a lazy greedy over single spheres.
#include <string>

#include "geometry/sphere.hpp"
#include "math/vec.hpp"

namespace superdem {

enum class ClumpVariant {
  centred,    ///< the standard build
  offcentre,  ///< the first sphere is placed at `offset` and caps every later radius (the
              ///< study's "2*"); implies no symmetry
};

struct ClumpOptions {
  double s = 6.0;            ///< superball exponent, >= 2
  double a = 1.0;            ///< half-width of the superball
  double target_fill = 0.0;  ///< > 0: fewest spheres whose union fills this fraction of V(s)
  int max_spheres = 0;       ///< > 0: the largest fill with at most this many spheres
  bool symmetric = true;     ///< build from 48-fold orbits
  ClumpVariant variant = ClumpVariant::centred;
  Vec3 offset{0.2, 0.12, 0.09};  ///< off-centre variant: the first sphere's centre, in a
};

/// Throws Error naming the offending option (as the CLI spells it) for impossible options.
void validate(const ClumpOptions& options);

struct BuiltClump {
  SphereList spheres;
  double fill = 0.0;  ///< union volume / V(s) from the builder's own last evaluation
};

BuiltClump build_clump(const ClumpOptions& options);

}  // namespace superdem
