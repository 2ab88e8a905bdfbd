#pragma once
/// The flow data of Figs. 4 and 5 (PHYSICS.md §6, §7.4-5): every finished shear case of a
/// campaign's results, grouped by shape and friction, with the study's rheology fit per group.
///
/// Guarantees: `read_shear_results(folder)` reads the campaign index (results.hpp) and the
/// `result.json` of every listed case; a case with a `shear` object is a flow point, a case
/// without `result.json` is listed as unfinished, any other finished case (a packing) is counted
/// and ignored. A damaged shear result (a key missing or of the wrong type, shapes of different
/// s in one case, an index parameter that disagrees with the case) is a superdem::Error naming
/// the file and the JSON path, before any figure is written.
///
/// Choices, with their reasons:
///  - mu~ of a point is `shear/mu` (the protocol's choice: the upper wall's |tau|/P, block
///    averaged over every step of the averaging window, the best sampled stress); the bulk slab's
///    mu~ is in the CSV beside it (the validation test shows the two agree).
///  - I is `shear/inertial_number/bulk` by default (the shear rate measured in the bulk, away
///    from the walls, PHYSICS.md §6); `nominal` (v_upp / gap) on request. The fit takes the
///    error of mu~ only (fit_rheology has no x errors); the error of I is in the CSV and drawn.
///  - Every case is its own point: seeds at the same v_upp are independent measurements and
///    enter the weighted fit separately (no seed average is needed for a fit).
///  - The rule for mu~0 is the study's (src/measure/rheology.hpp): `no_curvature` for mu = 0,
///    `linear_intercept` for mu > 0. A group with too few points for its rule, or whose fit does
///    not converge, is drawn without a fit and says why in the fit table (not an error: a
///    partial campaign still gets its figure).
///  - A case whose steady state was not detected (`steady_state/detected` false: averaged after
///    `max_transient_strain` anyway) is kept, flagged in the CSV and reported on stdout.
#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "measure/rheology.hpp"
#include "results.hpp"

namespace superdem::analysis {

/// Which shear rate makes the inertial number I = 2 gammadot a sqrt(rho / Pxx).
enum class RateChoice { bulk, nominal };

/// One finished shear case.
struct ShearCase {
  std::string id;
  std::string result_file;
  double s = 2.0;            ///< every shape's superball exponent (2 for a sphere)
  std::string fidelity;      ///< the index's `fidelity` parameter; empty when not a parameter
  double mu = 0.0;           ///< sphere friction, /case/contact/mu
  long seed = 1;
  double v_upp = 0.0;        ///< upper wall speed, a / tau
  double pressure = 0.0;     ///< Pxx a / kn
  double gap = 0.0;          ///< mean wall-to-wall gap, a
  double inertial_number = 0.0, inertial_number_error = 0.0;  ///< the chosen rate's I
  double inertial_number_bulk = 0.0, inertial_number_nominal = 0.0;
  double mu_tilde = 0.0, mu_tilde_error = 0.0;            ///< shear/mu (upper wall)
  double mu_tilde_bulk = 0.0, mu_tilde_bulk_error = 0.0;  ///< shear/bulk/mu
  bool steady = true;        ///< shear/steady_state/detected
  long bodies = 0, spheres = 0;       ///< result.json's counts; 0 when the result does not say
  double dt_over_contact_time = 0.0;  ///< /case/dt over /case/contact_time; 0 when not recorded
  nlohmann::json performance;         ///< result.json's `performance`; null when absent
};

struct ShearResults {
  std::string folder, name;
  std::vector<ShearCase> cases;       ///< in the index's order
  std::vector<SkippedCase> unfinished;
  int other_cases = 0;                ///< finished cases that are not shear runs
};

ShearResults read_shear_results(const std::string& folder, RateChoice rate = RateChoice::bulk);

/// Several campaigns' flows read as one, as read_campaign_results(folders) does (results.hpp):
/// ids prefixed with the campaign's name when there are two or more folders.
ShearResults read_shear_results(const std::vector<std::string>& folders, RateChoice rate = RateChoice::bulk);

/// One (s, fidelity, mu) group: its points (sorted by I) and the rheology fit.
/// One upper-wall speed of a group: the mean over its cases (seeds) of I and mu~, with the
/// larger of the propagated block error sqrt(sum sigma^2) / n and the seeds' standard error
/// SD / sqrt(n).
struct RateMean {
  double v_upp = 0.0;
  int cases = 0;
  superdem::RheologyPoint point;
};

struct RheologyGroup {
  int series = 0;           ///< 0, 1, ... in the order of the groups
  std::string label;        ///< "s = 2; mu = 0"
  std::string shape_label;  ///< "s = 2"
  double s = 2.0;
  std::string fidelity;
  double mu = 0.0;
  std::vector<const ShearCase*> points;
  /// What the fit takes: one point per upper-wall speed, sorted by I.
  std::vector<RateMean> rates;
  Mu0Rule rule = Mu0Rule::no_curvature;
  std::optional<RheologyFit> fit;
  std::string no_fit_reason;  ///< why `fit` is empty
};

/// Groups sorted by s, fidelity (star last), mu; each fitted by its rule. `small_points` 0
/// takes every point of a group for the no-curvature rule (the figures' default).
std::vector<RheologyGroup> fit_groups(const ShearResults& results,
                                      const superdem::RheologyOptions& options = {});

/// The rule's name as in rheology_fit_json: "no_curvature", "linear_intercept".
std::string rule_name(Mu0Rule rule);

/// The points each fit took (`rates`): series, label, v_upp, cases, I, mu~ and its error.
std::string fit_points_csv(const std::vector<RheologyGroup>& groups);

/// The fit table shared by Figs. 4 and 5: one row per group (empty fit columns and the reason
/// when a group has no fit).
std::string fits_csv(const std::vector<RheologyGroup>& groups);

/// Options of the shear figures' command line.
struct ShearFigureOptions {
  RateChoice rate = RateChoice::bulk;
  superdem::RheologyOptions fit;
};

using ShearFigureWriter = std::function<void(const ShearResults&, const std::vector<RheologyGroup>&,
                                             const std::string& folder, bool plot)>;

/// The main() of superdem-fig4 and superdem-fig5: `superdem-figN RESULTS [-o DIR] [--no-plot]
/// [--rate bulk|nominal] [--small-points N]`. Exit codes as analysis/figure_main.hpp: 0 written,
/// 2 bad input or a damaged result (one line naming the file), 3 internal error, 5 no finished
/// shear case (one line saying what the folder holds instead).
int shear_figure_main(int argc, char** argv, const std::string& figure,
                      const std::string& description, const ShearFigureWriter& write);

/// Gnuplot point type of a shape (filled; the open one is this minus 1), the same map as Fig. 2.
int shape_point(double s);

}  // namespace superdem::analysis
