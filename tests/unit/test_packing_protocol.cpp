// The packing protocol's bookkeeping: its settings are validated like every input, and its
// state survives a checkpoint (JSON round trip) exactly.
#include <gtest/gtest.h>

#include <algorithm>

#include "io/case_config.hpp"
#include "io/error.hpp"
#include "protocols/packing.hpp"

using namespace superdem;

TEST(PackingProtocol, SettingsAreValidatedWithTheirPath) {
  EXPECT_NO_THROW(read_packing_settings({{"type", "packing"}, {"target_pressure", 1e-4}}, "/protocol"));
  try {
    read_packing_settings({{"target_presure", 1e-4}}, "/protocol");
    FAIL() << "an unknown key was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/protocol/target_presure: unknown key"), std::string::npos);
  }
  EXPECT_THROW(read_packing_settings({{"tolerance", -1.0}}, "/protocol"), Error);
}

TEST(PackingProtocol, StateRoundTripsThroughJsonAfterRealProbes) {
  // A small frictionless gas compressed until the protocol has made a few probes at rest.
  const nlohmann::json j = {{"shapes", {{{"name", "ball"}, {"sphere", 1.0}}}},
                            {"bodies", {{{"shape", "ball"}, {"count", 64}}}},
                            {"box", {{"packing_fraction", 0.3}}},
                            {"contact", {{"mu", 0.0}}},
                            {"steps", 1},
                            {"initial", {{"speed", 0.01}}}};
  const CaseConfig c = read_case(j, ".");
  Simulation sim(initial_state(c), c.settings);
  PackingSettings settings;
  settings.relax_time = 0.2;
  PackingProtocol protocol(settings);
  for (int k = 0; k < 4000 && protocol.probes() < 3; ++k) protocol.advance(sim);
  ASSERT_GE(protocol.probes(), 3);
  const nlohmann::json state = protocol.state_json();
  PackingProtocol restored(settings);
  restored.restore(state);
  EXPECT_EQ(restored.state_json(), state);
  EXPECT_EQ(restored.phase_name(), protocol.phase_name());
  EXPECT_THROW(restored.restore({{"phase", "sideways"}}), Error);
}

TEST(PackingProtocol, StressIsotropyIsTheSmallestPrincipalStressOverTheMean) {
  EXPECT_DOUBLE_EQ(stress_isotropy(Mat3(Vec3(1.0, 1.0, 1.0).asDiagonal())), 1.0);
  EXPECT_NEAR(stress_isotropy(Mat3(Vec3(1.2, 0.8, 1.0).asDiagonal())), 0.8, 1e-12);
  // The measured column (s = 6, 229 spheres, seed 7 of the fidelity campaign): sigma_xx 5.886,
  // sigma_yy 3.6e-4, sigma_zz 2.4e-5, rotated so that the axis is not a coordinate axis, plus
  // a small antisymmetric part (friction), which does not count.
  const Mat3 column_axes = Mat3(Vec3(5.886, 3.6e-4, 2.4e-5).asDiagonal());
  const Mat3 r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  Mat3 column = r * column_axes * r.transpose();
  column(0, 1) += 1e-3;
  column(1, 0) -= 1e-3;
  EXPECT_NEAR(stress_isotropy(column), 2.4e-5 / (5.88638 / 3.0), 1e-9);
  EXPECT_DOUBLE_EQ(stress_isotropy(Mat3::Zero()), 0.0);
}

namespace {

CaseConfig two_size_gas() {
  const nlohmann::json j = {{"shapes", {{{"name", "small"}, {"sphere", 1.0}}, {{"name", "large"}, {"sphere", 1.4}}}},
                            {"bodies", {{{"shape", "small"}, {"count", 1400}}, {{"shape", "large"}, {"count", 600}}}},
                            {"box", {{"packing_fraction", 0.1}}},
                            {"contact", {{"mu", 0.0}}},
                            {"steps", 1},
                            {"seed", 11}};
  return read_case(j, ".");
}

}  // namespace

TEST(PackingProtocol, ShakeGivesEachBodyANormalVelocityWithNoNetMomentum) {
  const CaseConfig c = two_size_gas();
  Simulation sim(initial_state(c), c.settings);
  const double speed = 1.5;
  shake_bodies(sim, speed);
  const Bodies& b = sim.local_bodies();
  Vec3 momentum = Vec3::Zero();
  double mass = 0.0, square = 0.0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const double m = sim.shapes()[b.shape[k]].mass();
    momentum += m * b.velocity[k];
    mass += m;
    square += b.velocity[k].squaredNorm();
  }
  EXPECT_LT(momentum.norm() / mass, 1e-12 * speed);
  // 6000 normal components: the sample variance scatters by sqrt(2 / 6000) = 1.8%; 4 sd.
  EXPECT_NEAR(square / (3.0 * b.size()) / (speed * speed), 1.0, 0.073);
  // A second shake draws again from the stream: other velocities.
  const Vec3 first = b.velocity[0];
  shake_bodies(sim, speed);
  EXPECT_NE(sim.local_bodies().velocity[0], first);
}

TEST(PackingProtocol, ShakeDependsOnBodyIdsNotOnTheirOrder) {
  // As on several ranks, where each holds its bodies in its own order: the same stream gives
  // each body id the same velocity (up to the rounding of the mean's sum).
  const CaseConfig c = two_size_gas();
  const SystemState state = initial_state(c);
  SystemState reversed = state;
  Bodies& r = reversed.bodies;
  for (auto* v : {&r.velocity, &r.position, &r.angular_momentum, &r.force, &r.torque}) std::reverse(v->begin(), v->end());
  std::reverse(r.id.begin(), r.id.end());
  std::reverse(r.shape.begin(), r.shape.end());
  std::reverse(r.image.begin(), r.image.end());
  std::reverse(r.orientation.begin(), r.orientation.end());
  Simulation a(state, c.settings), b(reversed, c.settings);
  shake_bodies(a, 1.0);
  shake_bodies(b, 1.0);
  const std::size_t n = state.bodies.size();
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_EQ(a.local_bodies().id[k], b.local_bodies().id[n - 1 - k]);
    EXPECT_LT((a.local_bodies().velocity[k] - b.local_bodies().velocity[n - 1 - k]).norm(), 1e-12);
  }
}
