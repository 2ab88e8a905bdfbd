// `superdem run` under mpirun: the distributed engine behind the same command, files, protocols
// and restarts. On two ranks the packing protocol follows the serial trajectory bit for bit
// (the engine's forces and integration are decomposition-independent, docs/parallel.md), the
// shear protocol (walls, frozen layers, servo) agrees with the serial run to rounding, a
// two-rank run stopped at its step bound or by a signal resumes bit for bit, and the folder
// holds exactly what a serial run writes.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "io/checkpoint.hpp"
#include "../support.hpp"

using namespace superdem;

namespace {

void allow_mpirun_as_root() {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
}

std::vector<std::string> on_ranks(int ranks, std::vector<std::string> args) {
  std::vector<std::string> argv = {SUPERDEM_MPIEXEC, "-n", std::to_string(ranks), "--oversubscribe"};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

std::string write_case(const std::string& dir, const std::string& name, nlohmann::json j) {
  const std::string file = dir + "/" + name;
  std::ofstream(file) << j.dump(2);
  return file;
}

nlohmann::json packing_case(std::int64_t steps) {
  return {{"name", "pack"},
          {"shapes", {{{"name", "ball"}, {"sphere", 1.0}}}},
          {"bodies", {{{"shape", "ball"}, {"count", 120}}}},
          {"box", {{"packing_fraction", 0.3}}},
          {"contact", {{"mu", 0.5}}},
          {"seed", 4},
          {"initial", {{"speed", 0.1}}},
          {"steps", steps},
          {"log_interval", 500},
          {"checkpoint", {{"every_steps", 1000}}},
          {"protocol", {{"type", "packing"}, {"relax_time", 0.2}, {"hold_time", 0.2}}}};
}

void expect_same_bits(const SystemState& a, const SystemState& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.box.length, b.box.length);
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t k = 0; k < a.bodies.size(); ++k) {
    ASSERT_EQ(a.bodies.id[k], b.bodies.id[k]);
    EXPECT_EQ(a.bodies.position[k], b.bodies.position[k]) << "body " << k;
    EXPECT_EQ(a.bodies.velocity[k], b.bodies.velocity[k]) << "body " << k;
    EXPECT_EQ(a.bodies.angular_momentum[k], b.bodies.angular_momentum[k]) << "body " << k;
    EXPECT_EQ(a.bodies.force[k], b.bodies.force[k]) << "body " << k;
  }
  ASSERT_EQ(a.contact_history.size(), b.contact_history.size());
  for (std::size_t k = 0; k < a.contact_history.size(); ++k)
    EXPECT_EQ(a.contact_history[k].spring, b.contact_history[k].spring) << "spring " << k;
}

}  // namespace

TEST(MpiRun, PackingOnTwoRanksIsTheSerialTrajectoryAndResumesBitForBit) {
  allow_mpirun_as_root();
  const std::string dir = scenes::fresh_folder("mpi_run_packing");
  const std::string whole = write_case(dir, "whole.json", packing_case(6000));
  const std::string half = write_case(dir, "half.json", packing_case(3000));
  // Exit 4 from every run: the protocol needs more steps than the bound (a checkpoint is written).
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", whole, "-o", dir + "/serial"}, dir + "/serial.log"), 4)
      << scenes::slurp(dir + "/serial.log");
  ASSERT_EQ(scenes::run_program(on_ranks(2, {SUPERDEM_BINARY, "run", whole, "-o", dir + "/two"}), dir + "/two.log"), 4)
      << scenes::slurp(dir + "/two.log");
  // Two ranks stopped at half the bound, then continued (on two ranks) to the whole bound.
  ASSERT_EQ(scenes::run_program(on_ranks(2, {SUPERDEM_BINARY, "run", half, "-o", dir + "/resumed"}), dir + "/r1.log"), 4)
      << scenes::slurp(dir + "/r1.log");
  ASSERT_EQ(scenes::run_program(on_ranks(2, {SUPERDEM_BINARY, "run", whole, "-o", dir + "/resumed"}), dir + "/r2.log"), 4)
      << scenes::slurp(dir + "/r2.log");
  const std::string log = scenes::slurp(dir + "/two/log.txt");
  EXPECT_NE(log.find("# distributed engine on 2 MPI ranks"), std::string::npos) << log;
  EXPECT_NE(scenes::slurp(dir + "/resumed/log.txt").find("# resumed at step 3000"), std::string::npos);
  const Checkpoint serial = read_checkpoint(dir + "/serial/checkpoints/checkpoint_000000006000.h5");
  const Checkpoint two = read_checkpoint(dir + "/two/checkpoints/checkpoint_000000006000.h5");
  const Checkpoint resumed = read_checkpoint(dir + "/resumed/checkpoints/checkpoint_000000006000.h5");
  expect_same_bits(serial.state, two.state);
  expect_same_bits(two.state, resumed.state);
  EXPECT_EQ(two.info.protocol, resumed.info.protocol);
  // The compression did happen: the box shrank and bodies touch.
  EXPECT_LT(two.state.box.length.x(), 0.99 * std::cbrt(120 * 4.18879 / 0.3));
  EXPECT_GT(two.state.contact_history.size(), 0u);
  // Rank 0 alone wrote the folder: one log, one header.
  std::size_t headers = 0;
  for (std::size_t at = log.find("# superdem "); at != std::string::npos; at = log.find("# superdem ", at + 1)) ++headers;
  EXPECT_EQ(headers, 1u);
}

