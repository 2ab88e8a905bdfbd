#include "campaign/slurm.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "campaign/case_folder.hpp"
#include "campaign/runner.hpp"
#include "io/error.hpp"
#include "io/run_folder.hpp"
#include "version/version.hpp"

namespace superdem {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int exit_stopped = 75;  // `superdem run`: stopped by a signal after a checkpoint

// --- checks -------------------------------------------------------------------------------

/// Slurm names (partitions, accounts, the job name): letters, digits and `_ . -`, not starting
/// with `-` (it would read as an option).
void check_slurm_name(const std::string& value, const std::string& option) {
  if (value.empty()) throw Error(option, "must not be empty");
  if (value.size() > 128) throw Error(option, fmt::format("\"{}\" is longer than 128 characters", value));
  if (value.front() == '-') throw Error(option, fmt::format("\"{}\" must not start with '-'", value));
  for (const char c : value)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.' && c != '-')
      throw Error(option, fmt::format("\"{}\" has the character '{}'; only letters, digits and _ . - are allowed",
                                      value, c));
}

/// Paths that go into the script: absolute, and only letters, digits and `/ . _ + , = @ ~ -`.
/// No blank (an #SBATCH line ends at it), no quote or `$` (shell syntax, even if every value is
/// quoted), no `%` or `\` (Slurm's file name patterns in --output).
void check_path(const std::string& path, const std::string& what) {
  if (path.empty() || path.front() != '/') throw Error(what, fmt::format("\"{}\" is not an absolute path", path));
  for (const char c : path)
    if (!std::isalnum(static_cast<unsigned char>(c)) && !std::strchr("/._+,=@~-", c))
      throw Error(what, fmt::format("\"{}\" has the character '{}'; paths in a batch script may have only letters, "
                                    "digits and / . _ + , = @ ~ -",
                                    path, c == '\n' ? ' ' : c));
}

bool all_digits(const std::string& s) {
  return !s.empty() && s.size() <= 9 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::vector<std::string> split(const std::string& s, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(s);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!s.empty() && s.back() == separator) parts.emplace_back();
  return parts;
}

// --- processes ------------------------------------------------------------------------------

struct Captured {
  int code = 0;  ///< exit code; 127 when it could not be started, 128 + signal when killed
  std::string out;
  std::string err;
};

/// Runs `args` (args[0] looked up on PATH) by fork + execvp in `folder` (the caller's when
/// empty), stdin /dev/null, and returns its exit code, stdout and stderr.
Captured run_captured(const std::vector<std::string>& args, const std::string& folder = "") {
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) throw Error(args[0], std::string("pipe: ") + std::strerror(errno));
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    throw Error(args[0], std::string("pipe: ") + std::strerror(errno));
  }
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(args[0], std::string("cannot fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Only async-signal-safe calls from here to exec.
    if (!folder.empty() && ::chdir(folder.c_str()) != 0) _exit(126);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, 0);
    ::dup2(out_pipe[1], 1);
    ::dup2(err_pipe[1], 2);
    ::execvp(argv[0], argv.data());
    _exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  Captured c;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&c.out, &c.err};
  int open_pipes = 2;
  while (open_pipes > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buffer[4096];
      const ssize_t n = ::read(fds[k].fd, buffer, sizeof(buffer));
      if (n > 0) {
        sinks[k]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[k].fd);
        fds[k].fd = -1;
        --open_pipes;
      }
    }
  }
  for (const pollfd& f : fds)
    if (f.fd >= 0) ::close(f.fd);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error(args[0], std::string("waitpid: ") + std::strerror(errno));
  c.code = WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  return c;
}

/// The first line of a program's message, for error reports.
std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  line.erase(line.find_last_not_of(" \r\t") + 1);
  return line;
}

/// Whether `program` can be started: an existing executable path, or a name found on PATH.
bool on_path(const std::string& program) {
  if (program.find('/') != std::string::npos) return ::access(program.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  for (const std::string& dir : split(path ? path : "", ':'))
    if (!dir.empty() && ::access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  return false;
}

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("/proc/self/exe", "cannot find the superdem executable: " + ec.message());
  return p.string();
}

std::string iso_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::string absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

std::string jobs_file(const std::string& case_folder) { return case_folder + "/slurm/jobs.json"; }

}  // namespace

// --- options --------------------------------------------------------------------------------

