// The campaign runner end to end on tiny cases (well under a second each): every case run
// once with the parameters it was given, finished cases never touched again, nothing written
// outside results/<campaign>/, a failing case reported with its output's last lines while the
// others run, plain output off a terminal, and the same results through mpirun.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "../campaign_support.hpp"
#include "campaign/campaign.hpp"
#include "campaign/runner.hpp"

namespace superdem {
namespace {

namespace fs = std::filesystem;
using campaign_tests::campaign;
using campaign_tests::fixture;
using campaign_tests::mark;
using campaign_tests::read_json;
using nlohmann::json;

const std::vector<std::string> tiny_ids = {"mu0_seed1", "mu0_seed2", "mu0.5_seed1", "mu0.5_seed2"};

std::set<std::string> listing(const std::string& folder) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(folder)) out.insert(e.path().filename().string());
  return out;
}

TEST(CampaignRunner, CommandIsAnArgumentVector) {
  RunnerOptions o;
  EXPECT_EQ(case_command(o, "/bin/superdem", "/r/c/x"),
            (std::vector<std::string>{"/bin/superdem", "run", "/r/c/x/input.json", "-o", "/r/c/x"}));
  o.ranks = 4;
  EXPECT_EQ(case_command(o, "/bin/superdem", "/r/c/x"),
            (std::vector<std::string>{"mpirun", "-n", "4", "--oversubscribe", "/bin/superdem", "run", "/r/c/x/input.json",
                                      "-o", "/r/c/x"}));
}

TEST(CampaignRunner, MalformedCampaignsWriteNothing) {
  // The malformed set of issue 9 through the command: exit 2, one line naming the file and the
  // JSON path, and no results folder afterwards (the checks all come before any write).
  const std::vector<std::pair<std::string, std::string>> malformed = {
      {"bad_unknown_key.json", "/seeds: unknown key"},
      {"bad_unknown_parameter.json", "/sweep/friction: unknown parameter"},
      {"bad_wrong_type.json", "/sweep/mu/1: mu: expected a number"},
      {"bad_mu_range.json", "/sweep/mu/3: mu = -0.2 is out of range"},
      {"bad_s_range.json", "/sweep/s/1: s = 12 is out of range"},
      {"bad_empty_sweep.json", "/sweep/seed: an empty list of values"},
      {"bad_duplicate_ids.json", "/cases/0: the case id \"mu0.5\" is made twice"},
      {"bad_id_dotdot.json", "/cases/0/id: \"../../escape\" contains '..'"},
      {"bad_id_shell.json", "/cases/0/id: \"mu0.5$(touch pwned)\" contains the character '$'"},
      {"bad_case_key.json", "/defaults/contact/kn: case mu0.1, case key /contact/kn"},
      {"bad_shape_file.json", "/shapes/6/low:"},
  };
  const std::string root = scenes::fresh_folder("campaign-malformed");
  for (const auto& [file, message] : malformed) {
    for (const char* command : {"run", "status"}) {
      const std::string log = root + "/" + file + "." + command + ".txt";
      EXPECT_EQ(campaign({command, fixture(file), "--results", root + "/results"}, log), 2) << file;
      const std::string out = scenes::slurp(log);
      EXPECT_EQ(out.rfind("superdem campaign: error: " + fixture(file) + ": " + message, 0), 0u) << out;
      EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
      EXPECT_FALSE(fs::exists(root + "/results")) << file;
    }
  }
  EXPECT_FALSE(fs::exists(root + "/pwned"));
  EXPECT_FALSE(fs::exists(std::string(SUPERDEM_SOURCE_DIR) + "/campaigns/tests/pwned"));
  fs::remove_all(root);
}

