// The runtime guard (src/dynamics/guard.hpp) on real simulations: each violation provoked the way
// it happens in practice (a NaN in a velocity; a time step 20x too large in a dense undamped
// packing; the non-symplectic explicit_euler rotation of a free asymmetric rotor), its message
// checked for step, body, what was seen and the safe dt (against the contact time of
// contact_law.hpp, computed here independently), and last_good() checked bit for bit against a
// rerun to the last passing check. Sound runs of the same scenes must pass every check.
#include <gtest/gtest.h>

#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "contact/contact_law.hpp"
#include "dynamics/guard.hpp"
#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "../support.hpp"

using namespace superdem;

namespace {

const std::string anchors = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps";

/// 64 s = 3 anchor clumps as a dense frictional gas (phi 0.2), dt = t_c/50 of the lightest pair.
CaseConfig frictional_gas() {
  const nlohmann::json j = {
      {"shapes", {{{"name", "s3"}, {"file", anchors + "/clumps/superball_s3.txt"}, {"mass", "file"}}}},
      {"bodies", {{{"shape", "s3"}, {"count", 64}}}},
      {"box", {{"packing_fraction", 0.2}}},
      {"contact", {{"mu", 0.5}}},
      {"steps", 1},
      {"seed", 5},
      {"initial", {{"speed", 1.0}, {"spin", 1.0}}}};
  return read_case(j, ".");
}

/// The anchors' dense packing of 2048 spheres (P a/kn = 4.9e-4), frictionless and undamped.
CaseConfig dense_spheres(double dt_over_tc) {
  const nlohmann::json j = {
      {"shapes", {{{"name", "s2"}, {"file", anchors + "/clumps/superball_s2.txt"}, {"mass", "file"}}}},
      {"start", {{"file", anchors + "/states/bodies_spheres.dense.txt"}, {"shape", "s2"}}},
      {"contact", {{"mu", 0.0}, {"gamma_n", 0.0}, {"gamma_t", 0.0}}},
      {"dt_over_contact_time", dt_over_tc},
      {"steps", 1}};
  return read_case(j, ".");
}

/// Runs until the guard fails or `max_steps` is reached, checking whenever due.
std::optional<GuardViolation> run_guarded(Simulation& sim, RuntimeGuard& guard, std::int64_t max_steps,
                                          int* passed = nullptr) {
  while (sim.state().step < max_steps) {
    sim.step();
    if (!guard.due(sim.state().step)) continue;
    if (auto v = guard.check(sim)) return v;
    if (passed) ++*passed;
  }
  return std::nullopt;
}

/// Bitwise equality of two states (everything a checkpoint holds that the dynamics writes).
void expect_identical(const SystemState& a, const SystemState& b) {
  ASSERT_EQ(a.step, b.step);
  ASSERT_EQ(a.time, b.time);
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t k = 0; k < a.bodies.size(); ++k) {
    ASSERT_EQ(a.bodies.id[k], b.bodies.id[k]);
    ASSERT_EQ(a.bodies.position[k], b.bodies.position[k]) << "slot " << k;
    ASSERT_EQ(a.bodies.image[k], b.bodies.image[k]) << "slot " << k;
    ASSERT_EQ(a.bodies.orientation[k].coeffs(), b.bodies.orientation[k].coeffs()) << "slot " << k;
    ASSERT_EQ(a.bodies.velocity[k], b.bodies.velocity[k]) << "slot " << k;
    ASSERT_EQ(a.bodies.angular_momentum[k], b.bodies.angular_momentum[k]) << "slot " << k;
    ASSERT_EQ(a.bodies.force[k], b.bodies.force[k]) << "slot " << k;
    ASSERT_EQ(a.bodies.torque[k], b.bodies.torque[k]) << "slot " << k;
  }
  ASSERT_EQ(a.contact_history.size(), b.contact_history.size());
  for (std::size_t k = 0; k < a.contact_history.size(); ++k) {
    const ContactSpring &x = a.contact_history[k], &y = b.contact_history[k];
    ASSERT_EQ(std::tie(x.body_i, x.body_j, x.sphere_i, x.sphere_j), std::tie(y.body_i, y.body_j, y.sphere_i, y.sphere_j));
    ASSERT_EQ(x.spring, y.spring);
  }
  ASSERT_EQ(a.forces_current, b.forces_current);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(RuntimeGuard, NaNInAVelocityIsCaughtAndLastGoodIsThePreviousCheckBitForBit) {
  const CaseConfig c = frictional_gas();
  Simulation sim(initial_state(c), c.settings);
  RuntimeGuard guard(sim, {.interval = 100});
  int passed = 0;
  ASSERT_FALSE(run_guarded(sim, guard, 250, &passed));
  EXPECT_EQ(passed, 2);  // steps 100 and 200
  const std::size_t slot = 17;
  const std::int64_t id = sim.state().bodies.id[slot];
  sim.mutable_state().bodies.velocity[slot].y() = std::numeric_limits<double>::quiet_NaN();
  const std::optional<GuardViolation> v = run_guarded(sim, guard, 1000);
  ASSERT_TRUE(v);
  std::printf("%s\n", v->message.c_str());
  EXPECT_EQ(v->kind, GuardCheck::non_finite);
  EXPECT_EQ(v->step, 300);
  EXPECT_EQ(v->body_id, id);
  EXPECT_TRUE(contains(v->message, "step 300")) << v->message;
  EXPECT_TRUE(contains(v->message, "body " + std::to_string(id))) << v->message;
  EXPECT_TRUE(contains(v->message, "non-finite")) << v->message;
  EXPECT_TRUE(contains(v->message, "safe dt")) << v->message;
  // The gas's dt is t_c/50 of the lightest pair, one sphere contact; a pair touching by n sphere
  // pairs is stiffer by n: the safe dt is that over sqrt(n), never above the design dt.
  const double m = sim.state().shapes[0].mass();
  const double design = 0.02 * contact_time(c.settings.contact, 0.5 * m);
  EXPECT_NEAR(c.settings.dt, design, 1e-12 * design);
  EXPECT_LE(v->safe_dt, design * (1 + 1e-12));
  EXPECT_GE(v->safe_dt, design / std::sqrt(20.0));
  // The last good state is the check at step 200, bit for bit a rerun's.
  EXPECT_EQ(v->last_good_step, 200);
  Simulation rerun(initial_state(c), c.settings);
  rerun.run(200);
  expect_identical(guard.last_good(), rerun.snapshot());
  // ... and it continues as the uninterrupted run would (it is a checkpoint).
  Simulation resumed(guard.last_good(), c.settings);
  resumed.run(20);
  rerun.run(20);
  expect_identical(resumed.snapshot(), rerun.snapshot());
}

TEST(RuntimeGuard, SoundRunsPassEveryCheck) {
  // The frictional gas at its design dt, and the dense undamped packing at t_c/50.
  {
    const CaseConfig c = frictional_gas();
    Simulation sim(initial_state(c), c.settings);
    RuntimeGuard guard(sim, {.interval = 100});
    int passed = 0;
    EXPECT_FALSE(run_guarded(sim, guard, 3000, &passed));
    EXPECT_EQ(passed, 30);
  }
  {
    const CaseConfig c = dense_spheres(0.02);
    Simulation sim(initial_state(c), c.settings);
    RuntimeGuard guard(sim, {.interval = 100});
    int passed = 0;
    EXPECT_FALSE(run_guarded(sim, guard, 1000, &passed));
    EXPECT_EQ(passed, 10);
  }
}

TEST(RuntimeGuard, TimeStepTwentyTimesTooLargeBlowsUpAPackingAndTheGuardGivesTheSafeDt) {
  // dt = 20 t_c/50 = 0.4 t_c: with six neighbours a sphere's fastest mode has omega dt > 2 and
  // velocity Verlet is unstable; the packing blows up from its residual motion. Elastic energy
  // grows as the overlap squared, so with no energy put in the energy check fires first.
  const CaseConfig c = dense_spheres(0.4);
  const double m = initial_state(c).shapes[0].mass();
  // Safe dt: t_c/50 of a pair of these spheres (two spheres touch by one sphere pair), which is
  // t_c/50 of the case's lightest pair, i.e. dt / 20.
  const double design = 0.02 * contact_time(ContactParameters{.gamma_n = 0.0}, 0.5 * m);
  {
    Simulation sim(initial_state(c), c.settings);
    RuntimeGuard guard(sim, {.interval = 10});
    const std::optional<GuardViolation> v = run_guarded(sim, guard, 5000);
    ASSERT_TRUE(v);
    std::printf("%s\n", v->message.c_str());
    EXPECT_EQ(v->kind, GuardCheck::energy_growth);
    EXPECT_TRUE(contains(v->message, fmt::format("step {}", v->step))) << v->message;
    EXPECT_TRUE(contains(v->message, fmt::format("body {}", v->body_id))) << v->message;
    EXPECT_NEAR(v->safe_dt, design, 1e-9 * design) << v->safe_dt_basis;
    EXPECT_NEAR(v->dt / v->safe_dt, 20.0, 1e-9);
    EXPECT_EQ(v->last_good_step, v->step - 10);
  }
  // Sheared (the anchors' homogeneous shear, rate 0.1): energy is put in, so the caller lets it
  // grow and the overlap check is what stops the blow-up. With the default 0.02 skin the
  // engine's own list check throws first (a touching pair lost in a rebuild, within 70 steps);
  // with a 0.5 skin the list holds and the blown-up gas reaches 10% overlaps near step 250.
  SystemState start = initial_state(c);
  SimulationSettings loose = c.settings;
  loose.skin = 0.5;
  const double rate = 0.1, y_mid = start.box.lo.y() + 0.5 * start.box.length.y();
  start.box.tilt_xy_rate = rate * start.box.length.y();
  for (std::size_t b = 0; b < start.bodies.size(); ++b) start.bodies.velocity[b].x() += rate * (start.bodies.position[b].y() - y_mid);
  Simulation sim(start, loose);
  ASSERT_TRUE(RuntimeGuard::puts_energy_in(sim));
  RuntimeGuard guard(sim, {.interval = 10, .energy_may_grow = true});
  const std::optional<GuardViolation> v = run_guarded(sim, guard, 5000);
  ASSERT_TRUE(v);
  std::printf("%s\n", v->message.c_str());
  EXPECT_EQ(v->kind, GuardCheck::overlap);
  EXPECT_GE(v->body_id, 0);
  EXPECT_GE(v->other_body_id, 0);
  EXPECT_TRUE(contains(v->message, fmt::format("step {}", v->step))) << v->message;
  EXPECT_TRUE(contains(v->message, fmt::format("body {}", v->body_id))) << v->message;
  EXPECT_TRUE(contains(v->message, fmt::format("body {}", v->other_body_id))) << v->message;
  EXPECT_TRUE(contains(v->message, "overlaps")) << v->message;
  // The deepest overlap really is beyond 10% of the radius (measured from the contact records).
  double deepest = 0.0;
  for (const ContactRecord& r : sim.contacts()) deepest = std::max(deepest, r.overlap);
  EXPECT_GT(deepest, 0.1 * sim.state().shapes[0].max_radius);
  EXPECT_NEAR(v->safe_dt, design, 1e-9 * design) << v->safe_dt_basis;
  EXPECT_EQ(v->last_good_step, v->step - 10);
}

TEST(RuntimeGuard, ExplicitEulerRotationOfAFreeRotorIsCaughtByEnergyGrowth) {
  // Principal moments 1, 2, 3, spin mostly about the intermediate axis (as the free-rotor test
  // of test_conservation.cpp). No contact, no torque: the energy is exactly conserved by the
  // physics, and by no_squish to 1e-8; explicit_euler's first-order rotation error drifts it.
  const Mat3 inertia = Vec3(1.0, 2.0, 3.0).asDiagonal();
  SystemState s = scenes::open_state({make_shape("rotor", {{Vec3::Zero(), 0.5}}, 1.0, Vec3::Zero(), inertia, "t")});
  const Quat q0 = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  s.bodies.add(7, 0, Vec3::Zero(), q0, Vec3::Zero(), q0 * Vec3(0.3, 2.0, 0.3).cwiseProduct(Vec3(1, 2, 3)));
  SimulationSettings settings;
  settings.dt = 1e-2;
  settings.rotation = RotationScheme::no_squish;
  {
    Simulation sim(s, settings);
    RuntimeGuard guard(sim, {.interval = 100});
    EXPECT_FALSE(run_guarded(sim, guard, 20000));
  }
  settings.rotation = RotationScheme::explicit_euler;
  Simulation sim(s, settings);
  RuntimeGuard guard(sim, {.interval = 100});
  const std::optional<GuardViolation> v = run_guarded(sim, guard, 20000);
  ASSERT_TRUE(v);
  std::printf("%s\n", v->message.c_str());
  EXPECT_EQ(v->kind, GuardCheck::energy_growth);
  EXPECT_EQ(v->body_id, 7);
  EXPECT_TRUE(contains(v->message, fmt::format("step {}", v->step))) << v->message;
  EXPECT_TRUE(contains(v->message, "body 7")) << v->message;
  EXPECT_TRUE(contains(v->message, "energy")) << v->message;
  // Nothing touches: the safe dt is the rotation limit, 0.01 rad per step at the body's |omega|.
  const Bodies& b = sim.state().bodies;
  const Vec3 omega = b.orientation[0] * (b.orientation[0].conjugate() * b.angular_momentum[0]).cwiseQuotient(Vec3(1, 2, 3));
  EXPECT_NEAR(v->safe_dt, 0.01 / omega.norm(), 1e-9 / omega.norm()) << v->safe_dt_basis;
  EXPECT_TRUE(contains(v->safe_dt_basis, "rad per step")) << v->safe_dt_basis;
  // The energy really grew by more than 10% (measured here, not by the guard).
  const double e0 = 0.5 * (Vec3(0.3, 2.0, 0.3).cwiseProduct(Vec3(0.3, 2.0, 0.3)).cwiseProduct(Vec3(1, 2, 3))).sum();
  EXPECT_GT(sim.observe().kinetic.total(), 1.1 * e0);
  EXPECT_EQ(guard.last_good().step, v->step - 100);
}

TEST(RuntimeGuard, EnergyMayGrowWhenTheCallerSaysSo) {
  // A rotor spun up by hand between checks (energy put in on purpose): with energy_may_grow the
  // guard follows it, without it the guard stops the run.
  const Mat3 inertia = Vec3(1.0, 2.0, 3.0).asDiagonal();
  SystemState s = scenes::open_state({make_shape("rotor", {{Vec3::Zero(), 0.5}}, 1.0, Vec3::Zero(), inertia, "t")});
  s.bodies.add(3, 0, Vec3::Zero(), Quat::Identity(), Vec3::Zero(), Vec3(0.0, 0.0, 3.0));
  SimulationSettings settings;
  settings.dt = 1e-3;
  for (bool may_grow : {true, false}) {
    Simulation sim(s, settings);
    RuntimeGuard guard(sim, {.interval = 10, .energy_may_grow = may_grow});
    EXPECT_FALSE(RuntimeGuard::puts_energy_in(sim));
    sim.run(10);
    sim.mutable_state().bodies.angular_momentum[0] *= 1.2;  // energy x 1.44
    EXPECT_EQ(guard.check(sim).has_value(), !may_grow);
    if (!may_grow) continue;
    // The caller then says energy may no longer grow: the next check takes the reference (the
    // spin-up before it is not growth), and energy put in after that stops the run.
    guard.mutable_settings().energy_may_grow = false;
    sim.run(10);
    EXPECT_FALSE(guard.check(sim));
    sim.run(10);
    sim.mutable_state().bodies.angular_momentum[0] *= 1.2;
    const std::optional<GuardViolation> v = guard.check(sim);
    ASSERT_TRUE(v);
    EXPECT_EQ(v->kind, GuardCheck::energy_growth);
    EXPECT_TRUE(contains(v->message, "(step 20)")) << v->message;  // the reference's step
  }
  settings.gravity = Vec3(0, 0, -1);
  EXPECT_TRUE(RuntimeGuard::puts_energy_in(Simulation(s, settings)));
}
