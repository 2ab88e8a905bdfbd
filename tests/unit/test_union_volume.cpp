// Union volume and moments against analytic lenses, the symmetric (chamber) integration against
// the expanded one, and a symmetric clump against plain Monte Carlo within its error.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "geometry/cube_symmetry.hpp"
#include "geometry/union_volume.hpp"

namespace superdem {
namespace {

double ball(double r) {
  return 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

TEST(UnionVolume, TwoSpheresMatchTheLens) {
  for (const double d : {0.0, 0.1, 0.35, 0.9, 1.5, 1.79, 2.5}) {
    const Vec3 offset = d * Vec3(0.48, 0.64, 0.6);  // unit direction, oblique to every axis
    const SphereList two{{Vec3(0.1, -0.2, 0.3), 1.0}, {Vec3(0.1, -0.2, 0.3) + offset, 0.8}};
    const UnionMoments u = union_moments(two);
    const double exact = ball(1.0) + ball(0.8) - lens_volume(1.0, 0.8, d);
    EXPECT_NEAR(u.volume / exact, 1.0, 1e-11) << "d = " << d;
    EXPECT_LT(u.volume_error, 1e-9 * exact);
  }
  // Lens formula limits: tangent spheres, and a sphere inside another.
  EXPECT_DOUBLE_EQ(lens_volume(1.0, 0.5, 1.5), 0.0);
  EXPECT_NEAR(lens_volume(1.0, 0.5, 0.5), ball(0.5), 1e-14);
  // Two equal spheres at distance d: 2 × cap of height r − d/2.
  const double h = 1.0 - 0.3;
  EXPECT_NEAR(lens_volume(1.0, 1.0, 0.6), 2.0 * std::numbers::pi * h * h * (3.0 - h) / 3.0, 1e-14);
}

TEST(UnionVolume, IdenticalAndNestedSpheresCountOnce) {
  const SphereList same{
      {Vec3(0.2, 0.1, 0), 0.7}, {Vec3(0.2, 0.1, 0), 0.7}, {Vec3(0.25, 0.1, 0), 0.2}};
  EXPECT_NEAR(union_volume(same) / ball(0.7), 1.0, 1e-11);
}

TEST(UnionVolume, MomentsOfTwoSpheresByInclusionExclusion) {
  // Centroid along the axis from the lens position: the lens centroid sits on the axis at the
  // radical plane's side; check only the invariant parts: volume and transverse symmetry.
  const SphereList two{{Vec3(0, 0, 0), 1.0}, {Vec3(0.9, 0, 0), 0.6}};
  const UnionMoments u = union_moments(two);
  EXPECT_NEAR(u.centroid.y(), 0.0, 1e-12);
  EXPECT_NEAR(u.centroid.z(), 0.0, 1e-12);
  EXPECT_NEAR(u.inertia(1, 1), u.inertia(2, 2), 1e-10);
  EXPECT_NEAR(u.inertia(0, 1), 0.0, 1e-12);
  // A single off-centre sphere: parallel-axis-free inertia about its own centre.
  const UnionMoments one = union_moments({{Vec3(0.3, -0.2, 0.5), 0.4}});
  EXPECT_NEAR(one.inertia(0, 0), 0.4 * ball(0.4) * 0.16, 1e-14);
}

SphereList test_generators() {
  return {{Vec3(0, 0, 0), 0.9},          {Vec3(0.55, 0, 0), 0.45},    {Vec3(0.5, 0.5, 0.5), 0.4},
          {Vec3(0.6, 0.6, 0.0), 0.35},   {Vec3(0.7, 0.3, 0.0), 0.3},  {Vec3(0.65, 0.35, 0.35), 0.3},
          {Vec3(0.62, 0.62, 0.2), 0.32}, {Vec3(0.7, 0.4, 0.15), 0.25}};
}

TEST(UnionVolume, ChamberIntegrationEqualsTheExpandedClump) {
  const SphereList generators = test_generators();
  const SphereList all = expand_orbits(generators);
  ASSERT_EQ(all.size(), 1u + 6 + 8 + 12 + 24 + 24 + 24 + 48);
  const UnionMoments sym = symmetric_union_moments(generators);
  const UnionMoments full = union_moments(all);
  EXPECT_NEAR(sym.volume / full.volume, 1.0, 1e-10);
  EXPECT_LT(full.centroid.norm(), 1e-10);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(full.inertia(i, i) / sym.inertia(0, 0), 1.0, 1e-9);
    for (int j = 0; j < 3; ++j) {
      if (i != j) {
        EXPECT_NEAR(full.inertia(i, j) / sym.inertia(0, 0), 0.0, 1e-9);
      }
    }
  }
}

TEST(UnionVolume, SymmetricClumpAgreesWithMonteCarlo) {
  const SphereList generators = test_generators();
  const SphereList all = expand_orbits(generators);
  const UnionMoments exact = symmetric_union_moments(generators);
  std::mt19937_64 rng(20240611);  // fixed seed: the test is deterministic
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int n = 200000;
  int hits = 0;
  double r2_sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const Vec3 p(unit(rng), unit(rng), unit(rng));
    for (const Sphere& s : all) {
      if ((p - s.centre).squaredNorm() <= s.radius * s.radius) {
        ++hits;
        r2_sum += p.squaredNorm();
        break;
      }
    }
  }
  const double box = 8.0, frac = double(hits) / n;
  const double mc = box * frac, sigma = box * std::sqrt(frac * (1.0 - frac) / n);
  EXPECT_NEAR(exact.volume, mc, 4.0 * sigma);
  EXPECT_LT(exact.volume_error, 1e-9 * exact.volume);
  // Isotropic inertia (2/3)∫|r|² against its Monte Carlo estimate, to a few per cent.
  EXPECT_NEAR(exact.inertia(0, 0) / (2.0 / 3.0 * box * r2_sum / n), 1.0, 0.02);
}

TEST(UnionVolume, ErrorEstimateCoversTheTruth) {
  const SphereList generators = test_generators();
  UnionOptions loose;
  loose.relative_tolerance = 1e-6;
  const UnionMoments coarse = symmetric_union_moments(generators, loose);
  const UnionMoments fine = symmetric_union_moments(generators);
  EXPECT_LE(std::abs(coarse.volume - fine.volume), coarse.volume_error + 1e-12);
}

}  // namespace
}  // namespace superdem
