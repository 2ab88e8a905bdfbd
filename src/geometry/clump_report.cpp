#include "geometry/clump_report.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/cube_symmetry.hpp"
#include "geometry/shape.hpp"
#include "geometry/superball.hpp"

namespace superdem {

namespace {

struct SurfaceSample {
  Vec3 point;     ///< on the superball surface, in the chamber 0 <= z <= y <= x
  double weight;  ///< its share of the surface area, in a^2
};

/// The chamber's surface patch through the chart X(v, w) = t (1, v, w), t = a (1+v^s+w^s)^(-1/s),
/// 0 <= w <= v <= 1, midpoint rule with the exact area element |X_v × X_w| (cells cut by the
/// diagonal w = v count half).
std::vector<SurfaceSample> chamber_surface(double s, double a, int m) {
  std::vector<SurfaceSample> samples;
  const double h = 1.0 / m;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j <= i; ++j) {
      const double v = (i + 0.5) * h, w = (j + 0.5) * h;
      const double f = 1.0 + std::pow(v, s) + std::pow(w, s);
      const double t = a * std::pow(f, -1.0 / s);
      const double g = -a * std::pow(f, -1.0 / s - 1.0);
      const Vec3 ray(1.0, v, w);
      const Vec3 xv = g * std::pow(v, s - 1.0) * ray + Vec3(0.0, t, 0.0);
      const Vec3 xw = g * std::pow(w, s - 1.0) * ray + Vec3(0.0, 0.0, t);
      const double area = xv.cross(xw).norm() * h * h * (i == j ? 0.5 : 1.0);
      samples.push_back({t * ray, area});
    }
  }
  return samples;
}

/// Distance from p to the union (0 inside it).
double distance_to_union(const Vec3& p, const SphereList& spheres) {
  double d = 1e300;
  for (const Sphere& sp : spheres) d = std::min(d, (p - sp.centre).norm() - sp.radius);
  return std::max(0.0, d);
}

}  // namespace

std::vector<Protrusion> spheres_outside(const SphereList& spheres, double s, double a,
                                        double tolerance) {
  std::vector<Protrusion> outside;
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    // The signed distance is 1-Lipschitz with unit gradient, so the sphere's deepest point
    // beyond the surface is sd(centre) + r.
    const double excess = spheres[i].radius + superball_signed_distance(spheres[i].centre, s, a);
    if (excess > tolerance * a) outside.push_back({int(i), excess});
  }
  return outside;
}

ClumpReport analyse_clump(const SphereList& spheres, double s, double a, int surface_resolution) {
  ClumpReport r;
  r.s = s;
  r.a = a;
  r.n_spheres = int(spheres.size());
  r.symmetric = is_cube_symmetric(spheres, 1e-12 * a);
  r.ideal_volume = superball_volume(s, a);
  r.ideal_moment = superball_principal_moment(s, a);

  // A symmetric clump's chamber members generate it: integrate the chamber only (48x cheaper).
  SphereList generators;
  for (const Sphere& sp : spheres) {
    if (in_chamber(sp.centre)) generators.push_back(sp);
  }
  UnionOptions options;
  options.relative_tolerance = 1e-11;
  r.union_props =
      r.symmetric ? symmetric_union_moments(generators, options) : union_moments(spheres, options);
  r.fill = r.union_props.volume / r.ideal_volume;
  r.fill_error = r.union_props.volume_error / r.ideal_volume;

  // Surface error: the chamber patch suffices for a symmetric clump (a chamber point's nearest
  // orbit member is the chamber's own); otherwise all 48 images of each sample.
  double sum_w = 0.0, sum_wd2 = 0.0;
  for (const SurfaceSample& sample : chamber_surface(s, a, surface_resolution)) {
    if (r.symmetric) {
      const double d = distance_to_union(sample.point, generators);
      sum_w += sample.weight;
      sum_wd2 += sample.weight * d * d;
      r.surface_max = std::max(r.surface_max, d);
      ++r.surface_samples;
      continue;
    }
    for (const Vec3& p : cube_images(sample.point)) {
      const double d = distance_to_union(p, spheres);
      sum_w += sample.weight;
      sum_wd2 += sample.weight * d * d;
      r.surface_max = std::max(r.surface_max, d);
      ++r.surface_samples;
    }
  }
  r.surface_rms = std::sqrt(sum_wd2 / sum_w);

  r.exposed = exposed_spheres(spheres, burial_margin);
  r.n_buried = r.n_spheres - int(r.exposed.size());
  if (!spheres.empty()) {
    r.r_min = r.r_max = spheres.front().radius;
    for (const Sphere& sp : spheres) {
      r.r_min = std::min(r.r_min, sp.radius);
      r.r_max = std::max(r.r_max, sp.radius);
    }
  }
  r.outside = spheres_outside(spheres, s, a);
  return r;
}

}  // namespace superdem
