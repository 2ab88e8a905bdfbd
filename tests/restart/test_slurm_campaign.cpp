// `superdem campaign submit --scheduler slurm` against a real Slurm: the test starts its own
// single-node cluster (munged, slurmctld, slurmd of Debian's slurm-wlm, with its own key,
// slurm.conf, state, spool and log folders and a free port pair, in a temporary folder), submits
// a two-case campaign, and lets one case hit its time limit: Slurm's warning signal makes the
// run checkpoint and stop (exit 75), the job requeues itself and the case resumes and finishes.
// Both cases must end in the state of an uninterrupted `campaign run` of the same campaign, bit
// for bit (the final checkpoint's bodies and springs, and result.json's final observation).
// The second test does the same on `--ranks 1`: the run is an `srun --mpi=pmix` step and the
// warning goes to the step's task (the MPI path; `superdem run` itself is serial today).
// Everything is torn down at the end, also on failure. Skipped (with the reason) where Slurm or
// munge is not installed or the test does not run as root (slurmd must).
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <thread>

#include "../campaign_support.hpp"
#include "campaign/slurm.hpp"
#include "io/checkpoint.hpp"

namespace superdem {
namespace {

namespace fs = std::filesystem;
using campaign_tests::campaign;
using campaign_tests::read_json;
using campaign_tests::wait_until;
using nlohmann::json;

/// Runs `f` when it goes out of scope (the test's teardown, also after a failed ASSERT).
struct AtExit {
  std::function<void()> f;
  ~AtExit() { f(); }
};

std::string find_program(const std::string& name) {
  std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  path += ":/usr/sbin:/sbin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find(':', start), path.size());
    const fs::path p = fs::path(path.substr(start, end - start)) / name;
    if (end > start && ::access(p.c_str(), X_OK) == 0) return p.string();
    start = end + 1;
  }
  return "";
}

/// A TCP port nobody listens on now (the kernel's choice for port 0).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  a.sin_port = 0;
  socklen_t n = sizeof(a);
  int port = 0;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n) == 0)
    port = ntohs(a.sin_port);
  ::close(fd);
  return port;
}

/// Runs a program to completion; its output (stdout and stderr) is returned.
std::string output_of(const std::vector<std::string>& args, const std::string& scratch, int* code = nullptr) {
  fs::remove(scratch);
  const int c = scenes::run_program(args, scratch);
  if (code) *code = c;
  return scenes::slurp(scratch);
}

/// A private single-node Slurm cluster, up for the lifetime of the object.
class SlurmCluster {
 public:
  explicit SlurmCluster(const std::string& folder) : dir_(folder) {}
  SlurmCluster(const SlurmCluster&) = delete;
  ~SlurmCluster() { stop(); }

