#pragma once
/// Seed statistics: every point of a figure is the mean over the seeds of one physical case
/// (same s, fidelity and mu), with the standard error of that mean as its error bar.
#include <vector>

namespace superdem::analysis {

struct SeedMean {
  int n = 0;          ///< the number of seeds
  double mean = 0.0;
  double sd = 0.0;    ///< sample standard deviation (n - 1 in the denominator); 0 when n = 1
  double sem = 0.0;   ///< sd / sqrt(n): the error bar; 0 when n = 1 (no spread is known)
};

/// Mean, sample standard deviation and standard error of `values` (at least one).
SeedMean seed_mean(const std::vector<double>& values);

}  // namespace superdem::analysis
