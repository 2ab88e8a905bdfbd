#include "geometry/cube_symmetry.hpp"

#include <algorithm>
#include <cmath>

namespace superdem {

std::array<Vec3, 48> cube_images(const Vec3& p) {
  static constexpr std::array<std::array<int, 3>, 6> permutations{
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  std::array<Vec3, 48> images;
  std::size_t k = 0;
  for (const auto& perm : permutations) {
    for (int signs = 0; signs < 8; ++signs) {
      for (int axis = 0; axis < 3; ++axis) {
        const double value = p[perm[axis]];
        images[k][axis] = (signs >> axis) & 1 ? -value : value;
      }
      ++k;
    }
  }
  return images;
}

Vec3 fold_to_chamber(const Vec3& p) {
  std::array<double, 3> c{std::abs(p.x()), std::abs(p.y()), std::abs(p.z())};
  std::sort(c.begin(), c.end(), [](double a, double b) { return a > b; });
  return {c[0], c[1], c[2]};
}

bool in_chamber(const Vec3& p) {
  return p.z() >= 0.0 && p.y() >= p.z() && p.x() >= p.y();
}

SphereList expand_orbits(const SphereList& generators) {
  SphereList spheres;
  for (const Sphere& g : generators) {
    const std::size_t first = spheres.size();
    for (const Vec3& image : cube_images(g.centre)) {
      // -0.0 and 0.0 are the same point; compare values, not bits.
      const bool seen = std::any_of(spheres.begin() + first, spheres.end(),
                                    [&](const Sphere& s) { return s.centre == image; });
      if (!seen) spheres.push_back({image + Vec3::Zero(), g.radius});
    }
  }
  // Normalise -0.0 to 0.0 so that files print the same digits for the same set.
  for (Sphere& s : spheres) {
    for (int axis = 0; axis < 3; ++axis) {
      if (s.centre[axis] == 0.0) s.centre[axis] = 0.0;
    }
  }
  return spheres;
}

bool is_cube_symmetric(const SphereList& spheres, double tolerance) {
  for (const Sphere& s : spheres) {
    for (const Vec3& image : cube_images(s.centre)) {
      const bool matched = std::any_of(spheres.begin(), spheres.end(), [&](const Sphere& t) {
        return (t.centre - image).norm() <= tolerance && std::abs(t.radius - s.radius) <= tolerance;
      });
      if (!matched) return false;
    }
  }
  return true;
}

}  // namespace superdem
