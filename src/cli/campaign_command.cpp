// superdem campaign run|status FILE: every case of a campaign (campaigns/README.md), resumable.
// The campaign is read, expanded and every case checked before anything is written; an error
// is one line naming the campaign file and the JSON path (exit 2).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fmt/format.h>

#include "campaign/campaign.hpp"
#include "campaign/runner.hpp"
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  const Campaign campaign = read_campaign(file);
  if (*run) return run_campaign(campaign, options, stdout);
  if (*status) {
    print_campaign_status(campaign, options.results_root, stdout);
    return 0;
  }
  for (const CampaignCase& c : campaign.cases) fmt::print("{}\t{}\n", c.id, c.case_json.dump());
  return 0;
}

}  // namespace superdem