std::optional<long> slurm_time_seconds(const std::string& time) {
  std::string lower = time;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "infinite" || lower == "unlimited") return std::nullopt;
  const auto bad = [&] {
    return Error("--time", fmt::format("\"{}\" is not a Slurm time limit (minutes, M:S, H:M:S, D-H, D-H:M, D-H:M:S, "
                                       "or infinite)",
                                       time));
  };
  long days = 0;
  std::string rest = time;
  const std::size_t dash = time.find('-');
  if (dash != std::string::npos) {
    if (!all_digits(time.substr(0, dash))) throw bad();
    days = std::stol(time.substr(0, dash));
    rest = time.substr(dash + 1);
  }
  const std::vector<std::string> parts = split(rest, ':');
  if (parts.empty() || parts.size() > 3) throw bad();
  for (const std::string& p : parts)
    if (!all_digits(p)) throw bad();
  std::vector<long> v;
  for (const std::string& p : parts) v.push_back(std::stol(p));
  long seconds = 0;
  if (dash != std::string::npos) {
    // D-H, D-H:M, D-H:M:S
    seconds = v[0] * 3600 + (v.size() > 1 ? v[1] * 60 : 0) + (v.size() > 2 ? v[2] : 0);
  } else if (v.size() == 1) {
    seconds = v[0] * 60;  // minutes
  } else if (v.size() == 2) {
    seconds = v[0] * 60 + v[1];  // M:S
  } else {
    seconds = v[0] * 3600 + v[1] * 60 + v[2];  // H:M:S
  }
  seconds += days * 86400;
  if (seconds <= 0) throw Error("--time", fmt::format("\"{}\" is no time at all", time));
  return seconds;
}

void check_slurm_options(const SlurmOptions& o) {
  if (!o.partition.empty()) check_slurm_name(o.partition, "--partition");
  if (!o.account.empty()) check_slurm_name(o.account, "--account");
  if (o.ranks < 0) throw Error("--ranks", fmt::format("{} is negative", o.ranks));
  if (o.max_requeues < 0) throw Error("--max-requeues", fmt::format("{} is negative", o.max_requeues));
  // Slurm takes the warning's offset up to 65535 s (a 16-bit field).
  if (o.signal_seconds < 1 || o.signal_seconds > 65535)
    throw Error("--signal-seconds", fmt::format("{} is not between 1 and 65535", o.signal_seconds));
  if (!o.time.empty()) {
    if (const auto limit = slurm_time_seconds(o.time); limit && *limit <= o.signal_seconds)
      throw Error("--signal-seconds",
                  fmt::format("{} s before the time limit is not within --time {} ({} s): the job would be warned "
                              "before it starts",
                              o.signal_seconds, o.time, *limit));
  }
  check_path(absolute(o.results_root), "--results");
  if (!o.executable.empty()) check_path(o.executable, "the superdem executable");
  check_slurm_name(o.srun_mpi, "--srun-mpi");
}

