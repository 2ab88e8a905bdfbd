#include "geometry/superball.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace superdem {

namespace {

bool is_sphere(double s) {
  return s == 2.0;
}

/// φ(n) = n·p − h(n) for n = (1, v, w)/|(1, v, w)|, p folded into 0 <= p_z <= p_y <= p_x.
double normal_objective(const Vec3& p, double v, double w, double q, double a) {
  const double hn = a * std::pow(1.0 + std::pow(v, q) + std::pow(w, q), 1.0 / q);
  return (p.x() + v * p.y() + w * p.z() - hn) / std::sqrt(1.0 + v * v + w * w);
}

struct ChartPoint {
  double v, w, value;
};

/// Keep (v, w) in the chart of the fundamental normal triangle 0 <= w <= v <= 1.
void clamp_chart(double& v, double& w) {
  v = std::clamp(v, 0.0, 1.0);
  w = std::clamp(w, 0.0, v);
}

/// Compass (pattern) search, steps halving to 1e-11: deterministic and derivative-free, so it
/// copes with the |n_i|^q kinks on the triangle's edges where q < 2.
ChartPoint refine_normal(const Vec3& p, ChartPoint start, double q, double a, double step) {
  static constexpr std::array<std::array<double, 2>, 8> directions{
      {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, -1}, {1, -1}, {-1, 1}}};
  ChartPoint best = start;
  while (step > 1e-11) {
    bool moved = false;
    for (const auto& d : directions) {
      double v = best.v + step * d[0], w = best.w + step * d[1];
      clamp_chart(v, w);
      const double value = normal_objective(p, v, w, q, a);
      if (value > best.value) {
        best = {v, w, value};
        moved = true;
      }
    }
    if (!moved) step *= 0.5;
  }
  return best;
}

}  // namespace

double superball_volume(double s, double a) {
  if (is_sphere(s)) return 4.0 / 3.0 * std::numbers::pi * a * a * a;
  const double g = std::tgamma(1.0 + 1.0 / s);
  return 8.0 * a * a * a * g * g * g / std::tgamma(1.0 + 3.0 / s);
}

// Dirichlet's integral over the positive octant of sum x_i^s <= 1:
//   ∫ x^(p-1) y^(q-1) z^(r-1) dV = Γ(p/s)Γ(q/s)Γ(r/s) / (s^3 Γ(1 + (p+q+r)/s)),
// so ∫ x² dV over the body = 8 Γ(3/s)Γ(1/s)² / (s³ Γ(1+5/s)) a^5 and I = 2 ∫ x² dV by symmetry.
// Exact to rounding (tgamma is accurate to a few ulp); the unit tests check it against an
// independent double-exponential quadrature to 1e-12.
double superball_principal_moment(double s, double a) {
  const double a5 = a * a * a * a * a;
  if (is_sphere(s)) return 8.0 / 15.0 * std::numbers::pi * a5;
  const double g1 = std::tgamma(1.0 / s);
  const double x2 = 8.0 * std::tgamma(3.0 / s) * g1 * g1 / (s * s * s * std::tgamma(1.0 + 5.0 / s));
  return 2.0 * x2 * a5;
}

double superball_implicit(const Vec3& p, double s, double a) {
  return std::pow(std::abs(p.x()) / a, s) + std::pow(std::abs(p.y()) / a, s) +
         std::pow(std::abs(p.z()) / a, s);
}

double superball_support(const Vec3& n, double s, double a) {
  if (is_sphere(s)) return a * n.norm();
  const double q = s / (s - 1.0);
  return a * std::pow(std::pow(std::abs(n.x()), q) + std::pow(std::abs(n.y()), q) +
                          std::pow(std::abs(n.z()), q),
                      1.0 / q);
}

Vec3 superball_radial_point(const Vec3& d, double s, double a) {
  return d * std::pow(superball_implicit(d, s, a), -1.0 / s);
}

SurfaceProjection superball_project(const Vec3& p, double s, double a) {
  if (is_sphere(s)) {
    const double r = p.norm();
    const Vec3 n = r > 0.0 ? Vec3(p / r) : Vec3(1.0, 0.0, 0.0);
    return {r - a, a * n, n};
  }
  // Fold p into the fundamental chamber 0 <= z <= y <= x of the cube group; the maximising
  // normal then lies in the same chamber (rearrangement inequality), i.e. in the chart
  // n ∝ (1, v, w), 0 <= w <= v <= 1. Remember the permutation and signs to unfold it.
  std::array<int, 3> axis{0, 1, 2};
  std::sort(axis.begin(), axis.end(), [&](int i, int j) {
    return std::abs(p[i]) != std::abs(p[j]) ? std::abs(p[i]) > std::abs(p[j]) : i < j;
  });
  const Vec3 folded(std::abs(p[axis[0]]), std::abs(p[axis[1]]), std::abs(p[axis[2]]));
  const double q = s / (s - 1.0);

  // Global stage: a 17 x 17 grid over the triangle, then refine the two best seeds.
  constexpr int grid = 16;
  ChartPoint first{0, 0, -1e300}, second{0, 0, -1e300};
  for (int i = 0; i <= grid; ++i) {
    for (int j = 0; j <= i; ++j) {
      const double v = double(i) / grid, w = double(j) / grid;
      const ChartPoint c{v, w, normal_objective(folded, v, w, q, a)};
      if (c.value > first.value) {
        second = first;
        first = c;
      } else if (c.value > second.value) {
        second = c;
      }
    }
  }
  ChartPoint best = refine_normal(folded, first, q, a, 1.0 / grid);
  const ChartPoint other = refine_normal(folded, second, q, a, 1.0 / grid);
  if (other.value > best.value) best = other;

  const Vec3 n_folded = Vec3(1.0, best.v, best.w).normalized();
  Vec3 n;
  for (int k = 0; k < 3; ++k) n[axis[k]] = std::copysign(n_folded[k], p[axis[k]]);
  return {best.value, p - best.value * n, n};
}

double superball_signed_distance(const Vec3& p, double s, double a) {
  return superball_project(p, s, a).signed_distance;
}

double superball_inscribed_radius(const Vec3& p, double s, double a) {
  return std::max(0.0, -superball_signed_distance(p, s, a));
}

}  // namespace superdem
