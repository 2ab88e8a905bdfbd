// superdem-fig5: Fig. 5 of the study (the rheology's mu~0, and d and alpha, against friction,
// per shape) from a campaign's shear results.
#include "fig5.hpp"

int main(int argc, char** argv) {
  using namespace superdem::analysis;
  return shear_figure_main(argc, argv, "fig5", "Fig. 5: the rheology fit parameters against friction",
                           [](const ShearResults& r, const std::vector<RheologyGroup>& groups,
                              const std::string& folder, bool plot) { write_fig5(r, groups, folder, plot); });
}
