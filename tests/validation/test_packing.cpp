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
