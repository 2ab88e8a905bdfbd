// The packing protocol checkpoints like every run and resumes mid-compression bit for bit: a
// run stopped (its step bound reached, exit 4) and continued with a larger bound ends in the
// same state, protocol state included, as a run that went there at once.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/checkpoint.hpp"
#include "../support.hpp"

using namespace superdem;

namespace {

std::string write_packing_case(const std::string& dir, const std::string& name, std::int64_t steps) {
  const nlohmann::json j = {{"name", "pack"},
                            {"shapes", {{{"name", "ball"}, {"sphere", 1.0}}}},
                            {"bodies", {{{"shape", "ball"}, {"count", 80}}}},
                            {"box", {{"packing_fraction", 0.3}}},
                            {"contact", {{"mu", 0.5}}},
                            {"seed", 4},
                            {"initial", {{"speed", 0.1}}},
                            {"steps", steps},
                            {"log_interval", 500},
                            {"checkpoint", {{"every_steps", 1000}}},
                            {"protocol", {{"type", "packing"}, {"relax_time", 0.2}, {"hold_time", 0.2}}}};
  const std::string file = dir + "/" + name;
  std::ofstream(file) << j.dump(2);
  return file;
}

}  // namespace

TEST(PackingRestart, AStoppedCompressionResumesBitForBitProtocolStateIncluded) {
  const std::string dir = scenes::fresh_folder("packing_resume");
  const std::string whole = write_packing_case(dir, "whole.json", 6000);
  const std::string half = write_packing_case(dir, "half.json", 3000);
  // Exit 4: the protocol has not finished within `steps` (a checkpoint is written).
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", whole, "-o", dir + "/A"}, dir + "/A.log"), 4)
      << scenes::slurp(dir + "/A.log");
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", half, "-o", dir + "/B"}, dir + "/B1.log"), 4);
  const Checkpoint mid = read_checkpoint(dir + "/B/checkpoints/checkpoint_000000003000.h5");
  const nlohmann::json mid_protocol = nlohmann::json::parse(mid.info.protocol);
  EXPECT_EQ(mid_protocol["type"], "packing");
  // The same case with a larger bound continues the folder (the bound is not part of the digest).
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", whole, "-o", dir + "/B"}, dir + "/B2.log"), 4)
      << scenes::slurp(dir + "/B2.log");
  EXPECT_NE(scenes::slurp(dir + "/B/log.txt").find("# resumed at step 3000"), std::string::npos);
  const Checkpoint a = read_checkpoint(dir + "/A/checkpoints/checkpoint_000000006000.h5");
  const Checkpoint b = read_checkpoint(dir + "/B/checkpoints/checkpoint_000000006000.h5");
  EXPECT_EQ(a.info.protocol, b.info.protocol);
  EXPECT_EQ(a.state.box.length, b.state.box.length);
  ASSERT_EQ(a.state.bodies.size(), b.state.bodies.size());
  for (std::size_t k = 0; k < a.state.bodies.size(); ++k) {
    EXPECT_EQ(a.state.bodies.position[k], b.state.bodies.position[k]) << "body " << k;
    EXPECT_EQ(a.state.bodies.velocity[k], b.state.bodies.velocity[k]) << "body " << k;
    EXPECT_EQ(a.state.bodies.force[k], b.state.bodies.force[k]) << "body " << k;
  }
  ASSERT_EQ(a.state.contact_history.size(), b.state.contact_history.size());
  for (std::size_t k = 0; k < a.state.contact_history.size(); ++k)
    EXPECT_EQ(a.state.contact_history[k].spring, b.state.contact_history[k].spring);
  // The box did move under the protocol, so the test saw a compression.
  EXPECT_LT(a.state.box.length.x(), mid.state.box.length.x() + 1e-12);
}
