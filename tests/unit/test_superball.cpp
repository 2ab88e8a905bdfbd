// The superball's closed forms against an independent nested double-exponential quadrature,
// the sphere limit, and the support-function geometry (closest point, inscribed radius).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "geometry/superball.hpp"

namespace superdem {
namespace {

/// Tanh-sinh quadrature on [lo, hi]: copes with the (1 − x^s)^(1/s) endpoint singularities.
double tanh_sinh(const std::function<double(double)>& f, double lo, double hi) {
  const double h = 1.0 / 32.0, half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
  double sum = 0.0;
  for (int k = -120; k <= 120; ++k) {
    const double t = k * h;
    const double u = 0.5 * std::numbers::pi * std::sinh(t);
    const double x = std::tanh(u);
    const double w = 0.5 * std::numbers::pi * std::cosh(t) / (std::cosh(u) * std::cosh(u));
    if (w < 1e-300 || std::abs(x) >= 1.0) continue;
    sum += w * f(mid + half * x);
  }
  return sum * h * half;
}

/// 8 ∫∫ g(x, y) Z(x, y) dy dx over the positive quadrant, Z = (1 − x^s − y^s)^(1/s), a = 1.
double octant_integral(double s, const std::function<double(double, double, double)>& g) {
  return 8.0 * tanh_sinh(
                   [&](double x) {
                     const double y_max = std::pow(std::max(0.0, 1.0 - std::pow(x, s)), 1.0 / s);
                     return tanh_sinh(
                         [&](double y) {
                           const double rest = 1.0 - std::pow(x, s) - std::pow(y, s);
                           return g(x, y, rest > 0.0 ? std::pow(rest, 1.0 / s) : 0.0);
                         },
                         0.0, y_max);
                   },
                   0.0, 1.0);
}

TEST(Superball, VolumeMatchesIndependentQuadrature) {
  for (const double s : {2.0, 2.5, 3.0, 4.5, 6.0, 10.0}) {
    const double numeric = octant_integral(s, [](double, double, double z) { return z; });
    EXPECT_NEAR(superball_volume(s) / numeric, 1.0, 1e-10) << "s = " << s;
  }
}

TEST(Superball, PrincipalMomentMatchesIndependentQuadrature) {
  for (const double s : {2.0, 2.5, 3.0, 4.5, 6.0, 10.0}) {
    // I_zz = ∫ (x² + y²) dV: integrate z out analytically as the column height Z.
    const double numeric =
        octant_integral(s, [](double x, double y, double z) { return (x * x + y * y) * z; });
    EXPECT_NEAR(superball_principal_moment(s) / numeric, 1.0, 1e-10) << "s = " << s;
  }
}

TEST(Superball, SphereLimitAndScaling) {
  const double pi = std::numbers::pi;
  EXPECT_DOUBLE_EQ(superball_volume(2.0), 4.0 * pi / 3.0);
  EXPECT_DOUBLE_EQ(superball_principal_moment(2.0), 0.4 * superball_volume(2.0));
  EXPECT_NEAR(superball_volume(2.0 + 1e-9) / (4.0 * pi / 3.0), 1.0, 1e-8);
  EXPECT_NEAR(superball_volume(200.0) / 8.0, 1.0, 1e-2);  // towards the cube of side 2a
  for (const double s : {2.5, 6.0}) {
    EXPECT_NEAR(superball_volume(s, 1.7) / (superball_volume(s) * std::pow(1.7, 3)), 1.0, 1e-14);
    EXPECT_NEAR(
        superball_principal_moment(s, 1.7) / (superball_principal_moment(s) * std::pow(1.7, 5)),
        1.0, 1e-14);
  }
}

TEST(Superball, SupportFunctionBoundsTheSurface) {
  const double s = 4.5;
  for (const Vec3& n :
       {Vec3(1, 0, 0), Vec3(1, 1, 1).normalized(), Vec3(0.3, -0.5, 0.8).normalized()}) {
    const double h = superball_support(n, s);
    double best = -1e300;
    for (int i = 0; i < 200; ++i) {
      for (int j = 0; j < 100; ++j) {
        const double phi = 2.0 * std::numbers::pi * (i + 0.5) / 200,
                     theta = std::numbers::pi * (j + 0.5) / 100;
        const Vec3 d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                     std::cos(theta));
        const double dot = n.dot(superball_radial_point(d, s));
        EXPECT_LE(dot, h + 1e-12);
        best = std::max(best, dot);
      }
    }
    EXPECT_NEAR(best, h, 2e-3);
  }
  EXPECT_DOUBLE_EQ(superball_support(Vec3(0, 2, 0), s, 1.5), 3.0);
}

TEST(Superball, ClosestPointAndInscribedRadius) {
  for (const double s : {2.0, 2.5, 3.0, 6.0}) {
    for (const Vec3& p : {Vec3(0.3, 0.2, 0.1), Vec3(-0.7, 0.1, 0.45), Vec3(0.0, 0.0, 0.9),
                          Vec3(0.6, 0.6, 0.6), Vec3(1.2, -0.3, 0.2), Vec3(0.0, 0.0, 0.0)}) {
      const SurfaceProjection proj = superball_project(p, s);
      // The closest point is on the surface, at the stated distance, along the normal there.
      EXPECT_NEAR(superball_implicit(proj.closest_point, s), 1.0, 1e-9);
      EXPECT_NEAR((proj.closest_point - p).norm(), std::abs(proj.signed_distance), 1e-12);
      const Vec3& x = proj.closest_point;
      const Vec3 gradient(std::copysign(std::pow(std::abs(x.x()), s - 1), x.x()),
                          std::copysign(std::pow(std::abs(x.y()), s - 1), x.y()),
                          std::copysign(std::pow(std::abs(x.z()), s - 1), x.z()));
      EXPECT_NEAR(gradient.normalized().dot(proj.normal), 1.0, 1e-8);
      EXPECT_EQ(proj.signed_distance < 0.0, superball_implicit(p, s) < 1.0);
      // The inscribed sphere stays inside: sample its surface.
      const double r = superball_inscribed_radius(p, s);
      for (int k = 0; k < 400 && r > 0.0; ++k) {
        const double z = 1.0 - (2.0 * k + 1.0) / 400, phi = k * 2.399963229728653;
        const Vec3 d(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
        EXPECT_LE(superball_implicit(p + r * d, s), 1.0 + 1e-12);
      }
    }
  }
  EXPECT_DOUBLE_EQ(superball_inscribed_radius(Vec3::Zero(), 6.0), 1.0);
  EXPECT_DOUBLE_EQ(superball_inscribed_radius(Vec3(2, 0, 0), 3.0), 0.0);
}

}  // namespace
}  // namespace superdem