std::string sh_quote(const std::string& value) {
  std::string out = "'";
  for (const char c : value) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

// --- the script -----------------------------------------------------------------------------

std::string slurm_job_script(const SlurmJobSpec& spec) {
  const SlurmOptions& o = spec.options;
  // Checked again here: the script is only ever made of checked values.
  check_case_id(spec.campaign, "the campaign name");
  check_case_id(spec.case_id, "the case id");
  check_path(spec.case_folder, "the case folder");
  check_path(spec.executable, "the superdem executable");
  check_slurm_name(o.srun_mpi, "--srun-mpi");
  if (!o.partition.empty()) check_slurm_name(o.partition, "--partition");
  if (!o.account.empty()) check_slurm_name(o.account, "--account");
  if (!o.time.empty()) slurm_time_seconds(o.time);

  const std::string& folder = spec.case_folder;
  std::vector<std::string> command;
  const bool mpi = o.ranks > 0;
  if (mpi) command = {"srun", "--mpi=" + o.srun_mpi, "-n", std::to_string(o.ranks)};
  for (const std::string& a : {spec.executable, std::string("run"), folder + "/input.json", std::string("-o"), folder})
    command.push_back(a);
  std::vector<std::string> quoted;
  for (const std::string& a : command) quoted.push_back(sh_quote(a));

  std::string s;
  s += "#!/bin/sh\n";
  // #SBATCH lines are read by sbatch, not by the shell; their values are checked names and
  // paths without blanks or quotes, so they need no quoting.
  s += fmt::format("#SBATCH --job-name={}.{}\n", spec.campaign, spec.case_id);
  s += fmt::format("#SBATCH --chdir={}\n", folder);
  s += fmt::format("#SBATCH --output={}/slurm/job.out\n", folder);
  s += "#SBATCH --open-mode=append\n";
  s += "#SBATCH --requeue\n";
  // Serial: the warning goes to this shell (B:), which forwards it to its child, the run. MPI:
  // to the tasks of the srun step themselves (see slurm.hpp: srun would kill them on a TERM).
  s += fmt::format("#SBATCH --signal={}TERM@{}\n", mpi ? "" : "B:", o.signal_seconds);
  s += fmt::format("#SBATCH --ntasks={}\n", std::max(o.ranks, 1));
  if (!o.time.empty()) s += fmt::format("#SBATCH --time={}\n", o.time);
  if (!o.partition.empty()) s += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.account.empty()) s += fmt::format("#SBATCH --account={}\n", o.account);
  s += fmt::format(
      "#\n"
      "# Written by `superdem campaign submit` (superdem {}) for case {} of campaign {};\n"
      "# submit rewrites it. Slurm sends TERM {} s before the time limit {};\n"
      "# the run writes a checkpoint and exits 75; the shell then requeues the job, which Slurm\n"
      "# starts again (same job id) once the old run's credential has expired (AuthInfo\n"
      "# cred_expire, 120 s by default), and the run resumes from its checkpoint. Exit 0: the\n"
      "# case finished. Any other exit fails the job: 4, the protocol needs more steps than the\n"
      "# case allows (raise \"steps\" and submit again); 2, bad input; 3, internal error; 75\n"
      "# after {} restarts.\n\n",
      code_version(), spec.case_id, spec.campaign, o.signal_seconds,
      mpi ? "to the tasks of the srun step" : "to this shell, which forwards it to the run", o.max_requeues);
  s += fmt::format("folder={}\n", sh_quote(folder));
  s += "restart=${SLURM_RESTART_COUNT:-0}\n";
  s += "say() {\n"
       "  printf '# superdem slurm job %s (restart %s) %s: %s\\n' \"${SLURM_JOB_ID:-none}\" \"$restart\" \\\n"
       "    \"$(date -u +%Y-%m-%dT%H:%M:%SZ)\" \"$*\"\n"
       "}\n";
  s += "cd \"$folder\" || exit 1\n";
  s += "if [ -e result.json ]; then\n"
       "  say \"the case has finished already\"\n"
       "  exit 0\n"
       "fi\n";
  // The folder's lock, as `campaign run` takes it (case_folder.hpp): held by this shell and
  // inherited by the run, so `campaign run` and `campaign status` see the case as running, and
  // two jobs (or a job and a local run) never run one case at once.
  s += "exec 9<>lock\n"
       "if command -v flock >/dev/null 2>&1 && ! flock -n 9; then\n"
       "  say \"another process (pid $(cat lock)) runs this case; this job fails\"\n"
       "  exit 1\n"
       "fi\n";
  s += "started=$(date +%s)\n";
  s += "attempt() {  # state exit_code detail: attempt.json, as `campaign run` writes it\n"
       "  printf '{\"state\": \"%s\", \"exit_code\": %s, \"detail\": \"%s\", \"started\": %s, \"ended\": %s, "
       "\"slurm_job_id\": \"%s\", \"slurm_restart\": %s}\\n' \\\n"
       "    \"$1\" \"$2\" \"$3\" \"$started\" \"$(date +%s)\" \"${SLURM_JOB_ID:-}\" \"$restart\" >attempt.json.partial &&\n"
       "    mv -f attempt.json.partial attempt.json\n"
       "}\n";
  if (mpi)
    s += "# Open MPI refuses root unless told (containers, CI machines).\n"
         "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1\n"
         "export OMPI_ALLOW_RUN_AS_ROOT OMPI_ALLOW_RUN_AS_ROOT_CONFIRM\n";
  s += "pid=\n"
       "caught=0\n";
  if (mpi)
    s += "# The tasks get Slurm's TERM themselves; this shell only outlives it (to requeue).\n"
         "trap 'caught=$((caught + 1))' TERM\n";
  else
    s += "trap 'caught=$((caught + 1)); [ -z \"$pid\" ] || kill -TERM \"$pid\" 2>/dev/null' TERM\n";
  std::string shown;
  for (const std::string& q : quoted) shown += (shown.empty() ? "" : " ") + q;
  s += "say \"starting the run on $(hostname)\"\n";
  s += shown + " &\n";
  s += "pid=$!\n"
       "echo \"$pid\" >lock\n";
  if (!mpi) s += "[ \"$caught\" = 0 ] || kill -TERM \"$pid\" 2>/dev/null  # TERM came before the run started\n";
  // A trapped signal interrupts `wait` (status > 128) while the run goes on: wait again. A
  // second wait that answers 127 means the run had ended (and been waited for) just before the
  // signal: the status already read is its exit code.
  s += "status=\n"
       "while :; do\n"
       "  before=$caught\n"
       "  wait \"$pid\"\n"
       "  code=$?\n"
       "  if [ \"$code\" = 127 ] && [ -n \"$status\" ]; then break; fi\n"
       "  status=$code\n"
       "  [ \"$caught\" != \"$before\" ] || break\n"
       "done\n";
  s += fmt::format(
      "case \"$status\" in\n"
      "  0)\n"
      "    if [ ! -e result.json ]; then\n"
      "      attempt failed 0 \"exit 0 but no result.json\"\n"
      "      say \"the run exited 0 without result.json; the job fails\"\n"
      "      exit 1\n"
      "    fi\n"
      "    attempt finished 0 \"exit 0\"\n"
      "    say \"the case finished\"\n"
      "    exit 0 ;;\n"
      "  {stopped})\n"
      "    attempt interrupted {stopped} \"stopped by a signal after a checkpoint (exit {stopped})\"\n"
      "    if [ \"$restart\" -ge {max} ]; then\n"
      "      say \"stopped at a checkpoint after {max} restarts; not requeued: submit the campaign again to go on\"\n"
      "      exit {stopped}\n"
      "    fi\n"
      "    say \"stopped at a checkpoint; requeueing job $SLURM_JOB_ID\"\n"
      "    if ! scontrol requeue \"$SLURM_JOB_ID\"; then\n"
      "      say \"scontrol requeue failed: submit the campaign again to go on\"\n"
      "      exit {stopped}\n"
      "    fi\n"
      "    exit 0 ;;\n"
      "  4)\n"
      "    attempt failed 4 \"exit 4 (the protocol needs more steps than the case allows: raise steps)\"\n"
      "    say \"the protocol has not finished within the case's steps: raise steps and submit again\"\n"
      "    exit 4 ;;\n"
      "  *)\n"
      "    attempt failed \"$status\" \"exit $status\"\n"
      "    say \"the run failed (exit $status)\"\n"
      "    exit \"$status\" ;;\n"
      "esac\n",
      fmt::arg("stopped", exit_stopped), fmt::arg("max", o.max_requeues));
  return s;
}

