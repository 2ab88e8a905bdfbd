#pragma once
/// Fig. 2 of the study (PHYSICS.md §7.2): the packing fraction phi (a) and the coordination
/// number z (b) against the sphere friction mu, one series per shape (s and fidelity), on a
/// log mu axis with mu = 0 drawn at 5e-4, and the hard-particle mu = 0 values of Jiao et al.
/// (2010) as open symbols.
///
/// Each point is the mean over the seeds of one (s, fidelity, mu) with the standard error of
/// that mean (stats.hpp). phi is `packing_fraction.phi` (ideal superball volumes, which is the
/// study's correction "for the volume occupied by ideal superballs"); z is
/// `coordination.z_no_rattlers` (the study's z excludes rattlers; the rattler rule is the
/// packing protocol's, README "The packing protocol"); z with rattlers is in the CSV too.
#include <string>
#include <vector>

#include "results.hpp"
#include "stats.hpp"

namespace superdem::analysis {

/// The abscissa used for mu = 0 on the log axis (the study's choice).
inline constexpr double mu_zero_plotted_at = 5e-4;

struct Fig2Point {
  int series = 0;        ///< index of the (s, fidelity) series, from 0, in the order of the rows
  std::string label;     ///< "s = 3", "s = 3*"
  double s = 2.0;
  std::string fidelity;
  double mu = 0.0;
  SeedMean phi, z_no_rattlers, z_all, rattler_fraction;
  std::vector<std::string> cases;  ///< the case ids averaged
};

/// One row per (s, fidelity, mu), sorted by s, then fidelity (star last), then mu.
std::vector<Fig2Point> reduce_fig2(const CampaignResults& results);

/// Writes fig2.csv, fig2_jiao2010.csv and fig2.gp into `folder`, and runs gnuplot (fig2.png,
/// fig2.svg) when `plot`. Throws when there is no packing case at all.
void write_fig2(const CampaignResults& results, const std::string& folder, bool plot);

/// The CSV text of the points (the header names every column).
std::string fig2_csv(const std::vector<Fig2Point>& points);

/// Jiao, Stillinger & Torquato, PRE 81, 041304 (2010), MRJ hard superballs, mu = 0, as far as
/// PHYSICS.md §8 states them (its confidence: approximate): the sphere (p = 1) phi = 0.64,
/// Z = 6; the near-cube end (s = 6, p = 3) phi about 0.74 and Z about 9-10, drawn as 9.5 +- 0.5.
/// The values for s = 2.5, 3 and 4.5 wait for the paper's table (figures/README.md).
struct ReferencePoint {
  double s, phi, phi_err, z, z_err;
  const char* note;
};
const std::vector<ReferencePoint>& jiao2010();

/// The colour of a shape in every figure (a fixed map, so that a shape keeps its colour
/// between panels, figures and the reference symbols): gnuplot's "#rrggbb".
std::string shape_colour(double s);

}  // namespace superdem::analysis
