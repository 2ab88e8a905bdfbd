#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>

#include "boundary/periodic.hpp"
#include "math/quaternion.hpp"
#include "neighbor/contact_list.hpp"
#include "../support.hpp"

using namespace superdem;

namespace {

using PairSet = std::set<std::tuple<int, int, int, int>>;  // body i, body j, sphere a, sphere b

/// Every sphere pair of different bodies closer than r_a + r_b + extra, by brute force over
/// the spheres' own minimum images (the box's, tilt included; independent of the list's cells
/// and culls).
PairSet brute_force(const SystemState& s, double extra) {
  PairSet out;
  const Bodies& b = s.bodies;
  for (std::size_t i = 0; i < b.size(); ++i)
    for (std::size_t j = i + 1; j < b.size(); ++j) {
      const Shape& si = s.shapes[b.shape[i]];
      const Shape& sj = s.shapes[b.shape[j]];
      // Exact prefilter: no sphere pair within reach if the bounding spheres are not.
      if (minimum_image(s.box, b.position[i] - b.position[j]).norm() >= si.bounding_radius + sj.bounding_radius + extra)
        continue;
      for (int a : si.contact_spheres)
        for (int c : sj.contact_spheres) {
          const Vec3 xa = b.position[i] + b.orientation[i] * si.spheres[a].centre;
          const Vec3 xc = b.position[j] + b.orientation[j] * sj.spheres[c].centre;
          const Vec3 d = minimum_image(s.box, xa - xc);
          if (d.norm() < si.spheres[a].radius + sj.spheres[c].radius + extra) out.insert({(int)i, (int)j, a, c});
        }
    }
  return out;
}

PairSet listed(const SystemState& s, const SphereFrames& f, const ContactList& l, bool touching_only) {
  PairSet out;
  for (std::size_t c = 0; c < l.sphere_a.size(); ++c) {
    const BodyPair& bp = l.body_pairs[l.pair_of[c]];
    if (touching_only) {
      const SphereOffset& a = f.offset[l.sphere_a[c]];
      const SphereOffset& b = f.offset[l.sphere_b[c]];
      const Vec3 d = minimum_image(s.box, s.bodies.position[bp.i] - s.bodies.position[bp.j]) + Vec3(a.x, a.y, a.z) -
                     Vec3(b.x, b.y, b.z);
      if (d.norm() >= a.radius + b.radius) continue;
    }
    out.insert({bp.i, bp.j, f.sphere_in_shape[l.sphere_a[c]], f.sphere_in_shape[l.sphere_b[c]]});
  }
  return out;
}

SystemState random_packing(int n, double length, unsigned seed) {
  const Shape s3 = scenes::anchor_clump("superball_s3");
  SystemState s;
  s.shapes = {s3};
  s.box.length = Vec3::Constant(length);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, length);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < n; ++k) {
    Quat q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    // Bodies overlap freely here: the list must be right for any configuration.
    s.bodies.add(k + 1, 0, Vec3(u(rng), u(rng), u(rng)), q, Vec3::Zero(), Vec3::Zero());
  }
  return s;
}

}  // namespace

TEST(ContactList, EqualsBruteForcePairByPairAcrossPeriodicBoundaries) {
  SystemState s = random_packing(60, 9.0, 3);  // dense enough that many pairs cross the boundary
  const double skin = 0.15;
  SphereFrames f;
  f.layout(s);
  f.update(s);
  ContactList list(skin);
  list.build(s, f, -1);
  const PairSet expected_candidates = brute_force(s, skin);
  const PairSet got = listed(s, f, list, false);
  EXPECT_EQ(got, expected_candidates);
  EXPECT_EQ(listed(s, f, list, true), brute_force(s, 0.0));
  // Some listed pairs must really cross the boundary for this test to mean anything.
  int crossing = 0;
  for (const BodyPair& bp : list.body_pairs)
    if ((s.bodies.position[bp.i] - s.bodies.position[bp.j]).cwiseAbs().maxCoeff() > 4.5) ++crossing;
  EXPECT_GT(crossing, 10);
}

