// superdem-fig1: Fig. 1 of the study (the shapes; the s = 6 packings at mu = 0 and 1), rendered
// by superdem-render from a campaign's results (analysis/fig1.hpp). Panel a needs no results and
// is always made; exit 0 whenever it is (panels b, c without their cases are reported, skipped),
// except from a campaign without packings into a folder that holds panels b, c (exit 5, untouched).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <fstream>
#include <iterator>
#include <string>

#include "fig1.hpp"
#include "figure_main.hpp"

int main(int argc, char** argv) {
  using namespace superdem::analysis;
  Fig1Options options;
  return figure_command(
      argc, argv, "fig1",
      "Fig. 1: the five clumps (a) and the s = 6 packings at mu = 0 (b) and mu = 1 (c)",
      [&](void* app_pointer) {
        auto* app = static_cast<CLI::App*>(app_pointer);
        app->add_option("--clumps", options.clumps_folder, "the committed clumps' folder (panel a)")
            ->capture_default_str();
        app->add_option("--renderer", options.renderer,
                        "superdem-render's executable (default: beside this one, or ../render/)");
        app->add_option("--shapes-width", options.shapes_width, "panel a's width, px")
            ->capture_default_str();
        app->add_option("--packing-size", options.packing_size, "panels b, c: width = height, px")
            ->capture_default_str();
        app->add_option("--supersample", options.supersample, "k x k supersampling")
            ->capture_default_str();
      },
      [&](const std::string& program, const std::vector<std::string>& results_folders, const std::string& out,
          bool plot) {
        const CampaignResults results = read_campaign_results(results_folders);
        // A campaign without packings (a shear campaign) would remake panel a alone and drop the
        // rows of panels b, c that another campaign drew into this folder: leave those as they are.
        if (results.packings.empty()) {
          std::ifstream manifest(out + "/fig1.csv");
          const std::string text((std::istreambuf_iterator<char>(manifest)), std::istreambuf_iterator<char>());
          if (text.find("\nb,") != std::string::npos || text.find("\nc,") != std::string::npos) {
            fmt::print(stderr,
                       "{}: no data: no packing in {}; {}/ holds panels b, c of another campaign and is left as it "
                       "is\n",
                       program, joined(results_folders, " + "), out);
            return exit_no_data;
          }
        }
        for (const SkippedCase& s : results.skipped)
          fmt::print("{}: skipped case {}: {}\n", program, s.id, s.reason);
        const int panels = write_fig1(results, out, plot, options, program);
        fmt::print("{}: {} of 3 panels of campaign {} -> {}/{}\n", program, panels, results.name,
                   out, plot ? "" : " (manifest only: --no-plot)");
        return 0;
      });
}
