#pragma once
/// The mu(I) rheology fit mu~ = mu0 + d I^alpha (PHYSICS.md §6) with uncertainties, and the
/// study's two rules for mu0:
///  - frictional data (`linear_intercept`): mu0 is the intercept of a weighted linear fit of mu~
///    against I (alpha = 1); the study checks that it agrees within 1.5% with the lowest measured
///    mu~, and the result reports that check;
///  - frictionless data (`no_curvature`): mu0 is the value that removes the curvature of
///    log(mu~ - mu0) against log I at small I: the quadratic coefficient of a weighted fit of
///    log(mu~ - mu0) = c0 + c1 log I + c2 (log I)^2 over the `small_points` smallest I is zero.
///    c2(mu0) is found by bisection on (mu0 lower bound, min mu~) (it grows as mu0 nears
///    min mu~, where log(mu~ - mu0) plunges at small I).
/// With mu0 fixed by its rule, (d, alpha) come from Gauss-Newton (Levenberg-damped) weighted
/// least squares of mu~ - mu0 = d I^alpha. Uncertainties: parametric resampling, the whole rule
/// repeated on `resamples` data sets drawn with each point's error (Gaussian, fixed seed), so
/// the error of mu0 propagates into d and alpha; each error is half the central 68.3% range of
/// the resampled values (a standard deviation for Gaussian scatter, and not decided by the few
/// sets whose power law runs away where mu~ is flat). When the points scatter about the fit more
/// than their errors say (reduced chi^2 > 1 of the free fit, or of the linear rule's line; e.g.
/// seeds at one rate), the errors drawn are enlarged by the Birge ratio sqrt(chi^2 / dof)
/// (`error_scale`). The linear rule also
/// reports its line's slope (d at alpha = 1) with its resampled error. A free
/// three-parameter fit (mu0, d, alpha) with its covariance (J^T W J)^-1 is reported beside it.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace superdem {

struct RheologyPoint {
  double inertial_number = 0.0;
  double mu = 0.0;
  double mu_error = 0.0;  ///< one standard deviation; > 0
};

enum class Mu0Rule { linear_intercept, no_curvature };

struct RheologyFit {
  Mu0Rule rule = Mu0Rule::no_curvature;
  double mu0 = 0.0, d = 0.0, alpha = 0.0;
  double mu0_error = 0.0, d_error = 0.0, alpha_error = 0.0;
  double chi2 = 0.0;           ///< of mu~ = mu0 + d I^alpha with the fitted values
  std::int64_t points = 0;
  /// linear_intercept: (mu0 - min mu~) / min mu~ (the study's 1.5% check).
  double intercept_vs_lowest = 0.0;
  /// linear_intercept: the slope of the linear fit (d with alpha = 1), and its error.
  double slope = 0.0, slope_error = 0.0;
  /// The factor applied to the points' errors in the resampling: max(1, sqrt(reduced chi^2)).
  double error_scale = 1.0;
  // The free fit of all three parameters.
  double free_mu0 = 0.0, free_d = 0.0, free_alpha = 0.0;
  double free_mu0_error = 0.0, free_d_error = 0.0, free_alpha_error = 0.0;
  bool free_converged = false;
};

struct RheologyOptions {
  int small_points = 4;       ///< no_curvature: the points at smallest I whose curvature is removed
  int resamples = 200;        ///< for the uncertainties
  std::uint64_t seed = 12345;
};

/// Fits; throws superdem::Error("rheology", ...) on too few points (fewer than 3, or fewer than
/// small_points for no_curvature) or non-positive I or errors.
RheologyFit fit_rheology(const std::vector<RheologyPoint>& points, Mu0Rule rule, const RheologyOptions& options = {});

/// (d, alpha) of y = d x^alpha by weighted Gauss-Newton (x > 0, y > 0 expected; points with
/// y <= 0 still count through their residuals). Returns false when it does not converge.
bool fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
                   double& d, double& alpha);

nlohmann::json rheology_fit_json(const RheologyFit& f);

}  // namespace superdem