TEST(ContactList, CellBinningMatchesBruteForceInALargeBox) {
  SystemState s = random_packing(400, 24.0, 5);  // >= 3 cells per axis: the binned path
  SphereFrames f;
  f.layout(s);
  f.update(s);
  ContactList list(0.1);
  list.build(s, f, -1);
  EXPECT_EQ(listed(s, f, list, false), brute_force(s, 0.1));
}

TEST(ContactList, StaysCompleteUntilItAsksForARebuild) {
  SystemState s = random_packing(60, 9.0, 11);
  const double skin = 0.2;
  SphereFrames f;
  f.layout(s);
  f.update(s);
  ContactList list(skin);
  list.build(s, f, -1);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  int checked = 0;
  for (int move = 0; move < 200; ++move) {
    for (std::size_t b = 0; b < s.bodies.size(); ++b) {
      s.bodies.position[b] += 0.004 * Vec3(g(rng), g(rng), g(rng));
      s.bodies.orientation[b] = rotation_quaternion(0.004 * Vec3(g(rng), g(rng), g(rng))) * s.bodies.orientation[b];
    }
    wrap_into_box(s.box, s.bodies);
    f.update(s);
    if (list.needs_rebuild(s)) break;
    // Every touching pair must be a candidate.
    const PairSet touching = brute_force(s, 0.0);
    const PairSet candidates = listed(s, f, list, false);
    for (const auto& t : touching) ASSERT_TRUE(candidates.count(t)) << "move " << move;
    ++checked;
  }
  EXPECT_GT(checked, 3);
  EXPECT_LT(checked, 200);  // it did ask for a rebuild eventually
}

namespace {

/// The 400 s = 3 clumps of random_packing in a box of 24 with an xy tilt: the list built by the
/// cell path (it must take it) is the brute-force set, and more than 20 of its pairs meet through
/// the tilted boundary (for the test to mean something).
void expect_binned_pairs_match_brute_force(double tilt) {
  SystemState s = random_packing(400, 24.0, 17);
  s.box.tilt_xy = tilt;
  wrap_into_box(s.box, s.bodies);
  SphereFrames f;
  f.layout(s);
  f.update(s);
  ContactList list(0.1);
  list.build(s, f, -1);
  EXPECT_TRUE(list.last_build_binned()) << "tilt " << tilt;
  const PairSet expected = brute_force(s, 0.1);
  EXPECT_EQ(listed(s, f, list, false), expected) << "tilt " << tilt;
  int across = 0;
  for (const auto& [i, j, a, c] : expected)
    if (std::abs(s.bodies.position[i].y() - s.bodies.position[j].y()) > 12.0) ++across;
  EXPECT_GT(across, 20) << "tilt " << tilt;
}

}  // namespace

TEST(ContactList, CellBinningMatchesBruteForceInATiltedBox) {
  // The cell path's stencil follows the tilt across y (x offsets floor(t) - 1 to ceil(t) + 1):
  // tilts of either sign, below and above one cell (s = 3 clumps, reach 2 x 1.199 + 0.1: 9
  // cells of 2.67).
  for (double tilt : {0.7, -2.9, 4.1, -5.2}) expect_binned_pairs_match_brute_force(tilt);
}

TEST(ContactList, CellBinningHoldsForTiltsOfManyBoxLengths) {
  // A shear run's tilt grows without bound; the images depend on it modulo the box's x length,
  // so the cell path must hold (and be taken) at any tilt: the same pairs as brute force, at
  // tilts of several box lengths (24) and at half of one, where the stencil shifts the most.
  for (double tilt : {3 * 24.0 + 0.7, -5 * 24.0 - 2.9, 12.0, -12.0, 2 * 24.0 + 8.7, 7 * 24.0 - 11.9})
    expect_binned_pairs_match_brute_force(tilt);
}

