// The packing protocol's bookkeeping: its settings are validated like every input, and its
// state survives a checkpoint (JSON round trip) exactly.
#include <gtest/gtest.h>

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