TEST(MpiRun, ASignalToMpirunCheckpointsEveryRankAndTheRunResumesBitForBit) {
  allow_mpirun_as_root();
  const std::string dir = scenes::fresh_folder("mpi_run_signal");
  const std::string file = write_case(dir, "case.json", packing_case(60000));
  ASSERT_EQ(scenes::run_program(on_ranks(2, {SUPERDEM_BINARY, "run", file, "-o", dir + "/whole"}), dir + "/whole.log"), 4)
      << scenes::slurp(dir + "/whole.log");
  // SIGUSR1 to mpirun, which forwards it to the ranks (the campaign runner's stop signal for MPI
  // cases): they agree on the stop, rank 0 writes the checkpoint, every rank exits 75.
  const pid_t pid = scenes::spawn(on_ranks(2, {SUPERDEM_BINARY, "run", file, "-o", dir + "/stopped"}), dir + "/s1.log");
  const std::string progress = dir + "/stopped/progress.json";
  for (int k = 0; k < 600 && !std::filesystem::exists(progress); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGUSR1);
  const int code = scenes::wait_for(pid);
  if (code == 4) GTEST_SKIP() << "the run reached its bound before the signal arrived";
  ASSERT_EQ(code, 75) << scenes::slurp(dir + "/s1.log");
  EXPECT_NE(scenes::slurp(dir + "/stopped/log.txt").find("# stopped by a signal"), std::string::npos);
  ASSERT_EQ(scenes::run_program(on_ranks(2, {SUPERDEM_BINARY, "run", file, "-o", dir + "/stopped"}), dir + "/s2.log"), 4)
      << scenes::slurp(dir + "/s2.log");
  const Checkpoint a = read_checkpoint(dir + "/whole/checkpoints/checkpoint_000000060000.h5");
  const Checkpoint b = read_checkpoint(dir + "/stopped/checkpoints/checkpoint_000000060000.h5");
  expect_same_bits(a.state, b.state);
  EXPECT_EQ(a.info.protocol, b.info.protocol);
}

TEST(MpiRun, ShearBetweenWallsOnTwoRanksAgreesWithSerial) {
  allow_mpirun_as_root();
  const std::string dir = scenes::fresh_folder("mpi_run_shear");
  // The flow cell of the shear validation, run through the fill and into the shear (frozen
  // layers chosen, moved, and their forces summed over ranks) to a step bound.
  nlohmann::json j = {{"name", "shear"},
                      {"shapes", {{{"name", "small"}, {"sphere", 1.0}}, {{"name", "large"}, {"sphere", 1.4}}}},
                      {"bodies", {{{"shape", "small"}, {"count", 137}}, {{"shape", "large"}, {"count", 50}}}},
                      {"box", {{"size", {60.0, 12.0, 7.0}}, {"x", "walls"}}},
                      {"contact", {{"mu", 0.0}}},
                      {"protocol", {{"type", "shear"}, {"pressure", 0.001}, {"v_upp", 1.0}, {"fill_gamma_factor", 11.0}}},
                      {"seed", 1},
                      {"steps", 110000},
                      {"log_interval", 10000}};
  const std::string file = write_case(dir, "case.json", j);
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", file, "-o", dir + "/serial"}, dir + "/serial.log"), 4)
      << scenes::slurp(dir + "/serial.log");
  ASSERT_EQ(scenes::run_program(on_ranks(2, {SUPERDEM_BINARY, "run", file, "-o", dir + "/two"}), dir + "/two.log"), 4)
      << scenes::slurp(dir + "/two.log");
  const Checkpoint serial = read_checkpoint(dir + "/serial/checkpoints/checkpoint_000000110000.h5");
  const Checkpoint two = read_checkpoint(dir + "/two/checkpoints/checkpoint_000000110000.h5");
  const nlohmann::json ps = nlohmann::json::parse(serial.info.protocol), pt = nlohmann::json::parse(two.info.protocol);
  ASSERT_EQ(ps["phase"], "shear") << "the fill should be over by step 110000";
  EXPECT_EQ(ps["phase"], pt["phase"]);
  EXPECT_EQ(ps["frozen_lower"], pt["frozen_lower"]);
  EXPECT_EQ(ps["frozen_upper"], pt["frozen_upper"]);
  // Wall sums differ between rank counts by rounding at most, and the servo carries that into
  // the trajectory; over this run it stays far below the grain scale.
  ASSERT_EQ(serial.state.bodies.size(), two.state.bodies.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < serial.state.bodies.size(); ++k)
    worst = std::max(worst, (serial.state.bodies.position[k] - two.state.bodies.position[k]).norm());
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(ps["strain"].get<double>(), pt["strain"].get<double>(), 1e-9);
  for (std::size_t w = 0; w < 2; ++w)
    EXPECT_NEAR(serial.state.walls[w].point.x(), two.state.walls[w].point.x(), 1e-9);
}
