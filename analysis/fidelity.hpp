#pragma once
/// The speed/accuracy chart of the packings (issue 10; figures/fidelity/README.md): phi, z and
/// the face-face fraction against clump fidelity (spheres per clump, the builder's ladder), with
/// each packing's cost, per shape and friction; and the rule the reduced campaigns use to choose
/// their fidelity.
///
/// A campaign feeds it when some shape has packings at `minimum_ladder` (three) or more
/// fidelities (the campaign's `fidelity` parameter; e.g. campaigns/fidelity_packing.json).
/// Three, not two: the figure campaigns run a shape at one fidelity and the study's variant
/// (`low` and `star`), which is a comparison of two clumps, not a ladder, and their
/// `superdem figures` must not overwrite the ladder's chart in the same figures folder. Each point is the mean over the
/// seeds of one (s, fidelity, mu), with the standard error of that mean (stats.hpp); the rung's
/// abscissa is its spheres per clump (`spheres / bodies` of the result). The cost of a packing is
/// the CPU time of its run (`performance/cpu_seconds_last_segment`, summed over ranks; the
/// wall-clock time when the result predates that key), scaled by steps_total /
/// steps_last_segment when the run was resumed (the earlier segments' time is not recorded).
///
/// The rule (`fidelity_rule`): per shape, the reference is the rung with the most spheres. A
/// rung agrees when, for every friction the reference was run at and every quantity (phi, z
/// without rattlers, and the fraction of bodies with a face-face contact when the results carry
/// it), its seed mean lies within the reference's seed spread (one sample standard deviation)
/// of the reference's mean. The chosen rung is the fewest spheres from which every richer rung
/// agrees too: agreement that comes and goes along the ladder is chance, not convergence.
#include <optional>
#include <string>
#include <vector>

#include "fig45_shear.hpp"
#include "results.hpp"
#include "stats.hpp"

namespace superdem::analysis {

inline constexpr std::size_t minimum_ladder = 3;

struct FidelityPoint {
  double s = 2.0;
  std::string fidelity;        ///< the campaign's name of the rung
  double spheres_per_body = 0;  ///< the rung's abscissa
  double mu = 0.0;
  SeedMean phi, z, cost_seconds, steps;
  std::optional<SeedMean> face_face;  ///< bodies with a face-face contact; when every seed has it
  bool cost_is_cpu = true;     ///< false when some seed only had wall-clock time
  std::vector<std::string> cases;
};

/// The rule's verdict for one shape.
struct FidelityChoice {
  double s = 2.0;
  std::string reference;        ///< the rung with the most spheres
  double reference_spheres = 0;
  std::string chosen;           ///< empty when no rung below the reference agrees
  double chosen_spheres = 0;
  double cost_ratio = 0;        ///< the reference's cost over the chosen rung's (summed over mu)
  /// One line per rung: which (mu, quantity) left the reference's spread, by how much.
  std::vector<std::string> verdicts;
  bool usable = true;           ///< false when the reference has one seed (no spread is known)
};

/// One point per (s, fidelity, mu) of the shapes with minimum_ladder or more fidelities, sorted by s, then
/// mu, then spheres per body (so that each (s, mu) series is contiguous). Throws (naming the file) when a result lacks bodies, spheres or
/// its performance block, or when one rung's seeds disagree on the spheres per body.
std::vector<FidelityPoint> reduce_fidelity(const CampaignResults& results);

/// The rule above, for every shape of `points`.
std::vector<FidelityChoice> fidelity_rule(const std::vector<FidelityPoint>& points);

/// fidelity_packing.csv, fidelity_rule.csv, fidelity_packing.gp into `folder`; gnuplot when
/// `plot`. Returns false (writing nothing) when no shape has minimum_ladder fidelities.
bool write_fidelity(const CampaignResults& results, const std::string& folder, bool plot);

/// The flow's speed/accuracy points: mu~ of one (s, mu, v_upp) at several fidelities (spheres
/// per clump) and time steps (dt / t_c), each the mean over its seeds, with the cost of a run.
/// Only (s, mu, v_upp) that were run at two or more fidelities or time steps are kept.
struct FlowFidelityPoint {
  double s = 2.0, mu = 0.0, v_upp = 0.0;
  double spheres_per_body = 0.0, dt_over_contact_time = 0.0;
  SeedMean mu_tilde, inertial_number, cost_seconds;
  std::vector<std::string> cases;
};

/// Sorted by s, mu, v_upp, dt / t_c, spheres per body. Throws (naming the file) when a result
/// lacks its counts, its time step or its performance block.
std::vector<FlowFidelityPoint> reduce_flow_fidelity(const ShearResults& results);

/// The rule for the flow, per (s, mu, v_upp): over fidelity at the time step run at the most
/// fidelities (reference: the most spheres), and over the time step at the fidelity run at the
/// most time steps (reference: the smallest dt, the choice: the largest dt from which every
/// smaller one agrees). Agreement as for the packings: the seed mean of mu~ within one seed
/// standard deviation of the reference's.
struct FlowChoice {
  double s = 2.0, mu = 0.0, v_upp = 0.0;
  std::string over;                  ///< "fidelity" or "dt"
  double reference = 0.0, chosen = 0.0;  ///< spheres per clump, or dt / t_c; chosen 0: none
  double cost_ratio = 0.0;           ///< the reference's cost over the chosen one's
  std::vector<std::string> verdicts;
  bool usable = true;
};
std::vector<FlowChoice> flow_fidelity_rule(const std::vector<FlowFidelityPoint>& points);

/// fidelity_flow.csv, fidelity_flow_rule.csv, fidelity_flow.gp into `folder`; gnuplot when
/// `plot`. Returns false (writing nothing) when no flow was run at two fidelities or time steps.
bool write_flow_fidelity(const ShearResults& results, const std::string& folder, bool plot);

}  // namespace superdem::analysis
