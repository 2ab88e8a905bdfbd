#pragma once
/// Fig. 4 of the study (PHYSICS.md §7.4): the mu(I) rheology.
///  (a) mu~ against I (log I) for every shape and friction of the campaign (the study: s = 2, 3,
///      6), the points with their block errors, the lines the fit mu~ = mu~0 + d I^alpha of each
///      (s, mu) over its range of I, and the fitted mu~0 as open symbols at I = 0.16 (the study's
///      caption: "values of mu~0 used in (b) are indicated by open symbols at I = 0.16").
///  (b) mu~/mu~0 - 1 against I on log-log axes for the frictionless groups (the collapse), with
///      the study's d = 5 mu~0, alpha = 0.5 as a dashed guide, 5 I^(1/2); inset, mu~ - mu~0 for
///      the frictional groups (log-log: their fits d I^alpha as lines, the study's alpha = 1 is
///      then a slope of one).
/// The data and fits are fig45_shear.hpp's; a group without a fit is drawn in (a) only.
/// Error bars: mu~ by its block error; in (b) and the inset the point's own error only
/// (sigma / mu~0 and sigma): mu~0's error moves a whole series together, it is in fig4_fits.csv.
#include <string>
#include <vector>

#include "fig45_shear.hpp"

namespace superdem::analysis {

/// The abscissa of the mu~0 markers of panel (a) (the study's).
inline constexpr double mu0_marker_inertial_number = 0.16;

/// One row per case, by group, then I: the points of every panel.
std::string fig4_csv(const std::vector<RheologyGroup>& groups);

/// Writes fig4.csv, fig4_fits.csv and fig4.gp into `folder`, and runs gnuplot (fig4.png,
/// fig4.svg) when `plot`. Throws when there is no group at all.
void write_fig4(const ShearResults& results, const std::vector<RheologyGroup>& groups, const std::string& folder,
                bool plot);

}  // namespace superdem::analysis
