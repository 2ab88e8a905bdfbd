#pragma once
/// `superdem campaign submit FILE --scheduler slurm`: every case of a campaign that has not
/// finished becomes one Slurm batch job, which runs the case, checkpoints on the warning signal
/// Slurm sends before the time limit, and requeues itself until the case is finished.
///
/// Guarantees:
///  - the campaign expands exactly as for `campaign run` (same `results/<campaign>/<case>/`
///    folders, same `input.json`); finished cases, cases running now (their folder's lock is
///    held) and cases whose recorded job is still queued or running are skipped;
///  - every value that reaches the batch script from the user (partition, time, account, the
///    results folder, the executable, the case id) is checked against a strict character set
///    before anything is written, and the script single-quotes every value it gives the shell:
///    a user string can never become shell syntax;
///  - `sbatch`, `squeue`, `sacct` are started by argument vector (fork + execvp), never through
///    a shell;
///  - nothing is written outside `results/<campaign>/`: per case `slurm/job.sbatch` (the
///    script), `slurm/job.out` (the job's output, appended run after run), `slurm/jobs.json`
///    (the job ids submitted for the case), and `input.json`/`attempt.json` as `campaign run`
///    writes them.
///
/// The job's cycle (written out in the script and in campaigns/README.md, "Clusters (Slurm)"):
///   `#SBATCH --signal=B:TERM@S --requeue --open-mode=append`; the batch shell takes the case
///   folder's lock, starts `superdem run` in the background and forwards TERM to it; the run
///   writes a checkpoint and exits 75; the shell then `scontrol requeue`s its own job, which
///   Slurm starts again (same job id) once the job credential of the old run has expired
///   (AuthInfo `cred_expire`, 120 s by default: measured, the restart is eligible 121 s after the
///   requeue) and the new run resumes from the checkpoint. Exit 0: the job completes. Any other
///   exit code (4: the protocol needs more `steps` than the case allows, which a requeue cannot
///   cure; 2: bad input; 3: internal error) fails the job, as does a 75 after `max_requeues`
///   restarts.
///   With `ranks` > 0 the run is `srun --mpi=pmix -n ranks` (a job step) and the warning is
///   `--signal=TERM@S`, which Slurm sends to the step's tasks themselves. Measured here: a TERM
///   sent to `mpirun` (Open MPI 4.1) is passed on, but the ranks are killed within 2 s (a 2 s
///   TERM handler did not finish) and mpirun exits 1;
///   one sent to `srun` kills the step (exit 137); either loses the checkpoint and the 75. A
///   TERM sent by Slurm to the tasks lets each rank checkpoint and exit 75, and srun returns 75.
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "campaign/campaign.hpp"

namespace superdem {

struct SlurmOptions {
  std::string results_root = "results";  ///< cases go to results_root/<campaign>/<id>/
  std::string partition;                 ///< "" = the cluster's default partition
  std::string time;                      ///< Slurm time limit (`--time`); "" = the partition's default
  std::string account;                   ///< "" = the user's default account
  int ranks = 0;                         ///< > 0: `srun --mpi=<srun_mpi> -n ranks`, an allocation of `ranks` tasks
  int signal_seconds = 120;              ///< TERM this long before the time limit (`--signal=B:TERM@S`)
  int max_requeues = 100;                ///< a job that was restarted this often fails instead of requeueing
  bool dry_run = false;                  ///< print the scripts and the sbatch commands, write nothing
  std::string executable;                ///< the superdem binary; "" = this process's own (/proc/self/exe)
  std::string srun_mpi = "pmix";         ///< srun's MPI plugin (`--mpi=`): Debian's Open MPI needs pmix
};

/// What the batch script of one case is made of (every string already checked).
struct SlurmJobSpec {
  std::string campaign;     ///< the campaign's name
  std::string case_id;
  std::string case_folder;  ///< absolute
  std::string executable;   ///< absolute
  SlurmOptions options;
};

/// Throws superdem::Error naming the option and the value unless every option is acceptable
/// (see the guarantees above); `executable` and `results_root` are checked as absolute paths.
void check_slurm_options(const SlurmOptions& options);

/// A Slurm time limit (`M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`, `D-H:M:S`) in seconds; nullopt
/// for `infinite`/`unlimited`. Throws superdem::Error("--time", ...) for anything else.
std::optional<long> slurm_time_seconds(const std::string& time);

/// `value` single-quoted for sh (a `'` inside becomes `'\''`).
std::string sh_quote(const std::string& value);

/// The batch script of one case (text; see the cycle above).
std::string slurm_job_script(const SlurmJobSpec& spec);

/// Submits every case not finished, not running and not queued (see the guarantees); progress
/// goes to `out`. Returns 0 when every case was submitted or skipped, 1 when some submission
/// failed (the others were still submitted).
int submit_campaign(const Campaign& campaign, const SlurmOptions& options, std::FILE* out);

/// The job ids recorded in a case folder's slurm/jobs.json, oldest first (none if absent).
std::vector<std::string> recorded_slurm_jobs(const std::string& case_folder);

/// The scheduler's view of one job.
struct SlurmJobState {
  std::string state;   ///< `PENDING`, `RUNNING`, `COMPLETED`, `FAILED`, ... (Slurm's names)
  std::string reason;  ///< squeue's reason (`BeginTime`, `None`, ...), or sacct's exit code
  std::string source;  ///< "squeue" or "sacct"
};

/// True for the states of a job that is still queued or running (it will run the case again).
bool slurm_job_active(const std::string& state);

/// The scheduler's view of some jobs, from `squeue --states=all`, then `sacct` for the jobs
/// squeue no longer knows (a job missing from the map is known to neither). nullopt when
/// squeue cannot be started (no scheduler here).
std::optional<std::map<std::string, SlurmJobState>> slurm_job_states(const std::vector<std::string>& job_ids);

/// After `campaign status`'s lines: for each case with recorded jobs, its newest job and the
/// scheduler's state of it (nothing when no case has jobs; the folder state only when there is
/// no scheduler here).
void print_slurm_status(const Campaign& campaign, const std::string& results_root, std::FILE* out);

}  // namespace superdem
