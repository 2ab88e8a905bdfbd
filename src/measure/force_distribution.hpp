#pragma once
/// P(f), the distribution of normal body–body contact forces normalised by their mean
/// (PHYSICS.md §6; the study's Fig. 3b,c, following e.g. Silbert, Grest & Landry,
/// Phys. Rev. E 66, 061303 (2002)).
///
/// Guarantees:
///  - f_c = F_n,c / <F_n> over every body contact c (body_contacts.hpp: the pair's total force
///    projected on its mean normal; wall contacts excluded), so <f> = 1 to rounding;
///  - both histograms are densities, P_k = n_k / (M Δf_k) with M the number of contacts and
///    Δf_k the bin's width in f, so Σ P_k Δf_k is the fraction of contacts inside the range
///    (1 for the linear one);
///  - linear bins have a fixed width (default 0.1) from min(0, f_min) up to the first edge above
///    f_max, so runs are comparable bin by bin; logarithmic bins are equal in log10 f
///    (default 10 per decade), edges at 10^(k / per_decade) for integer k, covering the positive
///    forces; non-positive f (possible only for a pair pulled by the dashpot) are left out of
///    the logarithmic histogram and counted.
/// If there is no contact, or <F_n> <= 0, everything is empty and the mean is 0.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "measure/body_contacts.hpp"

namespace superdem {

struct ForceHistogram {
  std::vector<double> edges;    ///< bins + 1 edges, in units of <F_n>
  std::vector<double> centres;  ///< arithmetic (linear) or geometric (logarithmic) bin centres
  std::vector<std::int64_t> counts;
  std::vector<double> density;  ///< P(f) = count / (M Δf)
};

struct ForceDistributionOptions {
  double linear_bin_width = 0.1;  ///< in units of <F_n>
  int log_bins_per_decade = 10;
};

struct ForceDistribution {
  double mean_normal_force = 0.0;  ///< <F_n>, reduced units
  std::int64_t contacts = 0;       ///< M
  std::vector<double> f;           ///< F_n / <F_n>, in the order of BodyContacts::pairs
  ForceHistogram linear;
  ForceHistogram logarithmic;
  std::int64_t nonpositive = 0;  ///< contacts with f <= 0 (not in the logarithmic histogram)
};

/// Throws superdem::Error on a non-positive bin width or bins per decade.
ForceDistribution force_distribution(const BodyContacts& contacts,
                                     ForceDistributionOptions options = {});

void to_json(nlohmann::json& j, const ForceHistogram& h);
void to_json(nlohmann::json& j, const ForceDistribution& p);

}  // namespace superdem
