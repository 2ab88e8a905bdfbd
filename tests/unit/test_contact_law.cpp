#include <gtest/gtest.h>

#include <map>
#include <random>
#include <tuple>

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

/// The force pass's inputs for a state that does not move: its sphere frames and a contact list
/// (skin 0.1) built once, and the springs and scratch carried from one evaluation to the next.
struct ForcePass {
  SphereFrames frames;
  ContactList list{0.1};
  WallContacts walls;
  ForceScratch scratch;

  explicit ForcePass(const SystemState& s) {
    frames.layout(s);
    frames.update(s);
    list.build(s, frames, -1);
  }
  ContactTotals evaluate(SystemState& s, const ContactParameters& p, double dt, std::int64_t evaluation) {
    return compute_forces(s, frames, list, walls, p, dt, evaluation, {.update_springs = true, .observe = true},
                          scratch);
  }
};

ContactTotals one_evaluation(SystemState& s, const ContactParameters& p) { return ForcePass(s).evaluate(s, p, 1e-4, 0); }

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

namespace {

/// An asymmetric trimer: spheres of radius 0.5, 0.4, 0.3 off the centre of mass, so levers
/// and offsets are not along the normal.
Shape trimer() {
  const SphereList spheres = {{Vec3(-0.35, 0.05, 0.0), 0.5}, {Vec3(0.3, -0.1, 0.1), 0.4}, {Vec3(0.1, 0.35, -0.2), 0.3}};
  return make_shape("trimer", spheres, 1.7, Vec3::Zero(), Mat3(Vec3(0.21, 0.34, 0.29).asDiagonal()), "trimer");
}

struct Reference {
  std::vector<Vec3> force, torque;
};

/// Brute force over every sphere pair of every body pair with the scalar contact law
/// (normal_force_magnitude, tangential_force), springs keyed by (body, body, sphere, sphere) and
/// carried between calls as compute_forces carries them.
Reference brute_force(const SystemState& s, const ContactParameters& p, double dt,
                      std::map<std::tuple<int, int, int, int>, Vec3>& springs) {
  const std::size_t n = s.bodies.size();
  Reference r{std::vector<Vec3>(n, Vec3::Zero()), std::vector<Vec3>(n, Vec3::Zero())};
  std::map<std::tuple<int, int, int, int>, Vec3> next;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Shape& si = s.shapes[s.bodies.shape[i]];
      const Shape& sj = s.shapes[s.bodies.shape[j]];
      const Quat& qi = s.bodies.orientation[i];
      const Quat& qj = s.bodies.orientation[j];
      const Vec3 wi = angular_velocity_of(si, qi, s.bodies.angular_momentum[i]);
      const Vec3 wj = angular_velocity_of(sj, qj, s.bodies.angular_momentum[j]);
      const double m_eff = effective_mass(si.mass(), sj.mass());
      for (std::size_t a = 0; a < si.spheres.size(); ++a)
        for (std::size_t b = 0; b < sj.spheres.size(); ++b) {
          const Vec3 oa = qi * si.spheres[a].centre, ob = qj * sj.spheres[b].centre;
          const Vec3 d = s.bodies.position[i] - s.bodies.position[j] + oa - ob;
          const double ra = si.spheres[a].radius, rb = sj.spheres[b].radius;
          const double overlap = ra + rb - d.norm();
          if (overlap <= 0.0) continue;
          const Vec3 nrm = d.normalized();
          Vec3 li, lj;
          if (p.lever_arm == LeverArm::contact_point) {
            li = oa - (ra - 0.5 * overlap) * nrm;
            lj = li + (s.bodies.position[i] - s.bodies.position[j]);
          } else {
            li = oa - ra * nrm;
            lj = ob + rb * nrm;
          }
          const Vec3 v = s.bodies.velocity[i] + wi.cross(li) - s.bodies.velocity[j] - wj.cross(lj);
          const double vn = v.dot(nrm);
          const double fn = normal_force_magnitude(p, overlap, m_eff, vn);
          const auto key = std::make_tuple(int(i), int(j), int(a), int(b));
          const Vec3 old = springs.count(key) ? springs[key] : Vec3::Zero();
          const TangentialResult t = tangential_force(p, old, v - vn * nrm, nrm, m_eff, fn, dt);
          next[key] = t.spring;
          const Vec3 f = fn * nrm + t.force;
          r.force[i] += f;
          r.force[j] -= f;
          r.torque[i] += li.cross(f);
          r.torque[j] -= lj.cross(f);
        }
    }
  springs = next;
  return r;
}

}  // namespace

TEST(ContactLaw, TheForcePassAgreesWithTheScalarLawOnManyContacts) {
  // 23 isolated pairs of trimers (a count that leaves a short last block of lanes), random
  // orientations, velocities and spins, centres 0.9-1.3 apart: one to several sphere contacts
  // per pair. Three evaluations at the same positions (springs grow, then continue), at
  // mu = 0.5 (mostly sticking) and mu = 0.02 (mostly sliding, springs reset), both lever arms.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const LeverArm lever : {LeverArm::contact_point, LeverArm::sphere_radius})
    for (const double mu : {0.5, 0.02}) {
      SystemState s = scenes::open_state({trimer()});
      for (int k = 0; k < 23; ++k) {
        const Vec3 base(6.0 * (k % 5) - 12.0, 6.0 * ((k / 5) % 5) - 12.0, 0.0);
        Vec3 dir(u(rng), u(rng), u(rng));
        dir.normalize();
        const double gap = 0.9 + 0.2 * (u(rng) + 1.0);
        for (int m = 0; m < 2; ++m) {
          const Quat q = Quat(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
          s.bodies.add(2 * k + m, 0, base + m * gap * dir, q, Vec3(u(rng), u(rng), u(rng)),
                       0.3 * Vec3(u(rng), u(rng), u(rng)));
        }
      }
      ContactParameters p;
      p.mu = mu;
      p.lever_arm = lever;
      ForcePass pass(s);
      std::map<std::tuple<int, int, int, int>, Vec3> springs;
      for (int evaluation = 0; evaluation < 3; ++evaluation) {
        const ContactTotals t = pass.evaluate(s, p, 1e-3, evaluation);
        const Reference ref = brute_force(s, p, 1e-3, springs);
        EXPECT_EQ(t.sphere_contacts, static_cast<std::int64_t>(springs.size()));
        EXPECT_GT(springs.size(), 23u);
        double scale = 0.0;
        for (const Vec3& f : ref.force) scale = std::max(scale, f.norm());
        for (std::size_t b = 0; b < s.bodies.size(); ++b) {
          EXPECT_LT((s.bodies.force[b] - ref.force[b]).norm(), 1e-12 * scale) << "body " << b << " mu " << mu;
          EXPECT_LT((s.bodies.torque[b] - ref.torque[b]).norm(), 1e-12 * scale) << "body " << b << " mu " << mu;
        }
      }
    }
}
