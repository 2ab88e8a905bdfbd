// `superdem campaign submit --scheduler slurm` without a cluster: every user value that could
// reach the batch script is refused with its own message before anything is written; the
// script's values are single-quoted so that sh reads each back unchanged; the script is valid
// sh; Slurm time limits are read as Slurm reads them; --dry-run writes and submits nothing.
// The job's signal and exit-code handling is exercised for real (no Slurm needed) by running
// the script with sh, a fake `scontrol` that records its arguments, and a real `superdem run`.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "../campaign_support.hpp"
#include "campaign/campaign.hpp"
#include "campaign/case_folder.hpp"
#include "campaign/slurm.hpp"
#include "io/error.hpp"

namespace superdem {
namespace {

namespace fs = std::filesystem;
using campaign_tests::fixture;
using campaign_tests::read_json;
using campaign_tests::wait_until;

struct Refusal {
  std::vector<std::string> args;
  std::string message;
};

TEST(SlurmSubmit, RefusesEveryBadValueWithItsOwnMessageAndWritesNothing) {
  const std::string root = scenes::fresh_folder("slurm-refusals");
  const std::string results = root + "/results";
  const std::vector<Refusal> refusals = {
      {{"--partition", "a b"}, "--partition: \"a b\" has the character ' '"},
      {{"--partition", "-x"}, "--partition: \"-x\" must not start with '-'"},
      {{"--account", "$(reboot)"}, "--account: \"$(reboot)\" has the character '$'"},
      {{"--account", "o'neil"}, "--account: \"o'neil\" has the character '''"},
      {{"--time", "1h"}, "--time: \"1h\" is not a Slurm time limit"},
      {{"--time", "1:2:3:4"}, "--time: \"1:2:3:4\" is not a Slurm time limit"},
      {{"--time", "0"}, "--time: \"0\" is no time at all"},
      {{"--time", "1", "--signal-seconds", "60"}, "--signal-seconds: 60 s before the time limit is not within --time 1 (60 s)"},
      {{"--results", root + "/with space"}, "\" has the character ' '; paths in a batch script"},
      {{"--results", root + "/50%"}, "\" has the character '%'"},
      {{"--results", root + "/a\"b"}, "\" has the character '\"'"},
  };
  for (const Refusal& r : refusals) {
    std::vector<std::string> args = {"submit", fixture("tiny.json"), "--scheduler", "slurm"};
    if (std::find(r.args.begin(), r.args.end(), "--results") == r.args.end()) {
      args.push_back("--results");
      args.push_back(results);
    }
    args.insert(args.end(), r.args.begin(), r.args.end());
    fs::remove(root + "/out.txt");
    EXPECT_EQ(campaign_tests::campaign(args, root + "/out.txt"), 2) << r.message;
    const std::string out = scenes::slurp(root + "/out.txt");
    EXPECT_NE(out.find(r.message), std::string::npos) << "wanted: " << r.message << "\ngot: " << out;
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;  // one line
  }
  // An unknown scheduler is refused by the option parser.
  EXPECT_NE(campaign_tests::campaign({"submit", fixture("tiny.json"), "--scheduler", "pbs", "--results", results},
                                     root + "/out.txt"),
            0);
  // Nothing was written anywhere.
  std::size_t entries = 0;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().filename() != "out.txt") ++entries;
  EXPECT_EQ(entries, 0u);
  fs::remove_all(root);
}

TEST(SlurmSubmit, TimeLimitsAreReadAsSlurmReadsThem) {
  EXPECT_EQ(slurm_time_seconds("1"), 60);          // minutes
  EXPECT_EQ(slurm_time_seconds("90"), 5400);
  EXPECT_EQ(slurm_time_seconds("1:30"), 90);       // M:S
  EXPECT_EQ(slurm_time_seconds("2:00:00"), 7200);  // H:M:S
  EXPECT_EQ(slurm_time_seconds("1-0"), 86400);     // D-H
  EXPECT_EQ(slurm_time_seconds("1-2:3"), 93780);   // D-H:M
  EXPECT_EQ(slurm_time_seconds("1-2:3:4"), 93784);  // D-H:M:S
  EXPECT_EQ(slurm_time_seconds("infinite"), std::nullopt);
  EXPECT_EQ(slurm_time_seconds("UNLIMITED"), std::nullopt);
  for (const char* bad : {"", "1h", "-1", "1-", "1-2-3", "1::2", ":5", "1.5", "1 ", "a:b"})
    EXPECT_THROW(slurm_time_seconds(bad), Error) << bad;
}

TEST(SlurmSubmit, QuotedValuesReadBackUnchangedInSh) {
  for (const std::string value : {"plain", "with space", "it's", "'", "''", "$(touch /tmp/x)", "`id`", "a\\b", "\"q\"",
                                  "semi;colon&amp|pipe", "new\nline", "*", "~", "#hash", "-n"}) {
    const std::string root = scenes::fresh_folder("slurm-quote");
    // sh prints the quoted word back; any expansion or splitting would change it.
    std::ofstream(root + "/q.sh") << "printf '%s' " << sh_quote(value) << "\n";
    ASSERT_EQ(scenes::run_program({"/bin/sh", root + "/q.sh"}, root + "/out.txt"), 0);
    EXPECT_EQ(scenes::slurp(root + "/out.txt"), value);
    fs::remove_all(root);
  }
}

SlurmJobSpec spec_for(const std::string& folder, int ranks) {
  SlurmJobSpec spec;
  spec.campaign = "tiny";
  spec.case_id = "mu0.5_seed2";
  spec.case_folder = folder;
  spec.executable = SUPERDEM_BINARY;
  spec.options.partition = "short";
  spec.options.time = "1-2:00:00";
  spec.options.account = "dem_2026";
  spec.options.ranks = ranks;
  spec.options.signal_seconds = 300;
  return spec;
}

TEST(SlurmSubmit, TheScriptIsValidShAndAsksSlurmForTheWarningAndTheRequeue) {
  const std::string root = scenes::fresh_folder("slurm-script");
  for (int ranks : {0, 4}) {
    const std::string script = slurm_job_script(spec_for(root + "/results/tiny/mu0.5_seed2", ranks));
    std::ofstream(root + "/job.sbatch") << script;
    EXPECT_EQ(scenes::run_program({"/bin/sh", "-n", root + "/job.sbatch"}, root + "/sh.txt"), 0)
        << scenes::slurp(root + "/sh.txt") << script;
    for (const std::string& line : std::vector<std::string>{"#!/bin/sh\n", "#SBATCH --job-name=tiny.mu0.5_seed2\n", "#SBATCH --requeue\n",
          "#SBATCH --open-mode=append\n", "#SBATCH --time=1-2:00:00\n", "#SBATCH --partition=short\n",
          "#SBATCH --account=dem_2026\n", "#SBATCH --chdir=" + root + "/results/tiny/mu0.5_seed2\n",
          "#SBATCH --output=" + root + "/results/tiny/mu0.5_seed2/slurm/job.out\n",
          "scontrol requeue \"$SLURM_JOB_ID\"", "folder='" + root + "/results/tiny/mu0.5_seed2'\n"})
      EXPECT_NE(script.find(line), std::string::npos) << line << "\n" << script;
    const std::string run = "'" + std::string(SUPERDEM_BINARY) + "' 'run' '" + root +
                            "/results/tiny/mu0.5_seed2/input.json' '-o' '" + root + "/results/tiny/mu0.5_seed2' &\n";
    if (ranks == 0) {
      EXPECT_NE(script.find("#SBATCH --ntasks=1\n"), std::string::npos);
      EXPECT_NE(script.find("#SBATCH --signal=B:TERM@300\n"), std::string::npos);  // to the shell
      EXPECT_NE(script.find("\n" + run), std::string::npos) << script;
      EXPECT_EQ(script.find("OMPI_ALLOW_RUN_AS_ROOT"), std::string::npos);
    } else {
      EXPECT_NE(script.find("#SBATCH --ntasks=4\n"), std::string::npos);
      EXPECT_NE(script.find("#SBATCH --signal=TERM@300\n"), std::string::npos);  // to the step's tasks
      EXPECT_NE(script.find("\n'srun' '--mpi=pmix' '-n' '4' " + run), std::string::npos) << script;
      EXPECT_NE(script.find("export OMPI_ALLOW_RUN_AS_ROOT OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"), std::string::npos);
    }
  }
  // The script is made of checked values only, whoever calls it.
  SlurmJobSpec bad = spec_for(root + "/results/tiny/x", 0);
  bad.case_id = "../x";
  EXPECT_THROW(slurm_job_script(bad), Error);
  bad = spec_for(root + "/results/tiny/$HOME", 0);
  EXPECT_THROW(slurm_job_script(bad), Error);
  bad = spec_for(root + "/results/tiny/x", 0);
  bad.options.partition = "p;q";
  EXPECT_THROW(slurm_job_script(bad), Error);
  fs::remove_all(root);
}

TEST(SlurmSubmit, DryRunPrintsTheScriptsAndWritesNothing) {
  const std::string root = scenes::fresh_folder("slurm-dry");
  ASSERT_EQ(campaign_tests::campaign({"submit", fixture("tiny.json"), "--scheduler", "slurm", "--dry-run", "--time",
                                      "30", "--partition", "debug", "--results", root + "/results"},
                                     root + "/out.txt"),
            0);
  const std::string out = scenes::slurp(root + "/out.txt");
  for (const std::string id : {"mu0_seed1", "mu0.5_seed1", "mu0_seed2", "mu0.5_seed2"})
    EXPECT_NE(out.find("  " + id + ": would write " + root + "/results/tiny/" + id +
                       "/slurm/job.sbatch and run: sbatch --parsable"),
              std::string::npos)
        << out;
  EXPECT_NE(out.find("    | #SBATCH --partition=debug"), std::string::npos) << out;
  EXPECT_NE(out.find("4 to submit, 0 skipped"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(root + "/results"));
  fs::remove_all(root);
}

/// The script run by sh as Slurm would run it (SLURM_JOB_ID set), with a fake `scontrol` on
/// PATH that records its arguments; returns the shell's pid.
pid_t start_job(const std::string& root, const std::string& script, int restart) {
  std::string path = root + "/bin:" + std::string(std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin");
  const pid_t pid = fork();
  if (pid == 0) {
    ::setenv("PATH", path.c_str(), 1);
    ::setenv("SLURM_JOB_ID", "4242", 1);
    if (restart > 0)
      ::setenv("SLURM_RESTART_COUNT", std::to_string(restart).c_str(), 1);
    else
      ::unsetenv("SLURM_RESTART_COUNT");
    std::FILE* out = std::freopen((root + "/job.out").c_str(), "a", stdout);
    (void)out;
    ::dup2(fileno(stdout), fileno(stderr));
    ::execl("/bin/sh", "sh", script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

TEST(SlurmSubmit, TheJobForwardsTermCheckpointsRequeuesAndTheNextRunFinishesTheCase) {
  const std::string root = scenes::fresh_folder("slurm-job");
  fs::create_directories(root + "/bin");
  {
    std::ofstream fake(root + "/bin/scontrol");
    fake << "#!/bin/sh\nprintf '%s\\n' \"$*\" >>" << root << "/scontrol.txt\n";
  }
  fs::permissions(root + "/bin/scontrol", fs::perms::owner_all);
  // resume.json's first case: 1200000 steps, about 1.4 s, checkpointed every 60000 steps.
  const Campaign c = read_campaign(fixture("resume.json"));
  const CampaignCase& one = c.cases.front();
  const std::string folder = root + "/results/resume/" + one.id;
  fs::create_directories(folder + "/slurm");
  std::ofstream(folder + "/input.json") << one.case_json.dump(2);
  SlurmJobSpec spec;
  spec.campaign = c.name;
  spec.case_id = one.id;
  spec.case_folder = folder;
  spec.executable = SUPERDEM_BINARY;
  const std::string script = folder + "/slurm/job.sbatch";
  std::ofstream(script) << slurm_job_script(spec);

  // 1. The first run: TERM to the batch shell (as --signal=B:TERM sends it) once a checkpoint
  // exists; the shell forwards it, the run checkpoints and exits 75, the job requeues itself.
  const pid_t first = start_job(root, script, 0);
  ASSERT_TRUE(wait_until([&] { return fs::exists(folder + "/checkpoints") && !fs::is_empty(folder + "/checkpoints"); }, 60));
  ASSERT_TRUE(wait_until([&] { return lock_holder(folder).value_or(0) > 0; }, 10));
  ASSERT_EQ(::kill(first, SIGTERM), 0);
  EXPECT_EQ(scenes::wait_for(first), 0) << scenes::slurp(root + "/job.out");
  EXPECT_EQ(scenes::slurp(root + "/scontrol.txt"), "requeue 4242\n");
  EXPECT_NE(scenes::slurp(folder + "/log.txt").find("# stopped by a signal at step"), std::string::npos);
  EXPECT_FALSE(fs::exists(folder + "/result.json"));
  const auto a1 = read_json(folder + "/attempt.json");
  EXPECT_EQ(a1["state"], "interrupted");
  EXPECT_EQ(a1["exit_code"], 75);
  EXPECT_EQ(a1["slurm_job_id"], "4242");

  // 2. The requeued run resumes and finishes; nothing is requeued.
  const pid_t second = start_job(root, script, 1);
  EXPECT_EQ(scenes::wait_for(second), 0) << scenes::slurp(root + "/job.out");
  EXPECT_EQ(scenes::slurp(root + "/scontrol.txt"), "requeue 4242\n");
  const auto a2 = read_json(folder + "/attempt.json");
  EXPECT_EQ(a2["state"], "finished");
  EXPECT_EQ(a2["slurm_restart"], 1);
  EXPECT_NE(scenes::slurp(folder + "/log.txt").find("# resumed at step"), std::string::npos);
  const std::string out = scenes::slurp(root + "/job.out");
  EXPECT_NE(out.find("(restart 0)"), std::string::npos) << out;
  EXPECT_NE(out.find("stopped at a checkpoint; requeueing job 4242"), std::string::npos) << out;
  EXPECT_NE(out.find("(restart 1)"), std::string::npos) << out;
  EXPECT_NE(out.find("the case finished"), std::string::npos) << out;

  // 3. Against an uninterrupted run of the same case.
  ASSERT_EQ(scenes::run_program({SUPERDEM_BINARY, "run", folder + "/input.json", "-o", root + "/reference"},
                                root + "/reference.txt"),
            0);
  EXPECT_EQ(read_json(folder + "/result.json")["final"], read_json(root + "/reference/result.json")["final"]);

  // 4. A finished case: the job exits 0 at once, without running anything.
  const pid_t third = start_job(root, script, 2);
  EXPECT_EQ(scenes::wait_for(third), 0);
  EXPECT_NE(scenes::slurp(root + "/job.out").find("the case has finished already"), std::string::npos);
  fs::remove_all(root);
}

TEST(SlurmSubmit, ExitFourFailsTheJobWithoutARequeue) {
  const std::string root = scenes::fresh_folder("slurm-exit4");
  fs::create_directories(root + "/bin");
  std::ofstream(root + "/bin/scontrol") << "#!/bin/sh\nprintf '%s\\n' \"$*\" >>" << root << "/scontrol.txt\n";
  fs::permissions(root + "/bin/scontrol", fs::perms::owner_all);
  // A packing that cannot jam in 200 steps: `superdem run` exits 4.
  const std::string folder = root + "/results/x/p";
  fs::create_directories(folder + "/slurm");
  std::ofstream(folder + "/input.json") << R"({"name": "p", "shapes": [{"name": "ball", "sphere": 1.0}],
    "bodies": [{"shape": "ball", "count": 20}], "box": {"packing_fraction": 0.1},
    "protocol": {"type": "packing"}, "steps": 200})";
  SlurmJobSpec spec;
  spec.campaign = "x";
  spec.case_id = "p";
  spec.case_folder = folder;
  spec.executable = SUPERDEM_BINARY;
  std::ofstream(folder + "/slurm/job.sbatch") << slurm_job_script(spec);
  EXPECT_EQ(scenes::wait_for(start_job(root, folder + "/slurm/job.sbatch", 0)), 4) << scenes::slurp(root + "/job.out");
  EXPECT_FALSE(fs::exists(root + "/scontrol.txt"));
  const auto a = read_json(folder + "/attempt.json");
  EXPECT_EQ(a["state"], "failed");
  EXPECT_EQ(a["exit_code"], 4);
  fs::remove_all(root);
}

}  // namespace
}  // namespace superdem
