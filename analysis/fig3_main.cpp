// superdem-fig3: Fig. 3 of the study (g(r), face-face fraction, P(f)) and the sphere contacts
// per body pair, from a campaign's results.
#include <CLI/CLI.hpp>

#include "fig3.hpp"
#include "figure_main.hpp"

int main(int argc, char** argv) {
  using namespace superdem::analysis;
  Fig3Options options;
  return figure_main(
      argc, argv, "fig3", "Fig. 3: g(r), face-face contacts, P(f), sphere contacts per pair",
      [&](const CampaignResults& r, const std::string& folder, bool plot) {
        write_fig3(r, folder, plot, options);
      },
      [&](void* app) {
        static_cast<CLI::App*>(app)
            ->add_option("--pf-bin", options.pf_bin_width, "P(f) bin width, in <f>")
            ->capture_default_str();
      });
}
