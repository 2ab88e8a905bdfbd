// A campaign interrupted the hard way completes on the next `campaign run`: a case process is
// SIGKILLed while the runner lives (the runner reports it and goes on), then the runner itself
// is SIGKILLed with a case running (that case gets SIGTERM from the kernel, checkpoints and
// stops). The next run must not redo the finished cases (their result.json keeps its bytes and
// modification time), must resume the interrupted ones from their checkpoints, and must end
// with the final state of an uninterrupted run of the same campaign, value for value.
#include <gtest/gtest.h>

#include <signal.h>

#include <filesystem>
#include <map>
#include <set>

#include "../campaign_support.hpp"
#include "campaign/case_folder.hpp"
#include "campaign/runner.hpp"

namespace superdem {
namespace {

namespace fs = std::filesystem;
using campaign_tests::campaign;
using campaign_tests::fixture;
using campaign_tests::mark;
using campaign_tests::read_json;
using campaign_tests::spawn_campaign;
using campaign_tests::wait_until;
using nlohmann::json;

const std::vector<std::string> ids = {"mu0_seed1", "mu0_seed2", "mu0.5_seed1", "mu0.5_seed2"};

bool finished(const std::string& folder) { return fs::exists(folder + "/result.json"); }

/// A case that runs now, has written a checkpoint and has not finished: its process's pid.
std::optional<long> running_with_checkpoint(const std::string& folder) {
  const auto pid = lock_holder(folder);
  if (!pid || *pid <= 0 || finished(folder)) return std::nullopt;
  if (!case_status(folder).checkpoint_step) return std::nullopt;
  return pid;
}

TEST(CampaignResume, HardInterruptionsCompleteWithTheResultsOfAnUninterruptedRun) {
  const std::string root = scenes::fresh_folder("campaign-resume");
  ASSERT_EQ(campaign({"run", fixture("resume.json"), "--jobs", "2", "--results", root + "/reference"}, root + "/ref.txt"), 0)
      << scenes::slurp(root + "/ref.txt");

  const std::string dir = root + "/results/resume";
  auto folder = [&](const std::string& id) { return dir + "/" + id; };
  const pid_t runner =
      spawn_campaign({"run", fixture("resume.json"), "--jobs", "2", "--progress", "0.5", "--results", root + "/results"},
                     root + "/run1.txt");
  // 1. Wait for a case to finish (the first two run together).
  ASSERT_TRUE(wait_until([&] { return finished(folder(ids[0])) || finished(folder(ids[1])); }));
  // 2. SIGKILL a case process in the middle of its run (after a checkpoint).
  std::string victim;
  long victim_pid = 0;
  ASSERT_TRUE(wait_until([&] {
    for (const std::string& id : ids)
      if (const auto pid = running_with_checkpoint(folder(id))) {
        victim = id;
        victim_pid = *pid;
        return true;
      }
    return false;
  }));
  ASSERT_EQ(::kill(static_cast<pid_t>(victim_pid), SIGKILL), 0);
  // Reaped and reported by the runner. (The lock goes when the process dies, before the runner
  // reaps it: waiting for the lock alone let a loaded machine kill the runner before its report.)
  ASSERT_TRUE(wait_until([&] {
    return !lock_holder(folder(victim)) &&
           scenes::slurp(root + "/run1.txt").find("interrupted " + victim) != std::string::npos;
  })) << scenes::slurp(root + "/run1.txt");
  // 3. SIGKILL the runner while another case runs (after a checkpoint).
  std::string orphan;
  ASSERT_TRUE(wait_until([&] {
    for (const std::string& id : ids)
      if (id != victim && running_with_checkpoint(folder(id))) {
        orphan = id;
        return true;
      }
    return false;
  }));
  ASSERT_EQ(::kill(runner, SIGKILL), 0);
  EXPECT_EQ(scenes::wait_for(runner), 128 + SIGKILL);
  const std::string out1 = scenes::slurp(root + "/run1.txt");
  EXPECT_NE(out1.find("interrupted " + victim), std::string::npos) << out1;
  EXPECT_NE(out1.find("killed by signal 9 (SIGKILL)"), std::string::npos) << out1;
  ASSERT_FALSE(finished(folder(victim)));

  std::map<std::string, campaign_tests::FileMark> done_before;
  for (const std::string& id : ids)
    if (finished(folder(id))) done_before[id] = mark(folder(id) + "/result.json");
  ASSERT_GE(done_before.size(), 1u);
  ASSERT_LE(done_before.size(), 2u);

  // The orphan got SIGTERM when the runner died: it checkpoints and stops by itself.
  ASSERT_TRUE(wait_until([&] { return !lock_holder(folder(orphan)); }, 60.0));
  const std::string orphan_log = scenes::slurp(folder(orphan) + "/output.txt");
  const bool orphan_finished = finished(folder(orphan));  // it may have been on its last steps
  if (!orphan_finished) {
    EXPECT_NE(orphan_log.find("# stopped by a signal at step"), std::string::npos) << orphan_log;
  }
  ASSERT_EQ(campaign({"status", fixture("resume.json"), "--results", root + "/results"}, root + "/status.txt"), 0);
  const std::string status = scenes::slurp(root + "/status.txt");
  EXPECT_NE(status.find("  " + victim + std::string(11 - victim.size(), ' ') + "  interrupted  checkpoint at step"),
            std::string::npos)
      << status;

  // 4. The next run completes the campaign.
  ASSERT_EQ(campaign({"run", fixture("resume.json"), "--jobs", "2", "--results", root + "/results"}, root + "/run2.txt"), 0)
      << scenes::slurp(root + "/run2.txt");
  const std::string out2 = scenes::slurp(root + "/run2.txt");
  EXPECT_NE(out2.find("started " + victim), std::string::npos) << out2;
  EXPECT_NE(out2.find("resuming from its checkpoint at step"), std::string::npos) << out2;
  for (const auto& [id, before] : done_before) {
    EXPECT_EQ(out2.find("started " + id), std::string::npos) << id;
    EXPECT_TRUE(mark(folder(id) + "/result.json") == before) << id << ": a finished case was redone";
  }
  // The interrupted cases resumed (not restarted) and every case ends where the uninterrupted
  // run ended (restarts continue bit for bit, so the values are equal, not just close).
  EXPECT_NE(scenes::slurp(folder(victim) + "/log.txt").find("# resumed at step"), std::string::npos);
  if (!orphan_finished) {
    EXPECT_NE(scenes::slurp(folder(orphan) + "/log.txt").find("# resumed at step"), std::string::npos);
  }
  for (const std::string& id : ids) {
    const json got = read_json(folder(id) + "/result.json");
    const json want = read_json(root + "/reference/resume/" + id + "/result.json");
    EXPECT_EQ(got["final"], want["final"]) << id;
    EXPECT_EQ(got["case_digest"], want["case_digest"]) << id;
    EXPECT_EQ(got["final"]["step"], 1200000) << id;
  }
  fs::remove_all(root);
}

TEST(CampaignResume, SigtermStopsTheCasesAtACheckpointAndTheyResume) {
  const std::string root = scenes::fresh_folder("campaign-sigterm");
  const std::string dir = root + "/results/resume";
  const pid_t runner =
      spawn_campaign({"run", fixture("resume.json"), "--jobs", "2", "--results", root + "/results"}, root + "/run1.txt");
  ASSERT_TRUE(wait_until([&] {
    return running_with_checkpoint(dir + "/" + ids[0]) && running_with_checkpoint(dir + "/" + ids[1]);
  }));
  ASSERT_EQ(::kill(runner, SIGTERM), 0);
  EXPECT_EQ(scenes::wait_for(runner), campaign_exit_interrupted);
  const std::string out1 = scenes::slurp(root + "/run1.txt");
  EXPECT_NE(out1.find("stopping on signal 15"), std::string::npos) << out1;
  for (int k = 0; k < 2; ++k) {
    const std::string f = dir + "/" + ids[k];
    EXPECT_FALSE(lock_holder(f));  // the runner waited for its cases
    EXPECT_EQ(read_json(f + "/attempt.json")["state"], "interrupted");
    EXPECT_EQ(read_json(f + "/attempt.json")["exit_code"], 75);
    EXPECT_EQ(case_status(f).state, CaseState::interrupted);
  }
  EXPECT_FALSE(fs::exists(dir + "/" + ids[2]));  // not started once the signal came
  ASSERT_EQ(campaign({"run", fixture("resume.json"), "--jobs", "2", "--results", root + "/results"}, root + "/run2.txt"), 0);
  for (const std::string& id : ids) EXPECT_EQ(read_json(dir + "/" + id + "/result.json")["final"]["step"], 1200000);
  EXPECT_NE(scenes::slurp(dir + "/" + ids[0] + "/log.txt").find("# resumed at step"), std::string::npos);
  fs::remove_all(root);
}

}  // namespace
}  // namespace superdem
