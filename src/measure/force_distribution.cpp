#include "measure/force_distribution.hpp"

#include <algorithm>
#include <cmath>

#include "io/error.hpp"

namespace superdem {

namespace {

/// Counts values into the bins given by `edges` (value in [edges[k], edges[k+1]); the last bin
/// also takes its upper edge) and turns them into densities over `total` values.
void fill(ForceHistogram& h, const std::vector<double>& values, std::int64_t total) {
  const std::size_t bins = h.edges.size() - 1;
  h.counts.assign(bins, 0);
  for (double v : values) {
    if (v < h.edges.front() || v > h.edges.back()) continue;
    const std::size_t k = static_cast<std::size_t>(
        std::upper_bound(h.edges.begin(), h.edges.end(), v) - h.edges.begin());
    ++h.counts[std::min(bins, std::max<std::size_t>(k, 1)) - 1];
  }
  h.density.resize(bins);
  for (std::size_t k = 0; k < bins; ++k)
    h.density[k] = static_cast<double>(h.counts[k]) /
                   (static_cast<double>(total) * (h.edges[k + 1] - h.edges[k]));
}

/// Moves the outer edges by rounding, if needed, so that [lo, hi] lies inside them.
void cover(std::vector<double>& edges, double lo, double hi) {
  edges.front() = std::min(edges.front(), lo);
  edges.back() = std::max(edges.back(), hi);
}

}  // namespace

ForceDistribution force_distribution(const BodyContacts& contacts,
                                     ForceDistributionOptions options) {
  if (!(options.linear_bin_width > 0.0)) throw Error("P(f)/linear_bin_width", "must be positive");
  if (options.log_bins_per_decade < 1)
    throw Error("P(f)/log_bins_per_decade", "must be at least 1");
  ForceDistribution p;
  double sum = 0.0;
  for (const BodyContact& c : contacts.pairs) sum += c.normal_force;
  const std::int64_t m = static_cast<std::int64_t>(contacts.pairs.size());
  if (m == 0 || !(sum > 0.0)) return p;
  p.contacts = m;
  p.mean_normal_force = sum / static_cast<double>(m);
  p.f.reserve(m);
  for (const BodyContact& c : contacts.pairs) p.f.push_back(c.normal_force / p.mean_normal_force);

  const auto [f_min, f_max] = std::minmax_element(p.f.begin(), p.f.end());
  const double w = options.linear_bin_width;
  const long lo = std::min(0L, static_cast<long>(std::floor(*f_min / w)));
  const long hi = std::max(lo + 1, static_cast<long>(std::floor(*f_max / w)) + 1);
  for (long k = lo; k <= hi; ++k) p.linear.edges.push_back(k * w);
  cover(p.linear.edges, *f_min, *f_max);
  for (std::size_t k = 0; k + 1 < p.linear.edges.size(); ++k)
    p.linear.centres.push_back(0.5 * (p.linear.edges[k] + p.linear.edges[k + 1]));
  fill(p.linear, p.f, m);

  std::vector<double> positive;
  for (double f : p.f) {
    if (f > 0.0)
      positive.push_back(f);
    else
      ++p.nonpositive;
  }
  if (!positive.empty()) {
    const double per = options.log_bins_per_decade;
    const auto [pos_min, pos_max] = std::minmax_element(positive.begin(), positive.end());
    const long a = static_cast<long>(std::floor(std::log10(*pos_min) * per));
    const long b = std::max(a + 1, static_cast<long>(std::floor(std::log10(*pos_max) * per)) + 1);
    for (long k = a; k <= b; ++k) p.logarithmic.edges.push_back(std::pow(10.0, k / per));
    cover(p.logarithmic.edges, *pos_min, *pos_max);
    for (std::size_t k = 0; k + 1 < p.logarithmic.edges.size(); ++k)
      p.logarithmic.centres.push_back(
          std::sqrt(p.logarithmic.edges[k] * p.logarithmic.edges[k + 1]));
    fill(p.logarithmic, positive, m);
  }
  return p;
}

void to_json(nlohmann::json& j, const ForceHistogram& h) {
  j = {{"edges", h.edges}, {"centres", h.centres}, {"counts", h.counts}, {"density", h.density}};
}

void to_json(nlohmann::json& j, const ForceDistribution& p) {
  j = {{"mean_normal_force", p.mean_normal_force},
       {"contacts", p.contacts},
       {"nonpositive", p.nonpositive},
       {"f", p.f},
       {"linear", p.linear},
       {"logarithmic", p.logarithmic},
       {"rule",
        "f = body-pair normal force / its mean over body-body contacts; P = count / (M df)"}};
}

}  // namespace superdem
