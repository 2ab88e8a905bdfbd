#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "dynamics/simulation.hpp"
#include "io/error.hpp"
#include "measure/body_contacts.hpp"
#include "measure/packing.hpp"
#include "measure/radial_distribution.hpp"

using namespace superdem;

namespace {

/// A periodic simple-cubic lattice of n^3 unit spheres at spacing `spacing` (< 2: they overlap).
SystemState cubic_lattice(int n, double spacing) {
  SystemState s;
  s.shapes = {make_sphere_shape("ball", 1.0)};
  s.box.lo = Vec3::Zero();
  s.box.length = Vec3::Constant(n * spacing);
  std::int64_t id = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        s.bodies.add(id++, 0, spacing * Vec3(i + 0.5, j + 0.5, k + 0.5), Quat::Identity(),
                     Vec3::Zero(), Vec3::Zero());
  return s;
}

int slot_of(int n, int i, int j, int k) {
  return (i * n + j) * n + k;
}

std::vector<ContactRecord> lattice_contacts(const SystemState& s) {
  return Simulation(s, SimulationSettings{}).contacts();
}

/// A hand-made contact record between two body slots (geometry irrelevant to the rattler rule).
ContactRecord record(int i, int j) {
  ContactRecord r;
  r.branch = Vec3::Zero();
  r.lever_i = Vec3::Zero();
  r.body_i = i;
  r.body_j = j;
  r.normal = Vec3::UnitX();
  r.overlap = 1e-4;
  r.normal_force = 1.0;
  r.force = Vec3::UnitX();
  return r;
}

SystemState bodies_only(int n) {
  SystemState s;
  s.shapes = {make_sphere_shape("ball", 1.0)};
  s.box.length = Vec3::Constant(100.0);
  for (int b = 0; b < n; ++b)
    s.bodies.add(b, 0, Vec3::Constant(1.0 + 3.0 * b), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  return s;
}

}  // namespace

TEST(MeasurePacking, CubicLatticePackingFraction) {
  const double spacing = 1.999;
  const SystemState s = cubic_lattice(5, spacing);
  // Simple cubic of spheres of radius 1 at spacing d: one sphere per d^3, phi = (4 pi / 3) / d^3
  // (pi/6 = 0.5236 at contact, d = 2).
  const PackingFraction p = packing_fraction(s);
  EXPECT_NEAR(p.phi, std::numbers::pi / 6.0 * std::pow(2.0 / spacing, 3), 1e-14);
  EXPECT_EQ(p.bodies, 125);
  EXPECT_NEAR(p.box_volume, std::pow(5 * spacing, 3), 1e-10);
}

TEST(MeasurePacking, CubicLatticeHasSixContactsAndNoRattlers) {
  const SystemState s = cubic_lattice(5, 1.999);
  const BodyContacts bc = group_body_contacts(lattice_contacts(s));
  ASSERT_EQ(bc.pairs.size(), 375u);  // 3 bonds per site
  for (const BodyContact& c : bc.pairs) {
    EXPECT_EQ(c.sphere_contacts, 1);
    EXPECT_NEAR(c.normal_force, 2e5 * 1e-3, 1e-6);            // kn delta at rest
    EXPECT_NEAR(c.normal.cwiseAbs().maxCoeff(), 1.0, 1e-12);  // along a lattice axis
  }
  const Coordination z = coordination(s, bc);
  EXPECT_EQ(z.min_contacts, 4);
  EXPECT_DOUBLE_EQ(z.z_all, 6.0);
  EXPECT_DOUBLE_EQ(z.z_no_rattlers, 6.0);
  EXPECT_EQ(z.rattlers, 0);
  EXPECT_DOUBLE_EQ(z.rattler_fraction, 0.0);
  ASSERT_EQ(z.contact_number_histogram.size(), 7u);
  EXPECT_EQ(z.contact_number_histogram[6], 125);
}

TEST(MeasurePacking, BodyStrippedOfItsNeighboursIsARattler) {
  const int n = 5;
  SystemState s = cubic_lattice(n, 1.999);
  // Remove the six neighbours of the body at (2, 2, 2): it keeps no contact; each of their
  // other neighbours loses one (6 -> 5 >= 4) and stays.
  const std::vector<int> gone{slot_of(n, 1, 2, 2), slot_of(n, 3, 2, 2), slot_of(n, 2, 1, 2),
                              slot_of(n, 2, 3, 2), slot_of(n, 2, 2, 1), slot_of(n, 2, 2, 3)};
  SystemState t = s;
  t.bodies = Bodies{};
  for (std::size_t b = 0; b < s.bodies.size(); ++b)
    if (std::find(gone.begin(), gone.end(), static_cast<int>(b)) == gone.end())
      t.bodies.add(s.bodies.id[b], 0, s.bodies.position[b], Quat::Identity(), Vec3::Zero(),
                   Vec3::Zero());
  const Coordination z = coordination(t, group_body_contacts(lattice_contacts(t)));
  // 375 bonds, minus 6 per removed body (none of them are bonded to each other).
  EXPECT_EQ(z.contacts, 339);
  EXPECT_EQ(z.bodies, 119);
  EXPECT_EQ(z.rattlers, 1);
  EXPECT_DOUBLE_EQ(z.z_all, 2.0 * 339 / 119);
  EXPECT_DOUBLE_EQ(z.z_no_rattlers, 2.0 * 339 / 118);
  EXPECT_DOUBLE_EQ(z.rattler_fraction, 1.0 / 119);
}

TEST(MeasurePacking, ThreeContactsRattleWithoutFrictionOnly) {
  const int n = 5;
  const SystemState s = cubic_lattice(n, 1.999);
  const int centre = slot_of(n, 2, 2, 2);
  std::vector<ContactRecord> kept;
  for (const ContactRecord& r : lattice_contacts(s)) {
    const int other = r.body_i == centre ? r.body_j : r.body_j == centre ? r.body_i : -1;
    // Drop the centre's contacts with its +x, +y and +z neighbours.
    if (other == slot_of(n, 3, 2, 2) || other == slot_of(n, 2, 3, 2) ||
        other == slot_of(n, 2, 2, 3))
      continue;
    kept.push_back(r);
  }
  const BodyContacts bc = group_body_contacts(kept);
  const Coordination frictionless = coordination(s, bc, RattlerRule::for_friction(0.0));
  EXPECT_EQ(frictionless.rattlers, 1);
  EXPECT_TRUE(frictionless.is_rattler[centre]);
  EXPECT_DOUBLE_EQ(frictionless.z_no_rattlers, 2.0 * (372 - 3) / 124);
  const Coordination frictional = coordination(s, bc, RattlerRule::for_friction(0.5));
  EXPECT_EQ(frictional.min_contacts, 2);
  EXPECT_EQ(frictional.rattlers, 0);
  EXPECT_DOUBLE_EQ(frictional.z_no_rattlers, 2.0 * 372 / 125);
}

TEST(MeasurePacking, RattlerRemovalCascadesAndIgnoresOrder) {
  // A triangle 0-1-2 with a chain 2-3-4-5-6 hanging off it, and a lone body 7. With
  // min_contacts = 2, body 6 (one contact) goes, then 5, 4, 3 in turn: the triangle is left.
  std::vector<ContactRecord> records{record(0, 1), record(1, 2), record(2, 0), record(2, 3),
                                     record(4, 3), record(4, 5), record(5, 6)};
  records.push_back(record(3, 4));  // a second sphere contact of the same body pair
  const SystemState s = bodies_only(8);
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    std::shuffle(records.begin(), records.end(), rng);
    const Coordination z = coordination(s, group_body_contacts(records), RattlerRule{2});
    EXPECT_EQ(z.contacts, 7);
    EXPECT_DOUBLE_EQ(z.z_all, 14.0 / 8);
    EXPECT_EQ(z.rattlers, 5);
    EXPECT_EQ(z.backbone_contacts, 3);
    EXPECT_DOUBLE_EQ(z.z_no_rattlers, 2.0);
    EXPECT_EQ(z.is_rattler, (std::vector<char>{0, 0, 0, 1, 1, 1, 1, 1}));
  }
}

