// Conservation laws: a torque-free asymmetric body (energy, angular momentum, the flip about
// the intermediate axis), an undamped frictionless dense gas of clumps (energy), and a
// frictional dense gas (momentum).
#include <gtest/gtest.h>

#include <random>

#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "../support.hpp"

using namespace superdem;

TEST(FreeRotor, AsymmetricBodyConservesEnergyAndMomentumAndFlips) {
  // Principal moments 1, 2, 3; spin mostly about the intermediate axis with a small
  // perturbation: the intermediate-axis (Dzhanibekov) instability flips it periodically.
  const Mat3 inertia = Vec3(1.0, 2.0, 3.0).asDiagonal();
  SystemState s = scenes::open_state({make_shape("rotor", {{Vec3::Zero(), 0.5}}, 1.0, Vec3::Zero(), inertia, "t")});
  const Quat q0 = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  const Vec3 body_omega(0.3, 2.0, 0.3);
  s.bodies.add(1, 0, Vec3::Zero(), q0, Vec3::Zero(), q0 * body_omega.cwiseProduct(Vec3(1, 2, 3)));
  SimulationSettings settings;
  settings.dt = 1e-4;
  Simulation sim(s, settings);
  const Vec3 L0 = sim.state().bodies.angular_momentum[0];
  const double E0 = sim.observe().kinetic.rotational;
  int flips = 0;
  double last_sign = 1.0, worst_energy = 0.0;
  for (int k = 0; k < 100000; ++k) {
    sim.step();
    const Bodies& b = sim.state().bodies;
    const Vec3 pi = b.orientation[0].conjugate() * b.angular_momentum[0];
    const double sign = pi.y() > 0 ? 1.0 : -1.0;
    if (sign != last_sign) ++flips;
    last_sign = sign;
    if (k % 100 == 0) worst_energy = std::max(worst_energy, std::abs(sim.observe().kinetic.rotational / E0 - 1));
  }
  const Vec3 L1 = sim.state().bodies.angular_momentum[0];
  EXPECT_LT((L1 - L0).norm() / L0.norm(), 1e-14);
  EXPECT_LT(worst_energy, 1e-8);
  EXPECT_GE(flips, 2);  // it turned over (and back) within t = 10
  std::printf("free rotor: %d flips in 1e5 steps, max |dE/E| = %.2e, |dL|/L = %.2e\n", flips, worst_energy,
              (L1 - L0).norm() / L0.norm());
}

namespace {

SystemState dense_gas(double mu, double gamma_n, int n, double phi, unsigned seed, SimulationSettings& settings) {
  nlohmann::json j = {
      {"shapes", {{{"name", "s3"}, {"file", std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps/clumps/superball_s3.txt"}, {"mass", "file"}}}},
      {"bodies", {{{"shape", "s3"}, {"count", n}}}},
      {"box", {{"packing_fraction", phi}}},
      {"contact", {{"mu", mu}, {"gamma_n", gamma_n}}},
      {"steps", 1},
      {"seed", seed},
      {"initial", {{"speed", 1.0}, {"spin", 1.0}}}};
  const CaseConfig c = read_case(j, ".");
  settings = c.settings;
  return initial_state(c);
}

}  // namespace

TEST(EnergyConservation, UndampedFrictionlessDenseGasOfClumps) {
  SimulationSettings settings;
  SystemState s = dense_gas(0.0, 0.0, 64, 0.2, 4, settings);
  settings.dt = 1e-4;
  Simulation sim(s, settings);
  auto energy = [&] {
    const Observation o = sim.observe();
    return o.kinetic.total() + o.elastic_energy;
  };
  const double E0 = energy();
  double worst = 0.0;
  std::int64_t contacts = 0;
  for (int block = 0; block < 1000; ++block) {
    sim.run(100);
    worst = std::max(worst, std::abs(energy() / E0 - 1));
    contacts += sim.observe().sphere_contacts;
  }
  const double drift = energy() / E0 - 1;
  EXPECT_GT(contacts, 100);  // a real dense gas, with collisions all along
  EXPECT_LT(std::abs(drift), 1e-4);
  EXPECT_LT(worst, 1e-3);
  std::printf("undamped frictionless gas (64 s3 clumps, phi 0.2, dt 1e-4): drift over 1e5 steps %.2e, max |dE/E| %.2e\n",
              drift, worst);
}

TEST(MomentumConservation, FrictionalDenseGasConservesMomentumToRounding) {
  SimulationSettings settings;
  SystemState s = dense_gas(0.5, 33.5, 64, 0.2, 9, settings);
  settings.dt = 1e-4;
  Simulation sim(s, settings);
  double scale = 0.0;
  for (std::size_t b = 0; b < sim.state().bodies.size(); ++b)
    scale += sim.state().shapes[0].mass() * sim.state().bodies.velocity[b].norm();
  const Vec3 p0 = sim.observe().momentum;
  std::int64_t contacts = 0;
  for (int block = 0; block < 200; ++block) {
    sim.run(100);
    contacts += sim.observe().sphere_contacts;
  }
  const Vec3 p1 = sim.observe().momentum;
  EXPECT_GT(contacts, 50);
  EXPECT_LT((p1 - p0).norm(), 1e-12 * scale);
  std::printf("frictional gas: |dP| = %.2e (sum m|v| = %.3g)\n", (p1 - p0).norm(), scale);
}
