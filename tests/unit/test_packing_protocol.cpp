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
