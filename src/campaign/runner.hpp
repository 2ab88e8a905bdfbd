#pragma once
/// The campaign runner: runs every case of a campaign that has not finished, `jobs` at once,
/// each as its own `superdem run input.json -o FOLDER` process (under `mpirun -n ranks` when
/// asked), launched by argument vector (fork + execve), never through a shell.
///
/// Guarantees:
///  - a case with result.json is never run again, and its folder is not touched;
///  - a case is run by at most one process at a time (the folder's flock, case_folder.hpp);
///    cases held by another process are waited for, then skipped if they finished;
///  - an interrupted case resumes from its folder's newest good checkpoint (`superdem run`
///    does that by itself when run again in the same folder);
///  - a failed case is reported with the last lines of its output and does not stop the others;
///  - the case processes do not outlive the runner: each gets SIGTERM when the runner dies
///    (PR_SET_PDEATHSIG), however it dies, and checkpoints before it exits (exit 75); the
///    runner forwards SIGINT, SIGTERM and SIGHUP to them the same way;
///  - nothing is written outside `results_root/<campaign>/`.
#include <cstdio>
#include <string>
#include <vector>

#include "campaign/campaign.hpp"

namespace superdem {

struct RunnerOptions {
  std::string results_root = "results";  ///< cases go to results_root/<campaign>/<id>/
  int jobs = 1;                          ///< cases at once
  int ranks = 0;                         ///< > 0: each case under `mpirun -n ranks --oversubscribe`
  double progress_interval = 0.0;        ///< seconds between live blocks; 0: 2 on a terminal, 30 otherwise
  std::string executable;                ///< the superdem binary; "" = this process's own (/proc/self/exe)
  std::string mpirun = "mpirun";
  std::size_t failure_lines = 12;        ///< lines of a failed case's output shown
};

/// Exit codes of `superdem campaign run`: 0 every case finished; 1 some case failed (the others
/// ran); 75 stopped by a signal or some case interrupted (run again to resume).
constexpr int campaign_exit_failed = 1;
constexpr int campaign_exit_interrupted = 75;

std::string campaign_folder(const Campaign& campaign, const std::string& results_root);

/// The argument vector that runs one case.
std::vector<std::string> case_command(const RunnerOptions& options, const std::string& executable,
                                      const std::string& case_folder);

/// Runs the campaign (see the guarantees above); progress and events go to `out`.
int run_campaign(const Campaign& campaign, const RunnerOptions& options, std::FILE* out);

/// Prints every case's state (finished, running, interrupted, failed, pending) with its
/// progress. Writes nothing.
void print_campaign_status(const Campaign& campaign, const std::string& results_root, std::FILE* out);

}  // namespace superdem