TEST(CampaignRunner, RunsEveryCaseOnceAndSkipsFinishedOnes) {
  const std::string root = scenes::fresh_folder("campaign-runner");
  const std::string results = root + "/results";
  ASSERT_EQ(campaign({"run", fixture("tiny.json"), "--jobs", "2", "--results", results}, root + "/run1.txt"), 0)
      << scenes::slurp(root + "/run1.txt");
  const std::string out1 = scenes::slurp(root + "/run1.txt");
  EXPECT_EQ(out1.find('\x1b'), std::string::npos);  // not a terminal: plain lines
  EXPECT_EQ(out1.find('\r'), std::string::npos);
  EXPECT_NE(out1.find("campaign tiny: 4/4 finished (4 run now)"), std::string::npos) << out1;

  // Nothing outside results/<campaign>/; in each case folder only the documented files.
  EXPECT_EQ(listing(results), std::set<std::string>{"tiny"});
  std::set<std::string> expected_top(tiny_ids.begin(), tiny_ids.end());
  expected_top.insert("campaign.json");
  EXPECT_EQ(listing(results + "/tiny"), expected_top);
  const std::set<std::string> allowed = {"input.json", "case.json",   "log.txt",     "checkpoints",  "snapshots",
                                         "result.json", "output.txt", "lock",        "attempt.json", "progress.json"};
  const Campaign c = read_campaign(fixture("tiny.json"));
  std::map<std::string, campaign_tests::FileMark> marks;
  for (const CampaignCase& k : c.cases) {
    const std::string folder = results + "/tiny/" + k.id;
    for (const std::string& f : listing(folder)) EXPECT_TRUE(allowed.count(f)) << folder << "/" << f;
    // The run got the case the campaign made: its resolved case carries the parameters.
    const json result = read_json(folder + "/result.json");
    EXPECT_EQ(result["case"]["name"], k.id);
    EXPECT_EQ(result["case"]["contact"]["mu"].get<double>(), k.case_json["contact"]["mu"].get<double>());
    EXPECT_EQ(result["case"]["seed"], k.case_json["seed"]);
    EXPECT_EQ(result["final"]["step"], 6000);
    EXPECT_EQ(read_json(folder + "/input.json"), k.case_json);
    EXPECT_EQ(read_json(folder + "/attempt.json")["state"], "finished");
    marks[k.id] = mark(folder + "/result.json");
  }
  // Different seeds and frictions really are different runs.
  EXPECT_NE(read_json(results + "/tiny/mu0_seed1/result.json")["final"],
            read_json(results + "/tiny/mu0_seed2/result.json")["final"]);
  EXPECT_NE(read_json(results + "/tiny/mu0_seed1/result.json")["final"],
            read_json(results + "/tiny/mu0.5_seed1/result.json")["final"]);
  const json index = read_json(results + "/tiny/campaign.json");
  EXPECT_EQ(index["cases"].size(), 4u);
  EXPECT_EQ(index["cases"][2]["parameters"], json::parse(R"({"mu": 0.5, "seed": 1})"));

  ASSERT_EQ(campaign({"run", fixture("tiny.json"), "--results", results}, root + "/run2.txt"), 0);
  const std::string out2 = scenes::slurp(root + "/run2.txt");
  EXPECT_NE(out2.find("4 finished already, 0 to run"), std::string::npos) << out2;
  EXPECT_EQ(out2.find("started"), std::string::npos) << out2;
  for (const CampaignCase& k : c.cases) EXPECT_TRUE(mark(results + "/tiny/" + k.id + "/result.json") == marks[k.id]);

  ASSERT_EQ(campaign({"status", fixture("tiny.json"), "--results", results}, root + "/status.txt"), 0);
  const std::string status = scenes::slurp(root + "/status.txt");
  EXPECT_NE(status.find("campaign tiny: 4/4 finished, 0 running; 100.0% done"), std::string::npos) << status;
  for (const std::string& id : tiny_ids) EXPECT_NE(status.find("  " + id + " "), std::string::npos) << status;
  fs::remove_all(root);
}

TEST(CampaignRunner, FailedCaseIsReportedAndTheOthersRun) {
  const std::string root = scenes::fresh_folder("campaign-fails");
  const std::string results = root + "/results";
  // The failing case is listed last: the first one must still have run, and the failure must
  // not stop the campaign from reporting on both.
  EXPECT_EQ(campaign({"run", fixture("one_fails.json"), "--results", results}, root + "/run.txt"), campaign_exit_failed);
  const std::string out = scenes::slurp(root + "/run.txt");
  EXPECT_NE(out.find("finished packing_fraction0.2"), std::string::npos) << out;
  EXPECT_NE(out.find("FAILED packing_fraction0.7"), std::string::npos) << out;
  EXPECT_NE(out.find("exit 2 (bad input)"), std::string::npos) << out;
  EXPECT_NE(out.find("    | superdem run: error: /box: could not place body"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(results + "/one_fails/packing_fraction0.2/result.json"));
  EXPECT_FALSE(fs::exists(results + "/one_fails/packing_fraction0.7/result.json"));

  ASSERT_EQ(campaign({"status", fixture("one_fails.json"), "--results", results}, root + "/status.txt"), 0);
  const std::string status = scenes::slurp(root + "/status.txt");
  EXPECT_NE(status.find("1/2 finished, 0 running, 1 failed"), std::string::npos) << status;
  EXPECT_NE(status.find("failed       exit 2 (bad input): superdem run: error: /box: could not place body"),
            std::string::npos)
      << status;
  // A new run tries the failed case again, and only it.
  EXPECT_EQ(campaign({"run", fixture("one_fails.json"), "--results", results}, root + "/run2.txt"), campaign_exit_failed);
  const std::string out2 = scenes::slurp(root + "/run2.txt");
  EXPECT_EQ(out2.find("started packing_fraction0.2"), std::string::npos) << out2;
  EXPECT_NE(out2.find("started packing_fraction0.7"), std::string::npos) << out2;
  fs::remove_all(root);
}

TEST(CampaignRunner, SameResultsThroughMpirun) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  const std::string root = scenes::fresh_folder("campaign-mpirun");
  ASSERT_EQ(campaign({"run", fixture("tiny.json"), "--jobs", "2", "--results", root + "/serial"}, root + "/serial.txt"), 0);
  ASSERT_EQ(campaign({"run", fixture("tiny.json"), "--jobs", "2", "--ranks", "1", "--results", root + "/mpi"}, root + "/mpi.txt"),
            0)
      << scenes::slurp(root + "/mpi.txt");
  EXPECT_NE(scenes::slurp(root + "/mpi.txt").find("on 1 MPI ranks each"), std::string::npos);
  for (const std::string& id : tiny_ids) {
    const json attempt = read_json(root + "/mpi/tiny/" + id + "/attempt.json");
    EXPECT_EQ(attempt["command"][0], "mpirun");
    EXPECT_EQ(attempt["command"][3], "--oversubscribe");
    EXPECT_EQ(read_json(root + "/mpi/tiny/" + id + "/result.json")["final"],
              read_json(root + "/serial/tiny/" + id + "/result.json")["final"]);
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace superdem
