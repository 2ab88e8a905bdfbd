#include <gtest/gtest.h>

#include <random>

#include "contact/contact_law.hpp"
#include "dynamics/force_pass.hpp"
#include "../support.hpp"

using namespace superdem;

namespace {

/// Two unit spheres of body mass 2 (m_eff = 1), i at (1.9, 0, 0) sliding in +y at 0.5 and
/// approaching at 1: the hand calculation below.
SystemState two_spheres(double mu) {
  Shape ball = make_sphere_shape("ball", 1.0);
  ball.mass_properties.mass = 2.0;
  SystemState s = scenes::open_state({ball});
  s.bodies.add(1, 0, Vec3(1.9, 0, 0), Quat::Identity(), Vec3(-1, 0.5, 0), Vec3::Zero());
  s.bodies.add(2, 0, Vec3::Zero(), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  (void)mu;
  return s;
}

ContactTotals one_evaluation(SystemState& s, const ContactParameters& p) {
  SphereFrames frames;
  frames.layout(s);
  frames.update(s);
  ContactList list(0.1);
  list.build(s, frames, -1);
  WallContacts walls;
  ForceScratch scratch;
  return compute_forces(s, frames, list, walls, p, 1e-4, 0, {.update_springs = true, .observe = true}, scratch);
}

}  // namespace

TEST(ContactLaw, HandComputedNormalTangentialAndTorque) {
  SystemState s = two_spheres(0.5);
  ContactParameters p;  // kn 2e5, kt 1e5, gamma_n 33.5, gamma_t 16.75, mu 0.5
  const ContactTotals t = one_evaluation(s, p);
  EXPECT_EQ(t.sphere_contacts, 1);
  // F_n = kn * 0.1 + m_eff * gamma_n * 1 = 20033.5; xi = v_t dt = 5e-5 y;
  // F_t = -(kt * 5e-5 + m_eff * gamma_t * 0.5) = -13.375 y.
  EXPECT_NEAR(s.bodies.force[0].x(), 20033.5, 1e-9);
  EXPECT_NEAR(s.bodies.force[0].y(), -13.375, 1e-12);
  EXPECT_NEAR(s.bodies.force[0].z(), 0.0, 1e-15);
  // Lever to the middle of the overlap: (-0.95, 0, 0) from i, (+0.95, 0, 0) from j.
  EXPECT_NEAR(s.bodies.torque[0].z(), 0.95 * 13.375, 1e-12);
  EXPECT_NEAR(s.bodies.torque[1].z(), 0.95 * 13.375, 1e-12);
  EXPECT_NEAR(t.elastic_energy, 0.5 * 2e5 * 0.01 + 0.5 * 1e5 * 25e-10, 1e-9);
}

TEST(ContactLaw, LammpsLeverArmUsesTheSphereRadius) {
  SystemState s = two_spheres(0.5);
  ContactParameters p;
  p.lever_arm = LeverArm::sphere_radius;
  one_evaluation(s, p);
  EXPECT_NEAR(s.bodies.torque[0].z(), 1.0 * 13.375, 1e-12);
  EXPECT_NEAR(s.bodies.torque[1].z(), 1.0 * 13.375, 1e-12);
}

TEST(ContactLaw, CoulombCapScalesForceAndResetsSpring) {
  ContactParameters p;
  p.mu = 1e-4;
  const Vec3 n = Vec3::UnitX(), v_t(0, 0.5, 0);
  const double fn = 20033.5, m_eff = 1.0, dt = 1e-4;
  const TangentialResult r = tangential_force(p, Vec3::Zero(), v_t, n, m_eff, fn, dt);
  EXPECT_TRUE(r.sliding);
  EXPECT_NEAR(r.force.norm(), p.mu * fn, 1e-12);
  EXPECT_NEAR(r.force.y(), -p.mu * fn, 1e-12);
  // The reset spring reproduces the capped force: F_t = -kt xi - m_eff gamma_t v_t.
  const Vec3 again = -(p.kt * r.spring + m_eff * p.gamma_t * v_t);
  EXPECT_LT((again - r.force).norm(), 1e-11);
  // Below the cap nothing is rescaled.
  p.mu = 0.5;
  const TangentialResult free = tangential_force(p, Vec3::Zero(), v_t, n, m_eff, fn, dt);
  EXPECT_FALSE(free.sliding);
  EXPECT_NEAR(free.spring.y(), 5e-5, 1e-18);
}

TEST(ContactLaw, SpringIsProjectedOntoTheNewTangentPlane) {
  ContactParameters p;
  const Vec3 n = Vec3(1, 1, 0).normalized();
  const TangentialResult r = tangential_force(p, Vec3(0, 1e-4, 0), Vec3::Zero(), n, 1.0, 1e4, 1e-4);
  EXPECT_NEAR(r.spring.dot(n), 0.0, 1e-20);
  EXPECT_NEAR(r.spring.y(), 0.5e-4, 1e-19);
}

TEST(ContactLaw, RestitutionFormulaGivesThePapersValue) {
  // PHYSICS.md §3: two s = 2 bodies of density 1 give e = 0.8432, a sphere on a wall 0.7854.
  ContactParameters p;
  const double m = 4.0 / 3.0 * M_PI;
  EXPECT_NEAR(restitution_coefficient(p, m / 2), 0.843212, 1e-6);
  EXPECT_NEAR(restitution_coefficient(p, m), 0.785424, 1e-6);
}

TEST(ContactLaw, NewtonsThirdLawAndAngularMomentumBetweenClumps) {
  const Shape s3 = scenes::anchor_clump("superball_s3");
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    SystemState s = scenes::open_state({s3});
    auto random_q = [&] { Quat q(g(rng), g(rng), g(rng), g(rng)); q.normalize(); return q; };
    const Vec3 xi(1.0 + 0.2 * g(rng), 0.3 * g(rng), 0.3 * g(rng));
    s.bodies.add(1, 0, xi, random_q(), Vec3(g(rng), g(rng), g(rng)), Vec3(g(rng), g(rng), g(rng)));
    s.bodies.add(2, 0, -xi, random_q(), Vec3(g(rng), g(rng), g(rng)), Vec3(g(rng), g(rng), g(rng)));
    ContactParameters p;
    const ContactTotals t = one_evaluation(s, p);
    if (t.sphere_contacts == 0) continue;
    const Vec3 total_force = s.bodies.force[0] + s.bodies.force[1];
    const double scale = s.bodies.force[0].norm();
    EXPECT_LT(total_force.norm(), 1e-12 * scale);
    const Vec3 total_torque = s.bodies.position[0].cross(s.bodies.force[0]) + s.bodies.torque[0] +
                              s.bodies.position[1].cross(s.bodies.force[1]) + s.bodies.torque[1];
    EXPECT_LT(total_torque.norm(), 1e-12 * scale * 4.0) << "trial " << trial;
  }
}
