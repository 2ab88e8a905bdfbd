#pragma once
/// Fig. 5 of the study (PHYSICS.md §7.5): the rheology's fit parameters against the sphere
/// friction mu, one series per shape (the study: s = 2, 3, 4.5, 6), on a log mu axis with mu = 0
/// drawn at 5e-4 (as Fig. 2). (a) mu~0, the study's Fig. 5; (b) d and (c) alpha, which the study
/// gives in its text only (d ~ 5 mu~0 and alpha ~ 0.5 at mu = 0, alpha ~ 1 and d about
/// shape-independent with friction). Error bars: the fits' resampling errors
/// (src/measure/rheology.hpp). The study's inset (a schematic of the sheared cell) is a drawing,
/// not data, and is left out.
///
/// The study's values, as open symbols beside ours where PHYSICS.md §8 or the study's text gives
/// a number (fig5_study.csv): mu~0 = 0.10 for frictionless spheres (Peyneau & Roux 2008, as
/// PHYSICS.md quotes it, approximate); d = 5 mu~0 at mu = 0 (the study's estimate, applied to our
/// mu~0 of that shape, with its error times 5); alpha = 0.5 at mu = 0 and 1 at mu > 0. The
/// study's own mu~0(mu) values are in its figure only, not in its text: not drawn.
#include <string>
#include <vector>

#include "fig45_shear.hpp"

namespace superdem::analysis {

struct StudyValue {
  std::string quantity;  ///< "mu0", "d", "alpha"
  double s = 2.0;
  std::string fidelity;
  double mu = 0.0;
  double value = 0.0, error = 0.0;
  std::string source;
};

/// The study's values for the fitted groups (see the header comment).
std::vector<StudyValue> fig5_study_values(const std::vector<RheologyGroup>& groups);

std::string fig5_study_csv(const std::vector<StudyValue>& values);

/// Writes fig5.csv (the fit table), fig5_study.csv and fig5.gp into `folder`, and runs gnuplot
/// (fig5.png, fig5.svg) when `plot`. Throws when no group has a fit.
void write_fig5(const ShearResults& results, const std::vector<RheologyGroup>& groups, const std::string& folder,
                bool plot);

}  // namespace superdem::analysis