// --- jobs -----------------------------------------------------------------------------------

std::vector<std::string> recorded_slurm_jobs(const std::string& case_folder) {
  std::vector<std::string> ids;
  std::ifstream in(jobs_file(case_folder));
  if (!in) return ids;
  try {
    const json j = json::parse(in);
    for (const json& job : j.at("jobs")) ids.push_back(job.at("job_id").get<std::string>());
  } catch (const json::exception&) {
    // Damaged: no information (submit rewrites it).
  }
  return ids;
}

bool slurm_job_active(const std::string& state) {
  static const std::set<std::string> active = {"PENDING",    "RUNNING",    "REQUEUED",  "REQUEUE_HOLD", "REQUEUE_FED",
                                               "CONFIGURING", "COMPLETING", "SUSPENDED", "RESIZING",     "SIGNALING",
                                               "STAGE_OUT",  "STOPPED",    "RESV_DEL_HOLD"};
  return active.count(state) > 0;
}

std::optional<std::map<std::string, SlurmJobState>> slurm_job_states(const std::vector<std::string>& job_ids) {
  std::map<std::string, SlurmJobState> states;
  if (job_ids.empty()) return states;
  if (!on_path("squeue")) return std::nullopt;
  std::string list;
  for (const std::string& id : job_ids) list += (list.empty() ? "" : ",") + id;
  // squeue answers for the jobs slurmctld still holds (MinJobAge after they end); it exits 1
  // when none of them is known, which is an answer too.
  const Captured q = run_captured({"squeue", "--noheader", "--states=all", "--jobs=" + list, "--format=%i|%T|%r"});
  if (q.code == 127) return std::nullopt;
  std::istringstream lines(q.out);
  std::string line;
  const std::set<std::string> wanted(job_ids.begin(), job_ids.end());
  while (std::getline(lines, line)) {
    const std::vector<std::string> f = split(line, '|');
    if (f.size() >= 3 && wanted.count(f[0])) states[f[0]] = {f[1], f[2], "squeue"};
  }
  std::string missing;
  for (const std::string& id : job_ids)
    if (!states.count(id)) missing += (missing.empty() ? "" : ",") + id;
  if (!missing.empty() && on_path("sacct")) {
    // Without accounting storage sacct says so and lists nothing: those jobs stay unknown.
    const Captured a =
        run_captured({"sacct", "--noheader", "--parsable2", "--jobs=" + missing, "--format=JobID,State,ExitCode"});
    std::istringstream acct(a.out);
    while (std::getline(acct, line)) {
      const std::vector<std::string> f = split(line, '|');
      if (f.size() >= 3 && wanted.count(f[0]) && !states.count(f[0])) {
        std::string state = f[1].substr(0, f[1].find(' '));  // "CANCELLED by 0"
        states[f[0]] = {state, "exit " + f[2], "sacct"};
      }
    }
  }
  return states;
}

