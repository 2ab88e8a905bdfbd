// superdem-fig4: Fig. 4 of the study (mu~ against I per shape and friction, with the rheology
// fits; the frictionless collapse of mu~/mu~0 - 1) from a campaign's shear results.
#include "fig4.hpp"

int main(int argc, char** argv) {
  using namespace superdem::analysis;
  return shear_figure_main(argc, argv, "fig4", "Fig. 4: the mu(I) rheology of every shape and friction",
                           [](const ShearResults& r, const std::vector<RheologyGroup>& groups,
                              const std::string& folder, bool plot) { write_fig4(r, groups, folder, plot); });
}
