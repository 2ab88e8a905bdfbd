#include "measure/radial_distribution.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "boundary/periodic.hpp"
#include "io/error.hpp"

namespace superdem {

RadialDistribution radial_distribution(const SystemState& state,
                                       RadialDistributionOptions options) {
  const Box& box = state.box;
  if (box.tilt_xy != 0.0) throw Error("g(r)", "needs an orthogonal box (tilt_xy = 0)");
  if (options.bins < 1) throw Error("g(r)/bins", "must be at least 1");
  double half_shortest = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a]) half_shortest = std::min(half_shortest, 0.5 * box.length(a));
  const double r_max = options.r_max > 0.0 ? options.r_max : half_shortest;
  if (!(r_max > 0.0) || !std::isfinite(r_max))
    throw Error("g(r)/r_max", "must be positive (and given when no axis is periodic)");
  if (r_max > half_shortest * (1.0 + 1e-12))
    throw Error("g(r)/r_max",
                "exceeds half the shortest periodic length " + std::to_string(half_shortest));

  RadialDistribution out;
  const std::size_t n = state.bodies.size();
  const double volume = box.volume();
  out.bodies = static_cast<std::int64_t>(n);
  out.r_max = r_max;
  out.bin_width = r_max / options.bins;
  out.number_density = static_cast<double>(n) / volume;
  out.pair_counts.assign(options.bins, 0);
  const std::vector<Vec3>& x = state.bodies.position;
  const double r_max2 = r_max * r_max;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double r2 = minimum_image(box, x[i] - x[j]).squaredNorm();
      if (r2 >= r_max2) continue;
      const int k = std::min(options.bins - 1, static_cast<int>(std::sqrt(r2) / out.bin_width));
      ++out.pair_counts[k];
    }
  const double ideal_pairs = 0.5 * static_cast<double>(n) * (static_cast<double>(n) - 1.0) / volume;
  out.r.resize(options.bins);
  out.g.resize(options.bins);
  for (int k = 0; k < options.bins; ++k) {
    const double lo = k * out.bin_width, hi = (k + 1) * out.bin_width;
    const double shell = 4.0 / 3.0 * std::numbers::pi * (hi * hi * hi - lo * lo * lo);
    out.r[k] = 0.5 * (lo + hi);
    out.g[k] =
        ideal_pairs > 0.0 ? static_cast<double>(out.pair_counts[k]) / (ideal_pairs * shell) : 0.0;
  }
  return out;
}

void to_json(nlohmann::json& j, const RadialDistribution& g) {
  j = {{"r", g.r},
       {"g", g.g},
       {"pair_counts", g.pair_counts},
       {"bin_width", g.bin_width},
       {"r_max", g.r_max},
       {"number_density", g.number_density},
       {"bodies", g.bodies},
       {"rule", "body centres, minimum image; g_k = n_k / (N(N-1)/2 * shell volume / V)"}};
}

}  // namespace superdem
