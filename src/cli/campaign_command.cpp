// superdem campaign run|status|expand|submit FILE: every case of a campaign (campaigns/README.md),
// resumable; `submit --scheduler slurm` makes each case a self-requeueing Slurm job
// (campaign/slurm.hpp). The campaign is read, expanded and every case checked, and every option
// checked, before anything is written; an error is one line naming the campaign file and the
// JSON path, or the option and its value (exit 2).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/runner.hpp"
#include "campaign/slurm.hpp"
#include "cli/commands.hpp"

namespace superdem {

int campaign_command(int argc, char** argv) {
  CLI::App app{"Run a campaign's cases, or show their state (campaigns/README.md)", "superdem campaign"};
  app.require_subcommand(1);
  RunnerOptions options;
  std::string file;

  CLI::App* run = app.add_subcommand("run", "run every case not yet finished; interrupted ones resume");
  run->add_option("file", file, "the campaign JSON file")->required();
  run->add_option("--jobs,-j", options.jobs, "cases at once (default 1)")->check(CLI::Range(1, 1024));
  run->add_option("--ranks", options.ranks, "run each case on N MPI ranks (mpirun -n N --oversubscribe)")
      ->check(CLI::Range(1, 100000));
  run->add_option("--results", options.results_root, "results root; cases go to <root>/<campaign>/<case> (default results)");
  run->add_option("--progress", options.progress_interval,
                  "seconds between progress blocks (default 2 on a terminal, 30 otherwise)")
      ->check(CLI::Range(0.1, 1e6));

  CLI::App* status = app.add_subcommand("status", "each case: finished, running, interrupted, failed or pending");
  status->add_option("file", file, "the campaign JSON file")->required();
  status->add_option("--results", options.results_root, "results root (default results)");

  CLI::App* expand = app.add_subcommand("expand", "print the cases the campaign expands into (id and case JSON)");
  expand->add_option("file", file, "the campaign JSON file")->required();

  SlurmOptions slurm;
  std::string scheduler;
  CLI::App* submit = app.add_subcommand(
      "submit", "submit every case not yet finished as a batch job that checkpoints before its time limit and "
                "requeues itself until the case is finished");
  submit->add_option("file", file, "the campaign JSON file")->required();
  submit->add_option("--scheduler", scheduler, "the batch system (slurm)")->required()->check(CLI::IsMember({"slurm"}));
  submit->add_option("--partition", slurm.partition, "Slurm partition (default: the cluster's default)");
  submit->add_option("--time", slurm.time, "time limit of each job run, in Slurm's formats (default: the partition's)");
  submit->add_option("--account", slurm.account, "Slurm account to charge (default: yours)");
  submit->add_option("--ranks", slurm.ranks, "run each case on N MPI ranks (srun --mpi=pmix -n N, N tasks)")
      ->check(CLI::Range(1, 100000));
  submit->add_option("--srun-mpi", slurm.srun_mpi, "srun's MPI plugin with --ranks (default pmix, as Debian's Open MPI needs)");
  submit->add_option("--signal-seconds", slurm.signal_seconds,
                     "Slurm sends TERM this many seconds before the time limit; the run checkpoints (default 120)")
      ->check(CLI::Range(1, 65535));
  submit->add_option("--max-requeues", slurm.max_requeues,
                     "a job restarted this often fails instead of requeueing itself again (default 100)")
      ->check(CLI::Range(0, 100000));
  submit->add_option("--results", slurm.results_root, "results root; cases go to <root>/<campaign>/<case> (default results)");
  submit->add_flag("--dry-run", slurm.dry_run, "print each job's script and sbatch command; write and submit nothing");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  const Campaign campaign = read_campaign(file);
  if (*run) return run_campaign(campaign, options, stdout);
  if (*submit) return submit_campaign(campaign, slurm, stdout);
  if (*status) {
    print_campaign_status(campaign, options.results_root, stdout);
    print_slurm_status(campaign, options.results_root, stdout);  // nothing when no case has Slurm jobs
    return 0;
  }
  for (const CampaignCase& c : campaign.cases) fmt::print("{}\t{}\n", c.id, c.case_json.dump());
  return 0;
}

}  // namespace superdem