// --- submit ---------------------------------------------------------------------------------

int submit_campaign(const Campaign& campaign, const SlurmOptions& given, std::FILE* out) {
  SlurmOptions options = given;
  options.executable = options.executable.empty() ? self_executable() : absolute(options.executable);
  check_slurm_options(options);
  check_case_id(campaign.name, "the campaign name");
  const std::string root = absolute(campaign_folder(campaign, options.results_root));
  check_path(root, "--results");
  if (!options.dry_run && !on_path("sbatch"))
    throw Error("--scheduler slurm", "sbatch is not on PATH: submit from a machine of the Slurm cluster");

  // Every script is made (and so every value checked) before anything is written or submitted.
  struct Plan {
    const CampaignCase* c;
    std::string folder;
    std::string script;
  };
  std::vector<Plan> plans;
  for (const CampaignCase& c : campaign.cases) {
    const std::string folder = root + "/" + c.id;
    plans.push_back({&c, folder, slurm_job_script({campaign.name, c.id, folder, options.executable, options})});
  }

  // The scheduler's view of the jobs already submitted for these cases.
  std::vector<std::string> recorded;
  std::map<std::string, std::string> newest;  // case id -> its newest job
  for (const Plan& p : plans) {
    const std::vector<std::string> ids = recorded_slurm_jobs(p.folder);
    if (ids.empty()) continue;
    newest[p.c->id] = ids.back();
    recorded.push_back(ids.back());
  }
  const auto states = slurm_job_states(recorded);

  fmt::print(out, "campaign {} ({} tier, {}): {} cases in {}; Slurm jobs{}{}, TERM {} s before the time limit, {}{}\n",
             campaign.name, tier_name(campaign.tier), campaign.file, campaign.cases.size(), root,
             options.partition.empty() ? "" : " in partition " + options.partition,
             options.time.empty() ? " (the partition's time limit)" : " of --time " + options.time,
             options.signal_seconds,
             options.ranks > 0 ? fmt::format("srun --mpi={} -n {} each", options.srun_mpi, options.ranks)
                               : std::string("1 task each"),
             options.dry_run ? "; dry run: nothing is written or submitted" : "");
  if (!options.dry_run) {
    fs::create_directories(root);
    write_file_atomically(root + "/campaign.json", campaign_index(campaign).dump(2) + "\n");
  }
  std::size_t submitted = 0, finished = 0, running = 0, queued = 0, failed = 0;
  for (const Plan& p : plans) {
    const CampaignCase& c = *p.c;
    const RunFolder run(p.folder);
    if (fs::exists(run.file("result.json"))) {
      ++finished;
      fmt::print(out, "  {}: finished, skipped\n", c.id);
      continue;
    }
    if (const auto pid = lock_holder(p.folder)) {
      ++running;
      fmt::print(out, "  {}: running now (pid {}), skipped\n", c.id, *pid);
      continue;
    }
    if (auto it = newest.find(c.id); it != newest.end() && states) {
      if (auto st = states->find(it->second); st != states->end() && slurm_job_active(st->second.state)) {
        ++queued;
        fmt::print(out, "  {}: job {} is {}, skipped\n", c.id, it->second, st->second.state);
        continue;
      }
    }
    const std::string script_file = p.folder + "/slurm/job.sbatch";
    const std::vector<std::string> sbatch = {"sbatch", "--parsable", script_file};
    if (options.dry_run) {
      fmt::print(out, "  {}: would write {} and run: {}\n", c.id, script_file, fmt::join(sbatch, " "));
      std::istringstream lines(p.script);
      std::string line;
      while (std::getline(lines, line)) fmt::print(out, "    | {}\n", line);
      ++submitted;
      continue;
    }
    fs::create_directories(p.folder + "/slurm");
    write_file_atomically(run.file("input.json"), c.case_json.dump(2) + "\n");
    fs::remove(run.file("attempt.json"));  // as `campaign run` before a launch: the job writes its own
    write_file_atomically(script_file, p.script);
    fs::permissions(script_file, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add);
    const Captured r = run_captured(sbatch, p.folder);
    std::string job_id = first_line(r.out);
    job_id = job_id.substr(0, job_id.find(';'));  // --parsable: "id" or "id;cluster"
    if (r.code != 0 || !all_digits(job_id)) {
      ++failed;
      fmt::print(out, "  {}: sbatch FAILED (exit {}): {}\n", c.id, r.code,
                 first_line(r.err.empty() ? r.out : r.err));
      continue;
    }
    json jobs = {{"jobs", json::array()}};
    if (std::ifstream in(jobs_file(p.folder)); in) {
      try {
        jobs = json::parse(in);
        if (!jobs.is_object() || !jobs.contains("jobs") || !jobs["jobs"].is_array()) jobs = {{"jobs", json::array()}};
      } catch (const json::exception&) {
        jobs = {{"jobs", json::array()}};
      }
    }
    jobs["jobs"].push_back({{"job_id", job_id},
                            {"submitted", iso_now()},
                            {"script", "slurm/job.sbatch"},
                            {"partition", options.partition},
                            {"time", options.time},
                            {"account", options.account},
                            {"ranks", options.ranks},
                            {"signal_seconds", options.signal_seconds}});
    write_file_atomically(jobs_file(p.folder), jobs.dump(2) + "\n");
    ++submitted;
    fmt::print(out, "  {}: submitted as job {} ({})\n", c.id, job_id, script_file);
  }
  fmt::print(out, "campaign {}: {} {}, {} skipped ({} finished, {} running, {} queued){}; `superdem campaign status {}` "
                  "follows them\n",
             campaign.name, submitted, options.dry_run ? "to submit" : "submitted", finished + running + queued,
             finished, running, queued, failed ? fmt::format(", {} sbatch FAILED", failed) : "", campaign.file);
  return failed ? campaign_exit_failed : 0;
}

