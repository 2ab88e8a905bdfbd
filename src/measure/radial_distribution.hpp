#pragma once
/// The radial distribution function g(r) of body centres (PHYSICS.md §6, the study's Fig. 3a).
///
/// Guarantees:
///  - distances are minimum-image distances along the periodic axes of an orthogonal box
///    (tilt_xy must be 0); every unordered pair of bodies is counted once;
///  - r_max never exceeds half the shortest periodic length, so the minimum image is the only
///    image within r_max and no pair is missed or counted twice;
///  - g is normalised by the ideal-gas pair count of the same N bodies in the same volume,
///    g_k = n_k / [N (N-1)/2 · ΔV_k / V], ΔV_k = 4π (r_{k+1}^3 - r_k^3) / 3, so uniformly random
///    positions give E[g_k] = 1 exactly (no O(1/N) bias). The mean number of neighbours within
///    r of a body is then (N-1)/V Σ_{r_k < r} g_k ΔV_k.
/// Along a non-periodic axis (walls) no image is taken and the ideal-gas normalisation ignores
/// the missing neighbours beyond the walls, so g is low by about r / L there; meant for the
/// fully periodic packings.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "state/system_state.hpp"

namespace superdem {

struct RadialDistributionOptions {
  double r_max = 0.0;  ///< in a; 0: half the shortest periodic length
  int bins = 200;      ///< equal-width bins on [0, r_max]
};

struct RadialDistribution {
  std::vector<double> r;                  ///< bin centres, in a
  std::vector<double> g;                  ///< g at the bin centres
  std::vector<std::int64_t> pair_counts;  ///< unordered pairs per bin
  double bin_width = 0.0;                 ///< in a
  double r_max = 0.0;                     ///< in a
  double number_density = 0.0;            ///< N / V, per a^3
  std::int64_t bodies = 0;
};

/// Throws superdem::Error if the box is tilted, bins < 1, r_max exceeds half the shortest
/// periodic length, or r_max is not positive (also when no axis is periodic and r_max = 0).
RadialDistribution radial_distribution(const SystemState& state,
                                       RadialDistributionOptions options = {});

void to_json(nlohmann::json& j, const RadialDistribution& g);

}  // namespace superdem
