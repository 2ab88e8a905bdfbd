// Case folders as the campaign sees them: each state from the files that define it (written
// here by hand), the lock (held by this process through its own descriptor, exactly as flock
// makes another process see it), progress from progress.json or from the log, the ETA
// arithmetic, and the live display in plain mode.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "../campaign_support.hpp"
#include "campaign/case_folder.hpp"
#include "campaign/progress_display.hpp"

namespace superdem {
namespace {

namespace fs = std::filesystem;

void write(const std::string& file, const std::string& text) {
  fs::create_directories(fs::path(file).parent_path());
  std::ofstream(file) << text;
}

TEST(CampaignStatus, StatesFromTheFolder) {
  const std::string root = scenes::fresh_folder("campaign-status");
  const std::string c = root + "/case";
  EXPECT_EQ(case_status(c).state, CaseState::pending);  // no folder
  fs::create_directories(c);
  EXPECT_EQ(case_status(c).state, CaseState::pending);  // empty folder

  write(c + "/log.txt", "# header\n         0            0  1 2 3 4 0 0\n");
  EXPECT_EQ(case_status(c).state, CaseState::interrupted);
  write(c + "/checkpoints/checkpoint_000000000500.h5", "");
  write(c + "/checkpoints/checkpoint_000000001000.h5", "");
  CaseStatus s = case_status(c);
  EXPECT_EQ(s.state, CaseState::interrupted);
  ASSERT_TRUE(s.checkpoint_step);
  EXPECT_EQ(*s.checkpoint_step, 1000);

  write(c + "/attempt.json", R"j({"state": "failed", "detail": "exit 3 (internal error)"})j");
  s = case_status(c);
  EXPECT_EQ(s.state, CaseState::failed);
  EXPECT_EQ(s.detail, "exit 3 (internal error)");
  write(c + "/attempt.json", R"j({"state": "interrupted", "detail": "killed by signal 9 (SIGKILL)"})j");
  EXPECT_EQ(case_status(c).state, CaseState::interrupted);

  {
    std::optional<CaseLock> lock = CaseLock::try_acquire(c);
    ASSERT_TRUE(lock);
    lock->write_pid(4242);
    EXPECT_FALSE(CaseLock::try_acquire(c));  // a second taker is refused
    s = case_status(c);
    EXPECT_EQ(s.state, CaseState::running);
    ASSERT_TRUE(s.pid);
    EXPECT_EQ(*s.pid, 4242);
    ASSERT_TRUE(lock_holder(c));
  }
  EXPECT_FALSE(lock_holder(c));  // released with the descriptor; the stale file says nothing
  EXPECT_TRUE(fs::exists(c + "/lock"));
  EXPECT_EQ(case_status(c).state, CaseState::interrupted);

  write(c + "/result.json", "{}");
  EXPECT_EQ(case_status(c).state, CaseState::finished);
  fs::remove_all(root);
}

TEST(CampaignStatus, ProgressFromTheProgressFile) {
  const std::string c = scenes::fresh_folder("campaign-progress");
  write(c + "/progress.json",
        R"({"phase": "compress", "step": 250, "time": 0.5, "fraction": 0.25, "steps_per_second": 100.0, "updated": 1.7e9})");
  const CaseProgress p = read_case_progress(c);
  EXPECT_TRUE(p.from_progress_file);
  EXPECT_EQ(p.phase, "compress");
  EXPECT_EQ(*p.step, 250);
  EXPECT_DOUBLE_EQ(*p.time, 0.5);
  EXPECT_DOUBLE_EQ(*p.fraction, 0.25);
  EXPECT_DOUBLE_EQ(*p.steps_per_second, 100.0);
  // 250 steps are a quarter: 750 to go at 100 steps/s.
  EXPECT_DOUBLE_EQ(*eta_seconds(p), 7.5);
  EXPECT_EQ(progress_line("s3_mu0.1", 10, p), "  s3_mu0.1    compress  t 0.5   25.0%  100 steps/s  ETA 7.5s");

  write(c + "/progress.json", R"({"phase": "relax", "step": 40, "fraction": null})");
  const CaseProgress q = read_case_progress(c);
  EXPECT_FALSE(q.fraction);
  EXPECT_FALSE(eta_seconds(q));
  write(c + "/progress.json", R"({"phase": "rel)");  // caught mid-write: no information, no error
  EXPECT_FALSE(read_case_progress(c).from_progress_file);
  fs::remove_all(c);
}

TEST(CampaignStatus, ProgressFromTheLog) {
  const std::string c = scenes::fresh_folder("campaign-log");
  write(c + "/case.json", R"({"steps": 4000, "dt": 0.001})");
  write(c + "/log.txt",
        "# superdem case x\n#      step time KE\n         0            0  1.0\n      1000          1  0.9\n"
        "# resumed at step 1000\n      3000          3  0.8\n");
  const CaseProgress p = read_case_progress(c);
  EXPECT_FALSE(p.from_progress_file);
  EXPECT_EQ(p.phase, "run");
  EXPECT_EQ(*p.step, 3000);
  EXPECT_DOUBLE_EQ(*p.time, 3.0);
  EXPECT_DOUBLE_EQ(*p.fraction, 0.75);
  EXPECT_DOUBLE_EQ(*p.end_time, 4.0);
  // A protocol decides its own end: no fraction from the steps then.
  write(c + "/case.json", R"({"steps": 4000, "dt": 0.001, "protocol": {"type": "packing"}})");
  EXPECT_FALSE(read_case_progress(c).fraction);
  fs::remove_all(c);
}

TEST(CampaignStatus, LastLines) {
  const std::string c = scenes::fresh_folder("campaign-lines");
  std::string text;
  for (int k = 0; k < 5000; ++k) text += "line " + std::to_string(k) + "\n";
  write(c + "/output.txt", text);
  EXPECT_EQ(last_lines(c + "/output.txt", 3), (std::vector<std::string>{"line 4997", "line 4998", "line 4999"}));
  EXPECT_TRUE(last_lines(c + "/missing.txt", 3).empty());
  fs::remove_all(c);
}

TEST(CampaignStatus, Durations) {
  EXPECT_EQ(format_duration(std::nullopt), "?");
  EXPECT_EQ(format_duration(0.44), "0.4s");
  EXPECT_EQ(format_duration(42.0), "42s");
  EXPECT_EQ(format_duration(725.0), "12m05s");
  EXPECT_EQ(format_duration(3 * 3600 + 20 * 60 + 5), "3h20m");
  EXPECT_EQ(format_duration(2 * 86400 + 4 * 3600 + 100), "2d04h");
}

TEST(CampaignStatus, PlainDisplayHasNoEscapes) {
  const std::string c = scenes::fresh_folder("campaign-display");
  const std::string file = c + "/out.txt";
  std::FILE* out = std::fopen(file.c_str(), "w");
  ProgressDisplay display(out, false, 3600.0);
  display.update({"block 1"});
  display.event("an event");
  display.update({"block 2"});  // within the interval: not shown
  display.update({"block 3"}, true);
  std::fclose(out);
  EXPECT_EQ(scenes::slurp(file), "block 1\nan event\nblock 3\n");
  fs::remove_all(c);
}

TEST(CampaignStatus, TerminalDisplayRedrawsInPlace) {
  const std::string c = scenes::fresh_folder("campaign-tty");
  const std::string file = c + "/out.txt";
  std::FILE* out = std::fopen(file.c_str(), "w");
  ProgressDisplay display(out, true, 0.0);
  display.update({"a", "b"});
  display.event("e");
  std::fclose(out);
  // The block, then: up two lines, clear below, the event, the block again.
  EXPECT_EQ(scenes::slurp(file), "a\nb\n\x1b[2A\r\x1b[Je\na\nb\n");
  fs::remove_all(c);
}

}  // namespace
}  // namespace superdem
