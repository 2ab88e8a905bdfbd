#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dynamics/integrator.hpp"
#include "dynamics/simulation.hpp"
#include "geometry/superball.hpp"
#include "io/shape_file.hpp"
#include "measure/body_contacts.hpp"
#include "measure/stability.hpp"
#include "../support.hpp"

using namespace superdem;

namespace {


/// An explicit asymmetric shape (principal moments 1, 2, 2.5), to exercise the rotational term.
Shape asymmetric_shape() {
  return make_shape("rotor", {{Vec3::Zero(), 1.0}}, 3.0, Vec3::Zero(),
                    Mat3(Vec3(1.0, 2.0, 2.5).asDiagonal()), "test");
}

}  // namespace

TEST(MeasureStability, KineticEnergyPerBodyAddsUpToTheIntegratorsTotal) {
  SystemState s;
  s.shapes = {scenes::builder_clump("s6_f0.95", 6.0), make_sphere_shape("ball", 1.0), asymmetric_shape()};
  s.box.length = Vec3::Constant(50.0);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss;
  for (int b = 0; b < 30; ++b) {
    const Quat q = Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();
    s.bodies.add(b, b % 3, Vec3::Constant(1.0 + b), q, Vec3(gauss(rng), gauss(rng), gauss(rng)),
                 Vec3(gauss(rng), gauss(rng), gauss(rng)));
  }
  const StabilityAudit a = stability_audit(s, BodyContacts{});
  const KineticEnergy e = kinetic_energy(s.bodies, s.shapes);
  EXPECT_NEAR(a.kinetic_energy_per_body * 30, e.total(), 1e-12 * e.total());
  EXPECT_NEAR(a.translational_per_body * 30, e.translational, 1e-12 * e.total());
  EXPECT_NEAR(a.rotational_per_body * 30, e.rotational, 1e-12 * e.total());
  EXPECT_TRUE(std::isnan(a.max_force_ratio));  // no contact: no force scale

  // One moving body: its energy by hand, M v^2 / 2 + Σ L_k^2 / (2 I_k) in the body frame.
  SystemState one;
  one.shapes = {asymmetric_shape()};
  const Quat q(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  const Vec3 l_body(0.3, -0.4, 0.5);
  one.bodies.add(0, 0, Vec3::Zero(), q, Vec3(1, 2, 2), q * l_body);
  one.bodies.add(1, 0, Vec3::Constant(5.0), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  const double expected = 0.5 * 3.0 * 9.0 + 0.5 * (0.09 / 1.0 + 0.16 / 2.0 + 0.25 / 2.5);
  const StabilityAudit b = stability_audit(one, BodyContacts{});
  EXPECT_NEAR(b.max_kinetic_energy, expected, 1e-13);
  EXPECT_NEAR(b.kinetic_energy_per_body, expected / 2, 1e-13);
}

TEST(MeasureStability, NetForceRatiosUseTheMeanContactForce) {
  SystemState s;
  s.shapes = {make_sphere_shape("ball", 1.0)};
  for (int b = 0; b < 4; ++b)
    s.bodies.add(b, 0, Vec3::Constant(3.0 * b), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  s.bodies.force = {Vec3(3, 4, 0), Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero()};
  s.bodies.torque = {Vec3::Zero(), Vec3(0, 2, 0), Vec3::Zero(), Vec3::Zero()};
  s.forces_current = true;
  BodyContacts bc;
  for (double f : {1.0, 3.0}) {
    BodyContact c;
    c.body_i = 0;
    c.body_j = 1;
    c.normal = Vec3::UnitX();
    c.normal_force = f;
    bc.pairs.push_back(c);
  }
  const StabilityAudit a = stability_audit(s, bc);
  EXPECT_TRUE(a.forces_current);
  EXPECT_DOUBLE_EQ(a.mean_contact_force, 2.0);
  EXPECT_DOUBLE_EQ(a.max_net_force, 5.0);
  EXPECT_DOUBLE_EQ(a.mean_net_force, 6.0 / 4);
  EXPECT_DOUBLE_EQ(a.max_force_ratio, 2.5);
  EXPECT_DOUBLE_EQ(a.mean_force_ratio, 0.75);
  EXPECT_DOUBLE_EQ(a.torque_length, 1.0);
  EXPECT_DOUBLE_EQ(a.max_torque_ratio, 1.0);
  EXPECT_DOUBLE_EQ(a.mean_torque_ratio, 0.25);
  const nlohmann::json j = a;
  EXPECT_EQ(j["max_force_ratio"].get<double>(), 2.5);
}

TEST(MeasureStability, SymmetricLatticeIsBalanced) {
  // A periodic simple-cubic lattice at rest: every body is pushed equally from six sides.
  SystemState s;
  s.shapes = {make_sphere_shape("ball", 1.0)};
  const int n = 5;
  const double spacing = 1.999;
  s.box.length = Vec3::Constant(n * spacing);
  for (int i = 0; i < n * n * n; ++i)
    s.bodies.add(i, 0, spacing * Vec3(i / 25 + 0.5, i / 5 % 5 + 0.5, i % 5 + 0.5), Quat::Identity(),
                 Vec3::Zero(), Vec3::Zero());
  const Simulation sim(s, SimulationSettings{});
  const StabilityAudit a = stability_audit(sim.state(), group_body_contacts(sim.contacts()));
  EXPECT_NEAR(a.mean_contact_force, 200.0, 1e-6);
  EXPECT_LT(a.max_force_ratio, 1e-10);
  EXPECT_LT(a.max_torque_ratio, 1e-10);
  EXPECT_EQ(a.kinetic_energy_per_body, 0.0);
}