  /// Why this machine cannot run the test ("" when it can).
  static std::string missing() {
    if (::geteuid() != 0) return "slurmd must run as root";
    for (const char* p : {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol", "scancel", "sinfo"})
      if (find_program(p).empty()) return std::string(p) + " is not installed (apt-get install slurm-wlm munge)";
    return "";
  }

  /// Starts munged, slurmctld and slurmd; returns "" when the node is idle, else what failed.
  std::string start() {
    for (const char* sub : {"munge", "state", "spool", "log"}) fs::create_directories(dir_ + "/" + sub);
    fs::permissions(dir_ + "/munge", fs::perms::owner_all, fs::perm_options::replace);
    {
      // munged wants a key of at least 32 bytes readable by its user only.
      std::ifstream random("/dev/urandom", std::ios::binary);
      std::string key(1024, '\0');
      random.read(key.data(), static_cast<std::streamsize>(key.size()));
      std::ofstream(dir_ + "/munge/key", std::ios::binary) << key;
      fs::permissions(dir_ + "/munge/key", fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
    }
    const std::string socket = dir_ + "/munge/socket";
    munged_ = scenes::spawn({find_program("munged"), "-F", "-f", "--key-file=" + dir_ + "/munge/key",
                             "--socket=" + socket, "--pid-file=" + dir_ + "/munge/pid", "--log-file=" + dir_ + "/log/munged.log",
                             "--seed-file=" + dir_ + "/munge/seed"},
                            dir_ + "/log/munged.out");
    if (!wait_until([&] { return fs::exists(socket); }, 20.0)) return "munged did not start: " + log("munged.log");

    char host[256] = {};
    ::gethostname(host, sizeof(host) - 1);
    node_ = std::string(host).substr(0, std::string(host).find('.'));
    const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
    const int ctld_port = free_port();
    int slurmd_port = free_port();
    while (slurmd_port == ctld_port) slurmd_port = free_port();
    conf_ = dir_ + "/slurm.conf";
    std::ofstream conf(conf_);
    // Why each setting: one node (this machine, on loopback); no cgroups in a sandbox, so the
    // processes are tracked by parent (proctrack/linuxproc) and not confined (task/none); no
    // accounting daemon (sacct has nothing; squeue answers); cred_expire=10 because a requeued
    // job may start again only after the old credential has expired (default 120 s: measured,
    // BeginTime = requeue + 121 s); sched_interval=2 so that the scheduler looks at the
    // requeued job soon after it becomes eligible (default 60 s); KillWait=5 for a quick
    // teardown.
    conf << "ClusterName=superdemtest\n"
         << "SlurmctldHost=" << node_ << "(127.0.0.1)\n"
         << "SlurmctldPort=" << ctld_port << "\nSlurmdPort=" << slurmd_port << "\n"
         << "AuthType=auth/munge\nCredType=cred/munge\n"
         << "AuthInfo=socket=" << socket << ",cred_expire=10\n"
         << "SlurmUser=root\nSlurmdUser=root\n"
         << "StateSaveLocation=" << dir_ << "/state\nSlurmdSpoolDir=" << dir_ << "/spool\n"
         << "SlurmctldPidFile=" << dir_ << "/slurmctld.pid\nSlurmdPidFile=" << dir_ << "/slurmd.pid\n"
         << "SlurmctldLogFile=" << dir_ << "/log/slurmctld.log\nSlurmdLogFile=" << dir_ << "/log/slurmd.log\n"
         << "SlurmctldDebug=info\nSlurmdDebug=info\n"
         << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
         << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
         << "JobCompType=jobcomp/none\nMpiDefault=none\n"
         << "SchedulerType=sched/builtin\nSchedulerParameters=sched_interval=2\n"
         << "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
         << "ReturnToService=2\nMinJobAge=600\nKillWait=5\nInactiveLimit=0\n"
         << "SlurmctldTimeout=30\nSlurmdTimeout=30\n"
         << "NodeName=" << node_ << " NodeAddr=127.0.0.1 CPUs=" << cpus << " State=UNKNOWN\n"
         << "PartitionName=superdem Nodes=" << node_ << " Default=YES MaxTime=INFINITE State=UP\n";
    conf.close();
    ::setenv("SLURM_CONF", conf_.c_str(), 1);  // for sbatch, squeue, scontrol here and in the jobs
    ctld_ = scenes::spawn({find_program("slurmctld"), "-D", "-c", "-f", conf_}, dir_ + "/log/slurmctld.out");
    slurmd_ = scenes::spawn({find_program("slurmd"), "-D", "-f", conf_}, dir_ + "/log/slurmd.out");
    const bool idle = wait_until(
        [&] {
          return output_of({find_program("sinfo"), "--noheader", "--format=%t"}, dir_ + "/sinfo.txt").rfind("idle", 0) == 0;
        },
        60.0);
    if (!idle)
      return "the node did not become idle; slurmctld.log:\n" + log("slurmctld.log") + "\nslurmd.log:\n" + log("slurmd.log");
    return "";
  }

  std::string log(const std::string& name) const { return scenes::slurp(dir_ + "/log/" + name); }

  /// Cancels every job, waits for them to go, stops the daemons, forgets SLURM_CONF, and ends
  /// whatever of the cluster is left (see kill_leftovers).
  void stop() {
    if (ctld_ > 0) {
      scenes::run_program({find_program("scancel"), "--user=root"}, dir_ + "/scancel.txt");
      // Gone means squeue answered (exit 0) with no job, not that it failed to answer.
      wait_until(
          [&] {
            int code = 1;
            const std::string jobs = output_of({find_program("squeue"), "--noheader"}, dir_ + "/squeue.txt", &code);
            return code == 0 && jobs.empty();
          },
          60.0);
    }
    for (pid_t* pid : {&slurmd_, &ctld_, &munged_}) {
      if (*pid <= 0) continue;
      ::kill(*pid, SIGTERM);
      const pid_t p = *pid;
      if (!wait_until([&] { return ::waitpid(p, nullptr, WNOHANG) == p; }, 15.0)) {
        ::kill(p, SIGKILL);
        ::waitpid(p, nullptr, 0);
      }
      *pid = 0;
    }
    ::unsetenv("SLURM_CONF");
    kill_leftovers();
  }

  /// Job processes that outlived the daemons (a slurmstepd whose slurmd was stopped before it
  /// ended its job, and its children): every process but this one whose command line,
  /// environment (SLURM_CONF, inherited from the daemons) or working folder names this test's
  /// folder, which is unique to the test process. SIGKILL, by pid.
  void kill_leftovers() const {
    const std::string mark = fs::path(dir_).parent_path().string();
    auto text = [](const fs::path& file) {
      std::string t = scenes::slurp(file.string());
      std::replace(t.begin(), t.end(), '\0', ' ');
      return t;
    };
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator("/proc", ec)) {
      const std::string name = entry.path().filename().string();
      if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
      const pid_t pid = static_cast<pid_t>(std::stol(name));
      if (pid == ::getpid()) continue;
      std::error_code e;
      const std::string cwd = fs::read_symlink(entry.path() / "cwd", e).string();
      if (text(entry.path() / "cmdline").find(mark) != std::string::npos ||
          text(entry.path() / "environ").find(mark) != std::string::npos || cwd.rfind(mark, 0) == 0)
        ::kill(pid, SIGKILL);
    }
  }

 private:
  std::string dir_, conf_, node_;
  pid_t munged_ = 0, ctld_ = 0, slurmd_ = 0;
};

/// Waits for `done` as long as `progress()` keeps changing: false after `stall` seconds without
/// a change, or after `cap` seconds in all.
bool wait_while_progressing(const std::function<bool()>& done, const std::function<std::uintmax_t()>& progress,
                            double stall, double cap) {
  using clock = std::chrono::steady_clock;
  const auto began = clock::now();
  auto changed = began;
  std::uintmax_t last = progress();
  while (!done()) {
    const auto now = clock::now();
    if (const std::uintmax_t p = progress(); p != last) {
      last = p;
      changed = now;
    }
    if (std::chrono::duration<double>(now - changed).count() > stall ||
        std::chrono::duration<double>(now - began).count() > cap)
      return done();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

/// The bodies, springs and clock of a checkpoint equal another's, bit for bit.
void expect_same_state(const std::string& got_file, const std::string& want_file) {
  const SystemState got = read_checkpoint(got_file).state, want = read_checkpoint(want_file).state;
  ASSERT_EQ(got.step, want.step);
  EXPECT_EQ(got.time, want.time);
  ASSERT_EQ(got.bodies.size(), want.bodies.size());
  for (std::size_t i = 0; i < got.bodies.size(); ++i) {
    ASSERT_EQ(got.bodies.id[i], want.bodies.id[i]);
    EXPECT_EQ(got.bodies.position[i], want.bodies.position[i]) << "body " << got.bodies.id[i];
    EXPECT_EQ(got.bodies.image[i], want.bodies.image[i]);
    EXPECT_EQ(got.bodies.orientation[i].coeffs(), want.bodies.orientation[i].coeffs());
    EXPECT_EQ(got.bodies.velocity[i], want.bodies.velocity[i]);
    EXPECT_EQ(got.bodies.angular_momentum[i], want.bodies.angular_momentum[i]);
  }
  ASSERT_EQ(got.contact_history.size(), want.contact_history.size());
  for (std::size_t k = 0; k < got.contact_history.size(); ++k)
    EXPECT_EQ(got.contact_history[k].spring, want.contact_history[k].spring);
}

/// The whole cycle on a fresh cluster, with `extra` given to `campaign submit` (`--ranks 1`).
void requeue_scenario(const std::string& name, const std::vector<std::string>& extra) {
  const auto began = std::chrono::steady_clock::now();
  const std::string root = scenes::fresh_folder(name);
  const AtExit remove_root{[&] { fs::remove_all(root); }};  // last: after the cluster has stopped
  SlurmCluster cluster(root + "/cluster");
  const std::string failure = cluster.start();
  ASSERT_EQ(failure, "");

  // Two plain runs of an elastic gas of 216 spheres (no damping, no friction: it does not cool,
  // so its speed stays what is measured first): a short one (a fraction of a second) and a
  // long one of about 90 s of stepping at the speed measured just before. Slurm sends the
  // warning at its first time-limit check (every 30 s) with at most `--signal-seconds` + 30 s
  // left: with a one-minute limit and 5 s, between 25 s and 55 s into each run, so the long case
  // is interrupted at least once even when it steps 1.6 times faster than measured (it stepped
  // 1.3 times faster here); the checkpoint takes milliseconds, well within the 5 s.
  //
  // The speed is measured under the load the job will meet: the uninterrupted reference runs
  // beside it, so two calibration runs go side by side and the slower one counts (CI measured
  // 4.3e5 steps/s from one short run alone, and the job then stepped at 1.2e5 beside the
  // reference and the other Slurm test: it needed six runs, past the deadline). A job slower
  // than measured only needs more runs: the wait below lasts as long as the case makes progress.
  const std::string defaults = R"(
    "shapes": [{"name": "ball", "sphere": 1.0}],
    "bodies": [{"shape": "ball", "count": 216}],
    "box": {"packing_fraction": 0.3},
    "initial": {"speed": 1.0, "spin": 1.0},
    "contact": {"gamma_n": 0, "gamma_t": 0, "mu": 0},
    "seed": 1)";
  std::ofstream(root + "/calibrate.json") << "{\"name\": \"calibrate\", \"steps\": 200000," << defaults << "}\n";
  const std::string calibrations[] = {root + "/calibrate0", root + "/calibrate1"};
  pid_t runs[2];
  for (int k = 0; k < 2; ++k)
    runs[k] = scenes::spawn({SUPERDEM_BINARY, "run", root + "/calibrate.json", "-o", calibrations[k]},
                            calibrations[k] + ".txt");
  double rate = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(scenes::wait_for(runs[k]), 0) << scenes::slurp(calibrations[k] + ".txt");
    rate = std::min(rate, read_json(calibrations[k] + "/result.json")["performance"]["steps_per_second"].get<double>());
  }
  const long long_steps = std::max(200000L, 1000L * std::lround(90.0 * rate / 1000.0));
  const long every = std::max(1000L, 1000L * std::lround(10.0 * rate / 1000.0));  // a checkpoint every ~10 s
  const std::string short_id = "steps3000", long_id = "steps" + std::to_string(long_steps);
  const std::string file = root + "/slurm.json";
  std::ofstream(file) << "{\"name\": \"slurm\", \"tier\": \"demo\",\n"
                      << " \"description\": \"tests/restart/test_slurm_campaign.cpp\",\n"
                      << " \"defaults\": {" << defaults << ", \"steps\": 1000, \"log_interval\": " << every
                      << ", \"checkpoint\": {\"every_steps\": " << every << ", \"keep\": 2}},\n"
                      << " \"sweep\": {\"/steps\": [3000, " << long_steps << "]}}\n";
  std::printf("[ slurm    ] %.3g steps/s here: the long case has %ld steps\n", rate, long_steps);
  std::fflush(stdout);  // before the test forks its helpers

  // The reference: the same campaign, uninterrupted, by `campaign run` (beside the jobs).
  pid_t reference = campaign_tests::spawn_campaign({"run", file, "--results", root + "/reference"}, root + "/ref.txt");
  const AtExit stop_reference{[&] {
    if (reference > 0 && ::kill(reference, SIGTERM) == 0) scenes::wait_for(reference);
  }};

  const std::string results = root + "/results";
  int code = 0;
  std::vector<std::string> submit = {SUPERDEM_BINARY, "campaign", "submit", file, "--scheduler", "slurm", "--time",
                                     "1", "--signal-seconds", "5", "--results", results};
  submit.insert(submit.end(), extra.begin(), extra.end());
  const std::string submitted = output_of(submit, root + "/submit.txt", &code);
  ASSERT_EQ(code, 0) << submitted;
  const std::string dir = results + "/slurm";
  std::map<std::string, std::string> job;
  for (const std::string& id : {short_id, long_id}) {
    const std::vector<std::string> jobs = recorded_slurm_jobs(dir + "/" + id);
    ASSERT_EQ(jobs.size(), 1u) << submitted;
    job[id] = jobs[0];
    EXPECT_NE(submitted.find(id + ": submitted as job " + jobs[0]), std::string::npos) << submitted;
    EXPECT_TRUE(fs::exists(dir + "/" + id + "/slurm/job.sbatch"));
  }
  // Submitting again while the jobs are queued or running submits nothing.
  const std::string again = output_of(submit, root + "/submit2.txt", &code);
  EXPECT_EQ(code, 0) << again;
  EXPECT_EQ(again.find("submitted as job"), std::string::npos) << again;
  EXPECT_NE(again.find("0 submitted, 2 skipped"), std::string::npos) << again;

  // The long case: interrupted by the warning, requeued (the job goes back to PENDING), resumed.
  auto state_of = [&](const std::string& id) {
    const auto states = slurm_job_states({job[id]});
    return states && states->count(job[id]) ? states->at(job[id]).state : std::string("?");
  };
  ASSERT_TRUE(wait_until([&] { return fs::exists(dir + "/" + long_id + "/attempt.json"); }, 150.0))
      << scenes::slurp(dir + "/" + long_id + "/slurm/job.out") << cluster.log("slurmctld.log");
  const std::string status_mid = output_of({SUPERDEM_BINARY, "campaign", "status", file, "--results", results}, root + "/status1.txt");
  EXPECT_NE(status_mid.find("slurm jobs:"), std::string::npos) << status_mid;
  EXPECT_NE(status_mid.find(long_id + "  job " + job[long_id] + "  "), std::string::npos) << status_mid;

  // Done, or still making progress: the long case's job.out and log grow at every restart and
  // every logged step (~10 s of stepping); two minutes without either is a failure, and so is
  // a quarter of an hour in all.
  auto progress = [&] {
    std::error_code ec;
    std::uintmax_t bytes = 0;
    for (const std::string& f : {dir + "/" + long_id + "/slurm/job.out", dir + "/" + long_id + "/log.txt"}) {
      const std::uintmax_t n = fs::file_size(f, ec);
      if (!ec) bytes += n;
    }
    return bytes;
  };
  for (const std::string& id : {short_id, long_id})
    ASSERT_TRUE(wait_while_progressing(
        [&] { return fs::exists(dir + "/" + id + "/result.json") && !slurm_job_active(state_of(id)); }, progress,
        120.0, 900.0))
        << id << ": " << state_of(id) << "\n"
        << scenes::slurp(dir + "/" + id + "/slurm/job.out") << "\nslurmctld.log:\n"
        << cluster.log("slurmctld.log");
  EXPECT_EQ(state_of(short_id), "COMPLETED");
  EXPECT_EQ(state_of(long_id), "COMPLETED");

  const std::string out = scenes::slurp(dir + "/" + long_id + "/slurm/job.out");
  EXPECT_NE(out.find("(restart 0)"), std::string::npos) << out;
  EXPECT_NE(out.find("stopped at a checkpoint; requeueing job " + job[long_id]), std::string::npos) << out;
  EXPECT_NE(out.find("(restart 1)"), std::string::npos) << out;
  EXPECT_NE(out.find("the case finished"), std::string::npos) << out;
  const bool mpi = std::find(extra.begin(), extra.end(), "--ranks") != extra.end();
  const std::string script = scenes::slurp(dir + "/" + long_id + "/slurm/job.sbatch");
  if (mpi) {
    // The warning went to the srun step's task, which checkpointed and exited 75 through srun.
    EXPECT_NE(script.find("#SBATCH --signal=TERM@5\n"), std::string::npos) << script;
    EXPECT_NE(script.find("'srun' '--mpi=pmix' '-n' '1' "), std::string::npos) << script;
    EXPECT_NE(out.find("Exited with exit code 75"), std::string::npos) << out;
  } else {
    EXPECT_NE(script.find("#SBATCH --signal=B:TERM@5\n"), std::string::npos) << script;
  }
  EXPECT_NE(scenes::slurp(dir + "/" + long_id + "/log.txt").find("# resumed at step"), std::string::npos);
  const std::string shown = output_of({find_program("scontrol"), "show", "job", job[long_id]}, root + "/show.txt");
  EXPECT_EQ(shown.find("Restarts=0"), std::string::npos) << shown;  // requeued at least once
  EXPECT_NE(shown.find("JobState=COMPLETED"), std::string::npos) << shown;
  const json attempt = read_json(dir + "/" + long_id + "/attempt.json");
  EXPECT_EQ(attempt["state"], "finished");
  EXPECT_GE(attempt["slurm_restart"].get<int>(), 1);
  EXPECT_EQ(attempt["slurm_job_id"], job[long_id]);
  // The short one ran once.
  EXPECT_EQ(scenes::slurp(dir + "/" + short_id + "/slurm/job.out").find("requeueing"), std::string::npos);

  const std::string status = output_of({SUPERDEM_BINARY, "campaign", "status", file, "--results", results}, root + "/status2.txt");
  EXPECT_NE(status.find("2/2 finished"), std::string::npos) << status;
  EXPECT_NE(status.find(long_id + "  job " + job[long_id] + "  COMPLETED [squeue]"), std::string::npos) << status;

  // Against the uninterrupted run, bit for bit.
  const int reference_code = scenes::wait_for(reference);
  reference = 0;
  ASSERT_EQ(reference_code, 0) << scenes::slurp(root + "/ref.txt");
  for (const std::string& id : {short_id, long_id}) {
    const json got = read_json(dir + "/" + id + "/result.json");
    const json want = read_json(root + "/reference/slurm/" + id + "/result.json");
    EXPECT_EQ(got["final"], want["final"]) << id;
    EXPECT_EQ(got["case_digest"], want["case_digest"]) << id;
    expect_same_state(dir + "/" + id + "/checkpoints/" + got["final_checkpoint"].get<std::string>(),
                      root + "/reference/slurm/" + id + "/checkpoints/" + want["final_checkpoint"].get<std::string>());
  }
  // Everything finished: a new submit submits nothing.
  const std::string done = output_of({SUPERDEM_BINARY, "campaign", "submit", file, "--scheduler", "slurm", "--results", results},
                                     root + "/submit3.txt", &code);
  EXPECT_EQ(code, 0);
  EXPECT_NE(done.find("0 submitted, 2 skipped (2 finished"), std::string::npos) << done;

  cluster.stop();
  std::printf("[ slurm    ] long case requeued %d time(s); whole test %.0f s; its job.out:\n%s",
              attempt["slurm_restart"].get<int>(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count(), out.c_str());
}

TEST(SlurmCampaign, ACaseThatHitsItsTimeLimitIsRequeuedAndEndsAsAnUninterruptedRun) {
  if (const std::string why = SlurmCluster::missing(); !why.empty()) GTEST_SKIP() << why;
  requeue_scenario("slurm-campaign", {});
}

TEST(SlurmCampaign, OnRanksTheStepTasksGetTheWarningAndTheCaseIsRequeuedAsWell) {
  if (const std::string why = SlurmCluster::missing(); !why.empty()) GTEST_SKIP() << why;
  requeue_scenario("slurm-campaign-ranks", {"--ranks", "1"});
}

}  // namespace
}  // namespace superdem