TEST(ContactList, ATiltedBoxsRebuildTestTakesTheMovesAtTheTiltOfTheBuild) {
  // Two spheres of radius 1, 2.35 apart along x at the build: beyond reach (2 + skin 0.3).
  // Body 0's image.y is 2 (it crossed y twice). Then the tilt changes by -0.2 and body 0 moves
  // 0.4 along x: they touch. Unwrapped at the current tilt, body 0 moved 0.4 + 2 (-0.2) = 0,
  // and a test on those moves (0 + 0 + |tilt change| 0.2 < 0.3) would keep a list without the
  // touching pair; at the tilt of the build it moved 0.4.
  SystemState s;
  s.shapes = {scenes::anchor_clump("superball_s2")};
  s.box.length = Vec3(20.0, 20.0, 20.0);
  s.box.tilt_xy_rate = -1.0;
  s.bodies.add(1, 0, Vec3(8.0, 10.0, 10.0), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  s.bodies.add(2, 0, Vec3(10.35, 10.0, 10.0), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  s.bodies.image[0] = Eigen::Vector3i(0, 2, 0);
  SphereFrames f;
  f.layout(s);
  f.update(s);
  ContactList list(0.3);
  list.build(s, f, -1);
  ASSERT_TRUE(listed(s, f, list, false).empty());
  s.box.tilt_xy -= 0.2;
  s.bodies.position[0].x() += 0.4;
  f.update(s);
  ASSERT_EQ(brute_force(s, 0.0).size(), 1u);
  EXPECT_TRUE(list.needs_rebuild(s));
}

TEST(ContactList, CellBinningTakesCentresOutsideTheBox) {
  // Centres a few box lengths away (not yet wrapped): the same pairs as when wrapped.
  SystemState s = random_packing(400, 24.0, 23);
  s.box.tilt_xy = 1.3;
  SystemState shifted = s;
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> lattice(-2, 2);
  for (Vec3& x : shifted.bodies.position) {
    const int nx = lattice(rng), ny = lattice(rng), nz = lattice(rng);
    x += Vec3(nx * 24.0 + ny * 1.3, ny * 24.0, nz * 24.0);
  }
  SphereFrames f, g;
  f.layout(s);
  f.update(s);
  g.layout(shifted);
  g.update(shifted);
  ContactList a(0.1), b(0.1);
  a.build(s, f, -1);
  b.build(shifted, g, -1);
  EXPECT_EQ(listed(shifted, g, b, false), listed(s, f, a, false));
  EXPECT_EQ(listed(s, f, a, false), brute_force(s, 0.1));
}

// The culls test sphere groups' balls before their spheres (Shape::groups): with the 125-sphere
// near-cubes of the flows at two sizes (1 and 1.4), densely and freely overlapping, the list is
// still exactly the brute-force set, at a flow's skin and at a wide one.
TEST(ContactList, EqualsBruteForceForNearCubesOfTwoSizes) {
  const Shape small = scenes::builder_clump("ladder/s6_n125", 6.0);
  SphereList scaled = small.spheres;
  for (Sphere& sp : scaled) sp.centre *= 1.4, sp.radius *= 1.4;
  const Shape large = make_shape("large", scaled, small.mass() * 1.4 * 1.4 * 1.4, Vec3::Zero(),
                                 Mat3((small.inertia() * std::pow(1.4, 5)).asDiagonal()), "large");
  SystemState s;
  s.shapes = {small, large};
  s.box.length = Vec3(11.0, 10.0, 9.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 40; ++k) {
    Quat q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    s.bodies.add(k + 1, k % 3 == 0 ? 1 : 0, Vec3(11.0 * u(rng), 10.0 * u(rng), 9.0 * u(rng)), q, Vec3::Zero(),
                 Vec3::Zero());
  }
  SphereFrames f;
  f.layout(s);
  f.update(s);
  for (double skin : {0.02, 0.3}) {
    SCOPED_TRACE(skin);
    ContactList list(skin);
    list.build(s, f, -1);
    EXPECT_EQ(listed(s, f, list, false), brute_force(s, skin));
    EXPECT_EQ(listed(s, f, list, true), brute_force(s, 0.0));
    EXPECT_GT(list.sphere_a.size(), 1000u);
  }
}
