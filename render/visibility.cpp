#include "visibility.hpp"

#include <cmath>
#include <numbers>

namespace superdem::render {
namespace {

/// Directions of a Fibonacci lattice on the unit sphere. Its covering radius (largest chord
/// from a point of the sphere to the nearest lattice point) measured by 2e5 random probes is
/// 0.76 sqrt(4π/n) for n = 512..4096; we take sqrt(4π/n) as the bound.
std::vector<Vec3> fibonacci_directions(int n) {
  std::vector<Vec3> d;
  d.reserve(n);
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double rho = std::sqrt(1.0 - z * z);
    d.emplace_back(rho * std::cos(golden_angle * i), rho * std::sin(golden_angle * i), z);
  }
  return d;
}

bool same_sphere(const Sphere& a, const Sphere& b) {
  return (a.centre - b.centre).norm() <= 1e-12 * (1 + a.radius) &&
         std::abs(a.radius - b.radius) <= 1e-12 * (1 + a.radius);
}

}  // namespace

std::vector<int> exposed_spheres(const SphereList& spheres) {
  constexpr int n_samples = 4096;
  static const std::vector<Vec3> directions = fibonacci_directions(n_samples);
  const double covering = std::sqrt(4.0 * std::numbers::pi / n_samples);
  const int n = static_cast<int>(spheres.size());
  std::vector<int> exposed;
  for (int i = 0; i < n; ++i) {
    const Sphere& si = spheres[i];
    // Spheres that may cover part of sphere i; a sphere containing it settles the question.
    std::vector<int> near;
    bool contained = false;
    for (int j = 0; j < n && !contained; ++j) {
      if (j == i) continue;
      const Sphere& sj = spheres[j];
      if (same_sphere(si, sj)) {
        contained = j < i;  // of identical twins, the first stays visible
        continue;
      }
      const double d = (si.centre - sj.centre).norm();
      if (d + si.radius <= sj.radius)
        contained = true;
      else if (d < si.radius + sj.radius)
        near.push_back(j);
    }
    if (contained) continue;
    // Every sample must sit at least `margin` deep inside some other sphere: then the ball of
    // radius `margin` around it, which holds every surface point nearer than the covering
    // radius, is covered too, and so is the whole surface.
    const double margin = covering * si.radius;
    bool covered = true;
    int last = -1;  // neighbouring samples are usually covered by the same sphere
    for (const Vec3& u : directions) {
      const Vec3 p = si.centre + si.radius * u;
      auto deep_in = [&](int j) {
        const Sphere& sj = spheres[j];
        return sj.radius > margin && (p - sj.centre).norm() <= sj.radius - margin;
      };
      if (last >= 0 && deep_in(last)) continue;
      last = -1;
      for (int j : near)
        if (deep_in(j)) {
          last = j;
          break;
        }
      if (last < 0) {
        covered = false;
        break;
      }
    }
    if (!covered) exposed.push_back(i);
  }
  return exposed;
}

}  // namespace superdem::render