TEST(MeasurePacking, RadialDistributionOfCubicLattice) {
  const int n = 5;
  const double a = 1.999;
  const SystemState s = cubic_lattice(n, a);
  const RadialDistribution g = radial_distribution(s, {.r_max = 0.0, .bins = 199});
  EXPECT_DOUBLE_EQ(g.r_max, 0.5 * n * a);
  ASSERT_EQ(g.g.size(), 199u);
  // Neighbour shells of the simple-cubic lattice within r_max = 2.5 a:
  // |n|^2 = 1, 2, 3, 4, 5, 6 with 6, 12, 8, 6, 24, 24 sites.
  const std::vector<std::pair<double, int>> shells{
      {1.0, 6}, {std::sqrt(2.0), 12}, {std::sqrt(3.0), 8},
      {2.0, 6}, {std::sqrt(5.0), 24}, {std::sqrt(6.0), 24}};
  const double density_other = (g.bodies - 1) / s.box.volume();
  double neighbours = 0.0;
  std::size_t shell = 0;
  for (std::size_t k = 0; k < g.g.size(); ++k) {
    const double lo = k * g.bin_width, hi = lo + g.bin_width;
    const double dv = 4.0 / 3.0 * std::numbers::pi * (hi * hi * hi - lo * lo * lo);
    const bool on_shell =
        shell < shells.size() && shells[shell].first * a >= lo && shells[shell].first * a < hi;
    if (on_shell) {
      EXPECT_GT(g.g[k], 1.0) << "r = " << g.r[k];
      EXPECT_EQ(g.pair_counts[k], g.bodies * shells[shell].second / 2);
      neighbours += density_other * g.g[k] * dv;
      EXPECT_NEAR(
          neighbours,
          [&] {
            int sum = 0;
            for (std::size_t m = 0; m <= shell; ++m) sum += shells[m].second;
            return double(sum);
          }(),
          1e-9);
      ++shell;
    } else {
      EXPECT_EQ(g.g[k], 0.0) << "r = " << g.r[k];
    }
  }
  EXPECT_EQ(shell, shells.size());
}

