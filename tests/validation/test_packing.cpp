// Jammed sphere packings from the packing protocol against the known values (issue 6,
// PHYSICS.md §8): frictionless spheres jam at random close packing with an isostatic backbone
// (z = 2d = 6), frictional ones (mu = 1) near random loose packing with z near d + 1 = 4; and a
// finished packing is mechanically stable with the drag off.
#include <gtest/gtest.h>

#include "../packing_support.hpp"

using namespace superdem;
using namespace superdem::packing_tests;

// The demo campaign's packings (100 bodies, from phi = 0.15, seed 1), small enough for CI;
// the bounds. The 1000-body versions are the slow tests (tests/slow/test_packing_slow.cpp).
TEST(PackingValidation, FrictionlessSpheresJamAtRandomClosePackingWithAnIsostaticBackbone) {
  Packed p = pack_spheres(100, 0.0, 1, 0.15);
  expect_packed_within(p, 0.634, 0.645, 5.9, 6.1);
}

TEST(PackingValidation, FrictionalSpheresJamLooseWithFewerContacts) {
  Packed p = pack_spheres(100, 1.0, 1, 0.15);
  expect_packed_within(p, 0.54, 0.58, 4.0, 4.6);
}

// mu = 0.3 against Agnolin & Roux (2007): phi 0.593, z 4.5. A frictional packing's density
// depends on how much the compression dissipates (README, "The packing protocol": measured,
// 100 spheres: phi 0.569 with the default drag time 0.1, about 0.60 with 1.0; at mu = 0 the
// drag changes nothing). The weak drag is the protocol that reference value belongs
// to; the default (strong) drag is the one that matches Silbert's mu = 1 value above. Two seeds
// Four seeds (the spread of 100-body packings is about 0.01 in phi, so their mean is good to
// 0.005); the mean phi within 0.012 of the reference, z within 0.25.
TEST(PackingValidation, FrictionalSpheresAtMu03ReachAgnolinAndRouxWithAWeakDrag) {
  double phi = 0.0, z = 0.0;
  for (int seed : {1, 2, 3, 4}) {
    Packed p = pack_spheres(100, 0.3, seed, 0.15, {{"drag_time", 1.0}});
    expect_stable_audit(p.result);
    phi += 0.25 * p.result["packing_fraction"]["phi"].get<double>();
    z += 0.25 * p.result["coordination"]["z_no_rattlers"].get<double>();
  }
  std::printf("[ packing ] mu 0.3, drag time 1, four seeds: mean phi %.4f, z %.3f\n", phi, z);
  EXPECT_NEAR(phi, 0.593, 0.012);
  EXPECT_NEAR(z, 4.5, 0.25);
}

// A bidisperse mixture (the flow cell's sizes, 1 : 1.4, here in equal numbers, 50 + 50):
// frictionless bidisperse spheres of this ratio jam at phi about 0.64 with an isostatic
// backbone (O'Hern, Silbert, Liu & Nagel, PRE 68, 011306 (2003): phi_J 0.639-0.648 for
// 1 : 1.4 in 3D). The mixture's counts and sizes are what the case asked for, and phi is from
// both species' volumes. Measured with the 8-unit hold (tests/perf/packing_stability_2026-12-20.txt):
// seeds 1-8 give phi 0.626-0.642, mean 0.635, standard deviation 0.005, so the mean of two seeds
// scatters by 0.0034; 200 + 200 bodies gave 0.641 and 0.640 (a 2-unit hold), so 100 bodies sit
// about 0.005 lower. The mean of the first two seeds is held to the reference's range, its low
// end lowered by that finite-size shift, widened by three standard deviations of a two-seed mean
// (0.010): [0.624, 0.658]. (The range widened by one seed deviation, used before, fails about
// one seed pair in 14 by chance alone.)
TEST(PackingValidation, BidisperseFrictionlessSpheresJamNearRandomClosePacking) {
  double phi_mean = 0.0;
  for (int seed : {1, 2}) {
    Packed p = pack_case({{"shapes", {{{"name", "small"}, {"sphere", 1.0}}, {{"name", "large"}, {"sphere", 1.4}}}},
                          {"bodies", {{{"shape", "small"}, {"count", 50}}, {{"shape", "large"}, {"count", 50}}}},
                          {"box", {{"packing_fraction", 0.15}}},
                          {"contact", {{"mu", 0.0}}},
                          {"seed", seed},
                          {"initial", {{"speed", 0.1}}},
                          {"protocol", {{"type", "packing"}}}});
    const SystemState& s = p.sim.state();
    ASSERT_EQ(s.shapes.size(), 2u);
    int small = 0, large = 0;
    double volume = 0.0;
    for (int shape : s.bodies.shape) {
      const double r = s.shapes[shape].spheres.at(0).radius;
      (std::abs(r - 1.0) < 1e-12 ? small : large) += 1;
      volume += 4.0 / 3.0 * M_PI * r * r * r;
    }
    EXPECT_EQ(small, 50);
    EXPECT_EQ(large, 50);
    const double phi = p.result["packing_fraction"]["phi"].get<double>();
    EXPECT_NEAR(phi, volume / s.box.volume(), 1e-12);  // from both species' volumes
    phi_mean += 0.5 * phi;
    expect_packed_within(p, 0.62, 0.66, 5.9, 6.1);  // each seed: z isostatic, stable, phi sane
  }
  EXPECT_GE(phi_mean, 0.624);
  EXPECT_LE(phi_mean, 0.658);
}
