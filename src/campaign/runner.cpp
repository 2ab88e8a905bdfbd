#include "campaign/runner.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "campaign/case_folder.hpp"
#include "campaign/progress_display.hpp"
#include "io/error.hpp"
#include "io/run_folder.hpp"

extern char** environ;

namespace superdem {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

volatile std::sig_atomic_t stop_signal = 0;
extern "C" void on_stop_signal(int signal) { stop_signal = signal; }

constexpr int exit_stopped = 75;  // `superdem run`: stopped by a signal after a checkpoint

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}
double steady_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("/proc/self/exe", "cannot find the superdem executable: " + ec.message());
  return p.string();
}

std::string iso_time(double unix_seconds) {
  const std::time_t t = static_cast<std::time_t>(unix_seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof(buffer), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

/// The environment of a case process: this one's, plus (under mpirun) Open MPI's permission to
/// run as root, which containers and CI machines need.
std::vector<std::string> case_environment(bool mpi) {
  std::vector<std::string> env;
  const std::set<std::string> replaced = {"OMPI_ALLOW_RUN_AS_ROOT", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM"};
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    if (mpi && replaced.count(entry.substr(0, entry.find('=')))) continue;
    env.push_back(entry);
  }
  if (mpi) {
    env.push_back("OMPI_ALLOW_RUN_AS_ROOT=1");
    env.push_back("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1");
  }
  return env;
}

std::vector<char*> c_strings(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (std::string& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

/// The signal that asks a case process to checkpoint and stop (exit 75). `superdem run` takes
/// SIGTERM, SIGINT and SIGUSR1; mpirun forwards SIGUSR1 to its ranks and then passes on their
/// exit code 75, while on SIGTERM it forwards the signal but exits 1 itself (Open MPI 4.1,
/// measured), which would read as a failure.
int stop_signal_for(const RunnerOptions& options) { return options.ranks > 0 ? SIGUSR1 : SIGTERM; }

/// fork + execvpe: no shell ever sees the arguments. The child's stdout and stderr go to
/// `output_fd`, stdin is /dev/null, the case lock is inherited, and the child is sent
/// `death_signal` when the runner dies (it then checkpoints and exits 75).
pid_t launch(std::vector<std::string> argv, std::vector<std::string> env, int lock_fd, int output_fd, int death_signal) {
  std::vector<char*> args = c_strings(argv);
  std::vector<char*> envp = c_strings(env);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw Error(argv.front(), std::string("cannot fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Only async-signal-safe calls from here to exec.
    ::prctl(PR_SET_PDEATHSIG, death_signal);
    if (getppid() != parent) _exit(exit_stopped);  // the runner died before prctl took effect
    const int null_fd = ::open("/dev/null", O_RDONLY);
    if (null_fd >= 0) ::dup2(null_fd, 0);
    ::dup2(output_fd, 1);
    ::dup2(output_fd, 2);
    ::fcntl(lock_fd, F_SETFD, 0);  // clear close-on-exec: the case process holds the lock
    ::execvpe(args[0], args.data(), envp.data());
    const char message[] = "superdem campaign: cannot execute the case command\n";
    [[maybe_unused]] const ssize_t n = ::write(2, message, sizeof(message) - 1);
    _exit(127);
  }
  return pid;
}

struct Ending {
  CaseState state;
  std::string detail;
};

/// How a case process ended. A signal from outside (SIGKILL: a user, the OOM killer; SIGTERM,
/// SIGINT, SIGHUP) interrupts a case, which resumes from its checkpoint on the next run; a
/// crash (SIGSEGV, SIGABRT, ...) or an error exit is a failure.
Ending classify(int status, const std::string& folder) {
  if (WIFEXITED(status)) {
    const int code = WEXITSTATUS(status);
    if (code == 0) {
      if (fs::exists(RunFolder(folder).file("result.json"))) return {CaseState::finished, "exit 0"};
      return {CaseState::failed, "exit 0 but no result.json"};
    }
    if (code == exit_stopped) return {CaseState::interrupted, "stopped by a signal after a checkpoint (exit 75)"};
    // 4: the protocol did not finish within the case's `steps`; a checkpoint is written, so
    // raising `steps` in the campaign lets the next run go on (the digest leaves `steps` out).
    const char* meaning = code == 2   ? " (bad input)"
                          : code == 3 ? " (internal error)"
                          : code == 4 ? " (the protocol needs more steps than the case allows: raise \"steps\")"
                          : code == 5 ? " (the runtime guard stopped an unsound run; see the log for the safe dt)"
                          : code == 127 ? " (could not start)"
                                        : "";
    return {CaseState::failed, fmt::format("exit {}{}", code, meaning)};
  }
  const int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  const char* name = sigabbrev_np(sig);
  const std::string detail = fmt::format("killed by signal {} (SIG{})", sig, name ? name : "?");
  if (sig == SIGKILL || sig == SIGTERM || sig == SIGINT || sig == SIGHUP) return {CaseState::interrupted, detail};
  return {CaseState::failed, detail};
}

struct RunningCase {
  std::size_t index = 0;
  pid_t pid = 0;
  CaseLock lock;
  double started = 0.0;  ///< unix seconds
  std::optional<std::pair<double, std::int64_t>> first_sample;  ///< (steady seconds, step)
};

std::size_t id_width(const Campaign& campaign) {
  std::size_t w = 0;
  for (const CampaignCase& c : campaign.cases) w = std::max(w, c.id.size());
  return w;
}

std::optional<std::int64_t> newest_checkpoint_step(const std::string& folder) {
  const std::vector<std::string> files = RunFolder(folder).checkpoints();
  if (files.empty()) return std::nullopt;
  const std::string stem = fs::path(files.front()).stem().string();
  return std::stoll(stem.substr(stem.find('_') + 1));
}

}  // namespace

std::string campaign_folder(const Campaign& campaign, const std::string& results_root) {
  return (fs::path(results_root) / campaign.name).lexically_normal().string();
}

std::vector<std::string> case_command(const RunnerOptions& options, const std::string& executable,
                                      const std::string& case_folder) {
  const std::string folder = fs::absolute(case_folder).lexically_normal().string();
  std::vector<std::string> argv;
  if (options.ranks > 0) argv = {options.mpirun, "-n", std::to_string(options.ranks), "--oversubscribe"};
  for (const std::string& a : {executable, std::string("run"), folder + "/input.json", std::string("-o"), folder})
    argv.push_back(a);
  return argv;
}

int run_campaign(const Campaign& campaign, const RunnerOptions& options, std::FILE* out) {
  if (options.jobs < 1) throw Error("--jobs", "at least 1");
  const std::string root = campaign_folder(campaign, options.results_root);
  const std::string executable = options.executable.empty() ? self_executable() : options.executable;
  const std::size_t n = campaign.cases.size();
  const std::size_t width = id_width(campaign);

  std::vector<std::string> folder(n);
  std::vector<CaseState> state(n, CaseState::pending);
  std::vector<double> fraction(n, 0.0);
  std::deque<std::size_t> queue;
  std::vector<std::string> changed;
  for (std::size_t i = 0; i < n; ++i) {
    folder[i] = root + "/" + campaign.cases[i].id;
    if (fs::exists(RunFolder(folder[i]).file("result.json"))) {
      state[i] = CaseState::finished;
      fraction[i] = 1.0;
      // A finished case is never redone; say so when the campaign now describes it differently.
      std::ifstream in(RunFolder(folder[i]).file("input.json"));
      try {
        if (in && json::parse(in) != campaign.cases[i].case_json) changed.push_back(campaign.cases[i].id);
      } catch (const json::exception&) {
      }
    } else {
      queue.push_back(i);
      fraction[i] = read_case_progress(folder[i]).fraction.value_or(0.0);
    }
  }
  fs::create_directories(root);
  write_file_atomically(root + "/campaign.json", campaign_index(campaign).dump(2) + "\n");

  const bool terminal = ::isatty(fileno(out));
  const double interval = options.progress_interval > 0 ? options.progress_interval : terminal ? 2.0 : 30.0;
  ProgressDisplay display(out, terminal, interval);
  display.event(fmt::format("campaign {} ({} tier, {}): {} cases in {}; {} finished already, {} to run, {} at once{}",
                            campaign.name, tier_name(campaign.tier), campaign.file, n, root, n - queue.size(),
                            queue.size(), options.jobs,
                            options.ranks > 0 ? fmt::format(" on {} MPI ranks each", options.ranks) : ""));
  if (!changed.empty())
    display.event(fmt::format("note: {} finished case(s) ran from another case than the campaign gives now ({}); "
                              "delete a case's folder to run it again",
                              changed.size(), fmt::join(changed, ", ")));

  stop_signal = 0;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  struct sigaction previous[3];
  const int stop_signals[3] = {SIGINT, SIGTERM, SIGHUP};
  for (int k = 0; k < 3; ++k) sigaction(stop_signals[k], &action, &previous[k]);

  std::vector<RunningCase> running;
  std::set<std::size_t> waiting;        // held by another process
  std::set<std::size_t> waiting_told;
  std::size_t run_now = 0;
  bool forwarded = false;
  const double campaign_started = steady_now();
  std::optional<std::pair<double, double>> first_total;  // (steady seconds, fraction)

  auto reap = [&] {
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t done = ::waitpid(it->pid, &status, WNOHANG);
      if (done == 0 || (done < 0 && errno == EINTR)) {
        ++it;
        continue;
      }
      const std::size_t i = it->index;
      const CampaignCase& c = campaign.cases[i];
      const Ending ending = done < 0 ? Ending{CaseState::failed, "lost the case process"} : classify(status, folder[i]);
      const double ended = unix_now();
      json attempt = {{"state", state_name(ending.state)},
                      {"detail", ending.detail},
                      {"started", it->started},
                      {"ended", ended},
                      {"command", case_command(options, executable, folder[i])}};
      if (WIFEXITED(status)) attempt["exit_code"] = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) attempt["signal"] = WTERMSIG(status);
      // Written while the lock is still held, so `status` never sees the case stopped without it.
      write_file_atomically(RunFolder(folder[i]).file("attempt.json"), attempt.dump(2) + "\n");
      state[i] = ending.state;
      const std::string took = format_duration(ended - it->started);
      if (ending.state == CaseState::finished) {
        fraction[i] = 1.0;
        display.event(fmt::format("finished {} in {}", c.id, took));
      } else if (ending.state == CaseState::interrupted) {
        const auto step = newest_checkpoint_step(folder[i]);
        display.event(fmt::format("interrupted {} after {}: {}; {}", c.id, took, ending.detail,
                                  step ? fmt::format("the next run resumes it from its checkpoint at step {}", *step)
                                       : std::string("it has no checkpoint yet: the next run starts it afresh")));
      } else {
        std::string text = fmt::format("FAILED {} after {}: {}; the last lines of {}:", c.id, took, ending.detail,
                                       RunFolder(folder[i]).file("output.txt"));
        for (const std::string& line : last_lines(RunFolder(folder[i]).file("output.txt"), options.failure_lines))
          text += "\n    | " + line;
        display.event(text);
      }
      it = running.erase(it);  // releases the runner's copy of the lock
    }
  };

  auto start_cases = [&] {
    waiting.clear();
    for (auto it = queue.begin(); it != queue.end() && running.size() < static_cast<std::size_t>(options.jobs);) {
      const std::size_t i = *it;
      const CampaignCase& c = campaign.cases[i];
      std::optional<CaseLock> lock = CaseLock::try_acquire(folder[i]);
      if (!lock) {
        waiting.insert(i);
        if (waiting_told.insert(i).second)
          display.event(fmt::format("waiting for {}: another process (pid {}) is running it", c.id,
                                    lock_holder(folder[i]).value_or(0)));
        ++it;
        continue;
      }
      const RunFolder run(folder[i]);
      if (fs::exists(run.file("result.json"))) {
        state[i] = CaseState::finished;
        fraction[i] = 1.0;
        display.event(fmt::format("{} was finished by another process", c.id));
        it = queue.erase(it);
        continue;
      }
      write_file_atomically(run.file("input.json"), c.case_json.dump(2) + "\n");
      fs::remove(run.file("attempt.json"));
      const std::vector<std::string> argv = case_command(options, executable, folder[i]);
      const std::string output = run.file("output.txt");
      const int output_fd = ::open(output.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
      if (output_fd < 0) throw Error(output, std::string("cannot write: ") + std::strerror(errno));
      const double started = unix_now();
      const std::string header = fmt::format("# superdem campaign: attempt started {}: {}\n", iso_time(started),
                                             fmt::join(argv, " "));
      [[maybe_unused]] const ssize_t written = ::write(output_fd, header.data(), header.size());
      const auto resume_step = newest_checkpoint_step(folder[i]);
      const pid_t pid = launch(argv, case_environment(options.ranks > 0), lock->fd(), output_fd, stop_signal_for(options));
      ::close(output_fd);
      lock->write_pid(pid);
      running.push_back({i, pid, std::move(*lock), started, std::nullopt});
      state[i] = CaseState::running;
      ++run_now;
      display.event(fmt::format("started {} (pid {}){}", c.id, pid,
                                resume_step ? fmt::format(", resuming from its checkpoint at step {}", *resume_step) : ""));
      it = queue.erase(it);
    }
  };

  auto show = [&](bool force) {
    CampaignTotals t;
    t.cases = n;
    std::vector<std::string> lines;
    std::map<std::size_t, std::string> case_lines;
    const double now = steady_now();
    for (RunningCase& r : running) {
      CaseProgress p = read_case_progress(folder[r.index]);
      if (p.from_progress_file && p.updated && *p.updated < r.started) {
        // Left by the previous attempt (its phase is "stopped"): not this one's progress yet.
        p.phase = "resuming";
        p.steps_per_second.reset();
      }
      if (!p.steps_per_second && p.step) {
        if (!r.first_sample) {
          r.first_sample = {now, *p.step};
        } else if (*p.step > r.first_sample->second && now > r.first_sample->first) {
          p.steps_per_second = static_cast<double>(*p.step - r.first_sample->second) / (now - r.first_sample->first);
        }
      }
      if (p.fraction) fraction[r.index] = *p.fraction;
      case_lines[r.index] = progress_line(campaign.cases[r.index].id, width, p);
    }
    for (std::size_t i : waiting)
      case_lines[i] = fmt::format("  {:<{}}  held by another process (pid {})", campaign.cases[i].id, width,
                                  lock_holder(folder[i]).value_or(0));
    for (std::size_t i = 0; i < n; ++i) {
      t.fraction += fraction[i] / static_cast<double>(n);
      switch (state[i]) {
        case CaseState::finished: ++t.finished; break;
        case CaseState::running: ++t.running; break;
        case CaseState::interrupted: ++t.interrupted; break;
        case CaseState::failed: ++t.failed; break;
        case CaseState::pending: ++t.pending; break;
      }
    }
    // The campaign's ETA assumes the work left goes at the pace of the work done in this run.
    std::optional<double> eta;
    if (!first_total) first_total = {now, t.fraction};
    const double elapsed = now - first_total->first, gained = t.fraction - first_total->second;
    if (elapsed > 5.0 && gained > 0.0) eta = (1.0 - t.fraction) * elapsed / gained;
    lines.push_back(totals_line(campaign.name, t, eta));
    for (const auto& [i, line] : case_lines) lines.push_back(line);
    display.update(lines, force);
  };

  while (!queue.empty() || !running.empty()) {
    reap();
    if (stop_signal && !forwarded) {
      forwarded = true;
      display.event(fmt::format("stopping on signal {}: the running cases checkpoint and stop; {} case(s) not started",
                                static_cast<int>(stop_signal), queue.size()));
      queue.clear();
      for (const RunningCase& r : running) ::kill(r.pid, stop_signal_for(options));
    }
    if (!stop_signal) start_cases();
    if (queue.empty() && running.empty()) break;
    if (display.due()) show(false);
    // Poll: case processes are few and long; 0.2 s keeps the reaction quick at no cost. When
    // only cases held by other processes are left, look again every second.
    const bool only_waiting = running.empty() && !queue.empty();
    ::usleep(only_waiting ? 1'000'000 : 200'000);
  }
  for (int k = 0; k < 3; ++k) sigaction(stop_signals[k], &previous[k], nullptr);

  std::vector<std::string> failed, interrupted, not_run;
  std::size_t finished = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (state[i] == CaseState::finished) ++finished;
    if (state[i] == CaseState::failed) failed.push_back(campaign.cases[i].id);
    if (state[i] == CaseState::interrupted) interrupted.push_back(campaign.cases[i].id);
    if (state[i] == CaseState::pending) not_run.push_back(campaign.cases[i].id);
  }
  std::string summary = fmt::format("campaign {}: {}/{} finished ({} run now) in {}", campaign.name, finished, n, run_now,
                                    format_duration(steady_now() - campaign_started));
  if (!failed.empty()) summary += fmt::format("; {} failed: {}", failed.size(), fmt::join(failed, " "));
  if (!interrupted.empty()) summary += fmt::format("; {} interrupted: {}", interrupted.size(), fmt::join(interrupted, " "));
  if (!not_run.empty()) summary += fmt::format("; {} not started", not_run.size());
  if (finished < n) summary += fmt::format("; `superdem campaign run {}` runs the rest", campaign.file);
  display.event(summary);
  if (stop_signal) return campaign_exit_interrupted;
  if (!failed.empty()) return campaign_exit_failed;
  return finished == n ? 0 : campaign_exit_interrupted;
}

void print_campaign_status(const Campaign& campaign, const std::string& results_root, std::FILE* out) {
  const std::string root = campaign_folder(campaign, results_root);
  const std::size_t width = id_width(campaign);
  CampaignTotals t;
  t.cases = campaign.cases.size();
  std::vector<std::string> lines;
  for (const CampaignCase& c : campaign.cases) {
    const std::string folder = root + "/" + c.id;
    const CaseStatus s = case_status(folder);
    std::string line = fmt::format("  {:<{}}  {:<11}", c.id, width, state_name(s.state));
    switch (s.state) {
      case CaseState::finished:
        ++t.finished;
        if (s.progress.time) line += fmt::format("  t {:.4g}", *s.progress.time);
        break;
      case CaseState::running:
        ++t.running;
        line = fmt::format("  {:<{}}  running (pid {})", c.id, width, s.pid.value_or(0)) +
               progress_line("", 0, s.progress).substr(2);
        break;
      case CaseState::interrupted:
        ++t.interrupted;
        line += s.checkpoint_step ? fmt::format("  checkpoint at step {}", *s.checkpoint_step) : "  no checkpoint";
        if (s.progress.fraction) line += fmt::format(" ({:.1f}%)", 100.0 * *s.progress.fraction);
        if (!s.detail.empty()) line += "; " + s.detail;
        break;
      case CaseState::failed: {
        ++t.failed;
        line += "  " + s.detail;
        const std::vector<std::string> last = last_lines(RunFolder(folder).file("output.txt"), 1);
        if (!last.empty()) line += ": " + last.back();
        break;
      }
      case CaseState::pending: ++t.pending; break;
    }
    t.fraction += (s.state == CaseState::finished ? 1.0 : s.progress.fraction.value_or(0.0)) / static_cast<double>(t.cases);
    line.erase(line.find_last_not_of(' ') + 1);
    lines.push_back(line);
  }
  fmt::print(out, "{} ({} tier, {}) in {}\n", totals_line(campaign.name, t, std::nullopt, false), tier_name(campaign.tier),
             campaign.file, root);
  for (const std::string& l : lines) fmt::print(out, "{}\n", l);
}

}  // namespace superdem
