// The hooks protocols drive the simulation with: viscous drag and affine box deformation.
#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/simulation.hpp"
#include "../support.hpp"
#include "io/error.hpp"

using namespace superdem;

TEST(SimulationHooks, DragDecaysVelocityAndSpinExponentially) {
  // A free body under F = -m v / t and T = -L / t: v(t) = v0 exp(-t / t_drag), likewise L.
  SystemState s = scenes::open_state({make_sphere_shape("ball", 1.0)});
  s.bodies.add(1, 0, Vec3::Zero(), Quat::Identity(), Vec3(1.0, 0, 0), Vec3(0, 0, 2.0));
  SimulationSettings settings;
  settings.dt = 1e-4;
  settings.drag_time = 0.5;
  Simulation sim(s, settings);
  sim.run(10000);  // t = 1
  // The drag is evaluated with the half-step velocities, explicitly: first order in dt/t_drag
  // (2e-4 here), so the relative error after t = 2 t_drag is a few 1e-4.
  const double expected = std::exp(-1.0 / 0.5);
  EXPECT_NEAR(sim.state().bodies.velocity[0].x() / expected, 1.0, 5e-4);
  EXPECT_NEAR(sim.state().bodies.angular_momentum[0].z() / (2.0 * expected), 1.0, 5e-4);
  // x(t) = v0 t_drag (1 - exp(-t / t_drag))
  EXPECT_NEAR(sim.state().bodies.position[0].x() / (0.5 * (1.0 - expected)), 1.0, 5e-4);
}

TEST(SimulationHooks, ScaleBoxMovesCentresAffinelyAboutTheBoxCentre) {
  SystemState s;
  s.shapes = {make_sphere_shape("ball", 0.5)};
  s.box.lo = Vec3(0, 0, 0);
  s.box.length = Vec3(10, 10, 10);
  s.bodies.add(1, 0, Vec3(1, 2, 3), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  s.bodies.add(2, 0, Vec3(9, 5, 5), Quat::Identity(), Vec3::Zero(), Vec3::Zero());
  SimulationSettings settings;
  Simulation sim(s, settings);
  sim.scale_box(Vec3(0.9, 0.8, 1.0));
  const Box& box = sim.state().box;
  EXPECT_NEAR(box.length.x(), 9.0, 1e-14);
  EXPECT_NEAR(box.lo.x(), 0.5, 1e-14);
  EXPECT_NEAR(box.lo.y(), 1.0, 1e-14);
  const Vec3& x = sim.state().bodies.position[0];
  EXPECT_NEAR(x.x(), 5 + (1 - 5) * 0.9, 1e-14);
  EXPECT_NEAR(x.y(), 5 + (2 - 5) * 0.8, 1e-14);
  EXPECT_NEAR(x.z(), 3.0, 1e-14);
  // Compressing below twice the contact reach is refused with the reason.
  EXPECT_THROW(sim.scale_box(Vec3::Constant(0.1)), Error);
}
