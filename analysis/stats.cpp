#include "stats.hpp"

#include <cmath>

#include "io/error.hpp"

namespace superdem::analysis {

SeedMean seed_mean(const std::vector<double>& values) {
  if (values.empty()) throw Error("seed_mean", "no values");
  SeedMean m;
  m.n = static_cast<int>(values.size());
  double sum = 0.0;
  for (double v : values) sum += v;
  m.mean = sum / m.n;
  if (m.n > 1) {
    double ss = 0.0;
    for (double v : values) ss += (v - m.mean) * (v - m.mean);
    m.sd = std::sqrt(ss / (m.n - 1));
    m.sem = m.sd / std::sqrt(static_cast<double>(m.n));
  }
  return m;
}

}  // namespace superdem::analysis
