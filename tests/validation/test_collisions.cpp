// Binary collisions against the analytic restitution coefficient (PHYSICS.md §3), and the
// slip-to-roll transition of a sphere on a frictional wall.
#include <gtest/gtest.h>

#include <numbers>

#include "contact/contact_law.hpp"
#include "dynamics/simulation.hpp"
#include "../support.hpp"

using namespace superdem;

namespace {

double default_dt(const ContactParameters& p, double m_eff) { return contact_time(p, m_eff) / 50.0; }

/// Runs until the pair has separated again; returns the outgoing relative normal speed.
double run_until_apart(Simulation& sim, int max_steps, auto&& normal_speed) {
  bool touched = false;
  for (int k = 0; k < max_steps; ++k) {
    sim.step();
    const bool touching = sim.observe().sphere_contacts + sim.observe().wall_contacts > 0;
    if (touching) touched = true;
    if (touched && !touching) return normal_speed();
  }
  ADD_FAILURE() << "no separation within " << max_steps << " steps";
  return 0.0;
}

}  // namespace

TEST(Restitution, HeadOnPairOfUnitSpheresGivesThePapersE) {
  const Shape ball = make_sphere_shape("ball", 1.0);
  const double m = ball.mass();
  ContactParameters p;
  const double analytic = restitution_coefficient(p, m / 2);
  for (double speed : {0.1, 1.0}) {
    SystemState s = scenes::open_state({ball});
    s.bodies.add(1, 0, Vec3(-1.01, 0, 0), Quat::Identity(), Vec3(0.5 * speed, 0, 0), Vec3::Zero());
    s.bodies.add(2, 0, Vec3(1.01, 0, 0), Quat::Identity(), Vec3(-0.5 * speed, 0, 0), Vec3::Zero());
    SimulationSettings settings;
    settings.contact = p;
    settings.dt = default_dt(p, m / 2);
    Simulation sim(s, settings);
    const Bodies& b = sim.state().bodies;
    const double out = run_until_apart(sim, 100000, [&] { return b.velocity[1].x() - b.velocity[0].x(); });
    const double e = out / speed;
    EXPECT_NEAR(analytic, 0.843212, 1e-6);
    EXPECT_NEAR(e / analytic, 1.0, 2e-3) << "speed " << speed << ": e = " << e;
    RecordProperty("e_pair", std::to_string(e));
    std::printf("pair restitution at dt = t_c/50, speed %g: e = %.6f (analytic %.6f, rel. error %.2e)\n", speed, e,
                analytic, e / analytic - 1);
  }
}

TEST(Restitution, SphereOnFlatWallUsesTheBodyMass) {
  const Shape ball = make_sphere_shape("ball", 1.0);
  ContactParameters p;
  const double analytic = restitution_coefficient(p, ball.mass());
  EXPECT_NEAR(analytic, 0.785424, 1e-6);
  SystemState s = scenes::open_state({ball});
  s.walls.push_back({Vec3::UnitX(), Vec3(-2, 0, 0), Vec3::Zero()});
  s.bodies.add(1, 0, Vec3(-0.99 + 0.0, 0, 0), Quat::Identity(), Vec3(-1.0, 0, 0), Vec3::Zero());
  SimulationSettings settings;
  settings.contact = p;
  settings.dt = default_dt(p, ball.mass());
  Simulation sim(s, settings);
  const double out = run_until_apart(sim, 100000, [&] { return sim.state().bodies.velocity[0].x(); });
  EXPECT_NEAR(out / analytic, 1.0, 2e-3) << "e = " << out;
  std::printf("wall restitution at dt = t_c/50: e = %.6f (analytic %.6f, rel. error %.2e)\n", out, analytic,
              out / analytic - 1);
}

TEST(Rolling, SlidingSphereEndsRollingAtFiveSevenths) {
  // Gravity holds a unit sphere on a wall; it starts sliding without spin. Friction conserves
  // the angular momentum about the contact point, so it rolls at v0 (1 + 0)/(1 + 2/5) = 5/7 v0.
  const Shape ball = make_sphere_shape("ball", 1.0);
  ContactParameters p;
  p.mu = 0.3;
  const double g = 1.0;
  const double settled = ball.mass() * g / p.kn;
  SystemState s = scenes::open_state({ball});
  s.walls.push_back({Vec3::UnitX(), Vec3::Zero(), Vec3::Zero()});
  const double v0 = 1.0;
  s.bodies.add(1, 0, Vec3(1.0 - settled, 0, 0), Quat::Identity(), Vec3(0, v0, 0), Vec3::Zero());
  SimulationSettings settings;
  settings.contact = p;
  settings.gravity = Vec3(-g, 0, 0);
  settings.dt = default_dt(p, ball.mass());
  Simulation sim(s, settings);
  // Sliding lasts 2 v0 / (7 mu g) = 0.95; run 3 time units.
  sim.run(static_cast<int>(3.0 / settings.dt));
  const Bodies& b = sim.state().bodies;
  const Vec3 omega = b.angular_momentum[0] / ball.inertia().x();
  const Vec3 slip = b.velocity[0] + omega.cross(Vec3(-1.0, 0, 0));
  EXPECT_NEAR(b.velocity[0].y() / v0, 5.0 / 7.0, 1e-3);
  EXPECT_LT(slip.norm(), 1e-3 * v0);
  std::printf("rolling: v/v0 = %.6f (5/7 = %.6f), slip speed %.2e\n", b.velocity[0].y() / v0, 5.0 / 7.0, slip.norm());
}
