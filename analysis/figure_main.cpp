#include "figure_main.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>

#include "io/error.hpp"

namespace superdem::analysis {

int figure_command(int argc, char** argv, const std::string& figure, const std::string& description,
                   const std::function<void(void*)>& add_options, const FigureBody& body) {
  const std::string program = "superdem-" + figure;
  CLI::App app{description, program};
  std::vector<std::string> results_folders;
  std::string out = "figures/" + figure;
  bool no_plot = false;
  app.add_option("RESULTS", results_folders,
                 "a campaign's results folder (results/<campaign>); several are drawn together, their case ids "
                 "prefixed with their campaign's name")
      ->required();
  app.add_option("-o,--output", out, "the figure's folder (created)")->capture_default_str();
  app.add_flag("--no-plot", no_plot, "write the CSV and the gnuplot script, do not run gnuplot");
  if (add_options) add_options(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return body(program, results_folders, out, !no_plot);
  } catch (const superdem::Error& e) {
    fmt::print(stderr, "{}: error: {}\n", program, e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: internal error: {}\n", program, e.what());
    return 3;
  }
}

int figure_main(int argc, char** argv, const std::string& figure, const std::string& description,
                const FigureWriter& write, const std::function<void(void*)>& add_options) {
  return figure_command(argc, argv, figure, description, add_options,
                        [&](const std::string& program, const std::vector<std::string>& results_folders,
                            const std::string& out, bool plot) {
                          const CampaignResults results = read_campaign_results(results_folders);
                          for (const SkippedCase& s : results.skipped)
                            fmt::print("{}: skipped case {}: {}\n", program, s.id, s.reason);
                          if (results.packings.empty()) {
                            fmt::print(stderr, "{}: no data: no finished packing case in {}\n", program,
                                       joined(results_folders, " + "));
                            return exit_no_data;
                          }
                          write(results, out, plot);
                          fmt::print("{}: {} packing cases of campaign {} -> {}/\n", program,
                                     results.packings.size(), results.name, out);
                          return 0;
                        });
}

}  // namespace superdem::analysis