TEST(MeasurePacking, IdealGasHasFlatRadialDistribution) {
  SystemState s;
  s.shapes = {make_sphere_shape("point", 0.1)};
  s.box.lo = Vec3::Constant(-3.0);
  s.box.length = Vec3::Constant(10.0);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  const int n = 2000;
  for (int b = 0; b < n; ++b)
    s.bodies.add(b, 0, s.box.lo + Vec3(u(rng), u(rng), u(rng)), Quat::Identity(), Vec3::Zero(),
                 Vec3::Zero());
  const RadialDistribution g = radial_distribution(s, {.r_max = 5.0, .bins = 25});
  double chi2 = 0.0;
  for (std::size_t k = 0; k < g.g.size(); ++k) {
    const double lo = k * g.bin_width, hi = lo + g.bin_width;
    const double expected =
        0.5 * n * (n - 1) * 4.0 / 3.0 * std::numbers::pi * (hi * hi * hi - lo * lo * lo) / 1000.0;
    const double sigma = 1.0 / std::sqrt(expected);  // Poisson error of g in this bin
    EXPECT_NEAR(g.g[k], 1.0, 5.0 * sigma) << "r = " << g.r[k];
    chi2 += std::pow((g.g[k] - 1.0) / sigma, 2);
  }
  EXPECT_LT(chi2, 25.0 + 5.0 * std::sqrt(50.0));  // 25 degrees of freedom, 5 standard deviations
}

TEST(MeasurePacking, RadialDistributionRefusesWhatMinimumImageCannotDo) {
  SystemState s = cubic_lattice(3, 2.0);
  EXPECT_THROW(radial_distribution(s, {.r_max = 3.01, .bins = 10}), Error);
  EXPECT_NO_THROW(radial_distribution(s, {.r_max = 3.0, .bins = 10}));
  s.box.tilt_xy = 0.1;
  EXPECT_THROW(radial_distribution(s), Error);
}

TEST(MeasurePacking, JsonCarriesTheNumbersAndTheRule) {
  const SystemState s = cubic_lattice(5, 1.999);
  const BodyContacts bc = group_body_contacts(lattice_contacts(s));
  const nlohmann::json z = coordination(s, bc);
  EXPECT_EQ(z["z_all"].get<double>(), 6.0);
  EXPECT_EQ(z["rattler_rule"]["min_contacts"].get<int>(), 4);
  const nlohmann::json p = packing_fraction(s);
  EXPECT_NEAR(p["phi"].get<double>(), packing_fraction(s).phi, 0.0);
  const nlohmann::json g = radial_distribution(s, {.r_max = 4.0, .bins = 8});
  EXPECT_EQ(g["r"].size(), 8u);
  EXPECT_EQ(g["g"].size(), 8u);
  const nlohmann::json c = bc;
  EXPECT_EQ(c["body_contacts"].get<int>(), 375);
  EXPECT_EQ(c["sphere_contacts_per_pair_histogram"][1].get<int>(), 375);
}
