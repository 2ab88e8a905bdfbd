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
  const double phi = p.result["packing_fraction"]["phi"].get<double>();
  const double z = p.result["coordination"]["z_no_rattlers"].get<double>();
  EXPECT_GE(phi, 0.634);
  EXPECT_LE(phi, 0.645);
  EXPECT_GE(z, 5.9);
  EXPECT_LE(z, 6.1);
  expect_stable_audit(p.result);
  expect_stable_on(p);
}

TEST(PackingValidation, FrictionalSpheresJamLooseWithFewerContacts) {
  Packed p = pack_spheres(100, 1.0, 1, 0.15);
  const double phi = p.result["packing_fraction"]["phi"].get<double>();
  const double z = p.result["coordination"]["z_no_rattlers"].get<double>();
  EXPECT_GE(phi, 0.54);
  EXPECT_LE(phi, 0.58);
  EXPECT_GE(z, 4.0);
  EXPECT_LE(z, 4.6);
  expect_stable_audit(p.result);
  expect_stable_on(p);
}