// --- status ---------------------------------------------------------------------------------

void print_slurm_status(const Campaign& campaign, const std::string& results_root, std::FILE* out) {
  const std::string root = campaign_folder(campaign, results_root);
  std::vector<std::pair<std::string, std::string>> cases;  // id, newest job
  std::vector<std::string> ids;
  std::size_t width = 0;
  for (const CampaignCase& c : campaign.cases) {
    const std::vector<std::string> jobs = recorded_slurm_jobs(root + "/" + c.id);
    if (jobs.empty()) continue;
    cases.emplace_back(c.id, jobs.back());
    ids.push_back(jobs.back());
    width = std::max(width, c.id.size());
  }
  if (cases.empty()) return;
  const auto states = slurm_job_states(ids);
  if (!states) {
    fmt::print(out, "slurm jobs: {} case(s) have jobs (slurm/jobs.json) but squeue is not on PATH here; the states "
                    "above are the folders'\n",
               cases.size());
    return;
  }
  fmt::print(out, "slurm jobs:\n");
  for (const auto& [id, job] : cases) {
    std::string line = fmt::format("  {:<{}}  job {}  ", id, width, job);
    if (auto it = states->find(job); it != states->end()) {
      line += it->second.state;
      if (!it->second.reason.empty() && it->second.reason != "None") line += " (" + it->second.reason + ")";
      line += " [" + it->second.source + "]";
    } else {
      line += "ended (no longer known to squeue, and sacct has no record of it)";
    }
    fmt::print(out, "{}\n", line);
  }
}

}  // namespace superdem
