#pragma once
/// The 48-element symmetry group of the cube (signed permutations of the axes), which is the
/// symmetry group of every superball. Guarantees: images are exact (only sign flips and swaps,
/// no rounding), so an expanded orbit set is invariant bit for bit; orbits are listed in a fixed
/// order with exact duplicates removed.
#include <array>

#include "geometry/sphere.hpp"
#include "math/vec.hpp"

namespace superdem {

/// The 48 images g·p, in a fixed order (permutation-major, then signs), duplicates kept.
std::array<Vec3, 48> cube_images(const Vec3& p);

/// The image of p in the closed fundamental chamber 0 <= z <= y <= x.
Vec3 fold_to_chamber(const Vec3& p);

/// Whether p lies in the closed chamber 0 <= z <= y <= x.
bool in_chamber(const Vec3& p);

/// The distinct images of each generator sphere, generators in order.
SphereList expand_orbits(const SphereList& generators);

/// Whether the sphere set is invariant under all 48 operations (every image of every sphere
/// matches a sphere of the set to within `tolerance`, in a).
bool is_cube_symmetric(const SphereList& spheres, double tolerance = 1e-12);

}  // namespace superdem
