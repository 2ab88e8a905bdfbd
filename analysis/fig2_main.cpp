// superdem-fig2: Fig. 2 of the study (phi and z against mu, per shape) from a campaign's results.
#include "fig2.hpp"
#include "figure_main.hpp"

int main(int argc, char** argv) {
  using namespace superdem::analysis;
  return figure_main(argc, argv, "fig2",
                     "Fig. 2: packing fraction and coordination number against friction",
                     [](const CampaignResults& r, const std::string& folder, bool plot) {
                       write_fig2(r, folder, plot);
                     });
}
