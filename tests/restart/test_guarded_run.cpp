// The runtime guard inside `superdem run` (issue 10): a run whose time step is twenty times too
// large stops at once with exit 5 and one line naming the step, the body, what was seen and the
// safe dt, after writing a checkpoint of the last good state, which is bit for bit the state an
// unguarded run of the same case has at that step.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "io/checkpoint.hpp"
#include "../support.hpp"

using namespace superdem;

namespace {

const std::string anchors = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps";

/// The anchors' dense frictionless sphere packing without damping, dt = dt_over_tc t_c.
nlohmann::json dense_spheres(double dt_over_tc, std::int64_t steps) {
  return {{"name", "blowup"},
          {"shapes", {{{"name", "s2"}, {"file", anchors + "/clumps/superball_s2.txt"}, {"mass", "file"}}}},
          {"start", {{"file", anchors + "/states/bodies_spheres.dense.txt"}, {"shape", "s2"}}},
          {"contact", {{"mu", 0.0}, {"gamma_n", 0.0}, {"gamma_t", 0.0}}},
          {"dt_over_contact_time", dt_over_tc},
          {"steps", steps},
          {"log_interval", 10},
          {"guard", {{"every_steps", 2}}}};
}

std::string write_case(const std::string& dir, const std::string& name, const nlohmann::json& j) {
  const std::string file = dir + "/" + name;
  std::ofstream(file) << j.dump(2);
  return file;
}

}  // namespace

TEST(GuardedRun, ATimeStepTwentyTimesTooLargeStopsTheRunWithTheLastGoodStateCheckpointed) {
  const std::string dir = scenes::fresh_folder("guarded_run");
  const std::string file = write_case(dir, "case.json", dense_spheres(0.4, 5000));
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", file, "-o", dir + "/run"}, dir + "/run.out"), 5)
      << scenes::slurp(dir + "/run.out");
  const std::string out = scenes::slurp(dir + "/run.out");
  // The one line on stderr (also in the log): step, body, what was seen, dt and the safe dt.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("superdem run: (.*step (\\d+).*body \\d+.*)\n"))) << out;
  const std::string line = m[1];
  const std::int64_t step = std::stoll(m[2]);
  EXPECT_NE(line.find("safe"), std::string::npos) << line;
  EXPECT_NE(line.find("dt"), std::string::npos) << line;
  EXPECT_LT(step, 5000);
  const std::string log = scenes::slurp(dir + "/run/log.txt");
  ASSERT_TRUE(std::regex_search(log, m, std::regex("# the last good state \\(step (\\d+)\\) is in checkpoint (\\S+)\n"))) << log;
  const std::int64_t good = std::stoll(m[1]);
  EXPECT_EQ(good, step - 2);  // the previous check
  EXPECT_GT(good, 0);
  const Checkpoint last_good = read_checkpoint(m[2]);
  EXPECT_EQ(last_good.state.step, good);
  EXPECT_EQ(nlohmann::json::parse(scenes::slurp(dir + "/run/progress.json"))["phase"], "unsound");
  EXPECT_FALSE(std::filesystem::exists(dir + "/run/result.json"));

  // The same case, unguarded, to the last good step: the same bits.
  nlohmann::json plain = dense_spheres(0.4, good);
  plain["guard"] = {{"enabled", false}};
  const std::string plain_file = write_case(dir, "plain.json", plain);
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", plain_file, "-o", dir + "/plain"}, dir + "/plain.out"), 0)
      << scenes::slurp(dir + "/plain.out");
  const std::string final_checkpoint =
      dir + "/plain/checkpoints/" +
      nlohmann::json::parse(scenes::slurp(dir + "/plain/result.json"))["final_checkpoint"].get<std::string>();
  const Checkpoint reference = read_checkpoint(final_checkpoint);
  ASSERT_EQ(reference.state.bodies.size(), last_good.state.bodies.size());
  for (std::size_t k = 0; k < reference.state.bodies.size(); ++k) {
    EXPECT_EQ(reference.state.bodies.position[k], last_good.state.bodies.position[k]) << "body " << k;
    EXPECT_EQ(reference.state.bodies.velocity[k], last_good.state.bodies.velocity[k]) << "body " << k;
  }
  // The guard is monitoring, not physics: the checkpoint resumes under the same case digest.
  EXPECT_EQ(reference.info.case_digest, last_good.info.case_digest);
}

TEST(GuardedRun, ASoundRunIsNotStoppedAndGivesTheUnguardedResult) {
  const std::string dir = scenes::fresh_folder("guarded_sound");
  const std::string guarded = write_case(dir, "guarded.json", dense_spheres(0.02, 400));
  nlohmann::json j = dense_spheres(0.02, 400);
  j["guard"] = {{"enabled", false}};
  const std::string plain = write_case(dir, "plain.json", j);
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", guarded, "-o", dir + "/g"}, dir + "/g.out"), 0)
      << scenes::slurp(dir + "/g.out");
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", plain, "-o", dir + "/p"}, dir + "/p.out"), 0);
  EXPECT_NE(scenes::slurp(dir + "/g/log.txt").find("# runtime guard every 2 steps"), std::string::npos);
  const nlohmann::json a = nlohmann::json::parse(scenes::slurp(dir + "/g/result.json"));
  const nlohmann::json b = nlohmann::json::parse(scenes::slurp(dir + "/p/result.json"));
  EXPECT_EQ(a["final"], b["final"]);
}
