#include "measure/rheology.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <random>

#include "io/error.hpp"

namespace superdem {

namespace {

/// Levenberg-damped Gauss-Newton on weighted residuals r_k(p) = (model_k(p) - y_k) / sigma_k.
/// `model` fills the values and the Jacobian (rows: points, columns: parameters). Returns
/// whether the relative step fell below 1e-12; `covariance` is (J^T J)^-1 at the end.
template <class Model>
bool least_squares(const Model& model, const std::vector<double>& y, const std::vector<double>& sigma,
                   Eigen::VectorXd& p, Eigen::MatrixXd& covariance, double& chi2) {
  const int n = static_cast<int>(y.size()), m = static_cast<int>(p.size());
  Eigen::VectorXd f(n);
  Eigen::MatrixXd jac(n, m);
  auto cost = [&](const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd& J) {
    model(q, f, J);
    r.resize(n);
    for (int k = 0; k < n; ++k) {
      r(k) = (f(k) - y[k]) / sigma[k];
      J.row(k) /= sigma[k];
    }
    return r.squaredNorm();
  };
  Eigen::VectorXd r;
  double c = cost(p, r, jac);
  double lambda = 1e-3;
  bool converged = false;
  for (int it = 0; it < 500 && !converged; ++it) {
    const Eigen::MatrixXd a = jac.transpose() * jac;
    const Eigen::VectorXd g = jac.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 40; ++tries) {
      Eigen::MatrixXd damped = a;
      damped.diagonal() += lambda * a.diagonal().cwiseMax(1e-300);
      const Eigen::VectorXd step = damped.ldlt().solve(-g);
      const Eigen::VectorXd q = p + step;
      Eigen::VectorXd r2;
      Eigen::MatrixXd j2(n, m);
      const double c2 = cost(q, r2, j2);
      if (std::isfinite(c2) && c2 <= c) {
        converged = step.norm() <= 1e-12 * (1.0 + p.norm()) || c - c2 <= 1e-15 * (1.0 + c);
        p = q, r = r2, jac = j2, c = c2;
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) {
      converged = true;  // no downhill step at any damping: a minimum to rounding
      break;
    }
  }
  covariance = (jac.transpose() * jac).inverse();
  chi2 = c;
  return converged && covariance.allFinite();
}

/// Weighted polynomial least squares of degree `deg`; returns the coefficients.
Eigen::VectorXd polyfit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w, int deg) {
  const int n = static_cast<int>(x.size());
  Eigen::MatrixXd a(n, deg + 1);
  Eigen::VectorXd b(n);
  for (int k = 0; k < n; ++k) {
    const double s = std::sqrt(w[k]);
    for (int c = 0; c <= deg; ++c) a(k, c) = s * std::pow(x[k], c);
    b(k) = s * y[k];
  }
  return a.colPivHouseholderQr().solve(b);
}

struct Core {
  double mu0 = 0.0, d = 0.0, alpha = 0.0, intercept_vs_lowest = 0.0;
  double slope = 0.0;  // linear_intercept: the linear fit's slope
  bool ok = false;
};

double lowest_mu(const std::vector<RheologyPoint>& pts) {
  double lo = INFINITY;
  for (const auto& p : pts) lo = std::min(lo, p.mu);
  return lo;
}

/// c2 of the weighted quadratic fit of log(mu - mu0) against log I over the smallest-I points.
double curvature(const std::vector<RheologyPoint>& small, double mu0) {
  std::vector<double> x, y, w;
  for (const auto& p : small) {
    const double dm = p.mu - mu0;
    x.push_back(std::log(p.inertial_number));
    y.push_back(std::log(dm));
    w.push_back(dm * dm / (p.mu_error * p.mu_error));  // the error of log(mu - mu0) is sigma / (mu - mu0)
  }
  return polyfit(x, y, w, 2)(2);
}

Core fit_core(std::vector<RheologyPoint> pts, Mu0Rule rule, const RheologyOptions& o) {
  Core r;
  std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.inertial_number < b.inertial_number; });
  const double lowest = lowest_mu(pts);
  if (rule == Mu0Rule::linear_intercept) {
    std::vector<double> x, y, w;
    for (const auto& p : pts) x.push_back(p.inertial_number), y.push_back(p.mu), w.push_back(1.0 / (p.mu_error * p.mu_error));
    const Eigen::VectorXd line = polyfit(x, y, w, 1);
    r.mu0 = line(0);
    r.slope = line(1);
    r.intercept_vs_lowest = (r.mu0 - lowest) / lowest;
  } else {
    const std::vector<RheologyPoint> small(pts.begin(), pts.begin() + o.small_points);
    double lo = 0.0, hi = lowest;
    const double c_lo = curvature(small, lo);
    if (!(c_lo > 0.0)) return r;  // no curvature root in [0, min mu~)
    // Approach min mu~ from below until the curvature turns negative.
    double probe = hi;
    bool bracket = false;
    for (int k = 1; k <= 60; ++k) {
      probe = lowest - lowest * std::pow(0.5, k);
      if (curvature(small, probe) < 0.0) {
        hi = probe;
        bracket = true;
        break;
      }
      lo = probe;
    }
    if (!bracket) {
      // The curvature stays positive up to min mu~ (to 1e-18): not bracketed.
      return r;
    }
    for (int it = 0; it < 200 && hi - lo > 1e-15 * lowest; ++it) {
      const double mid = 0.5 * (lo + hi);
      (curvature(small, mid) > 0.0 ? lo : hi) = mid;
    }
    r.mu0 = 0.5 * (lo + hi);
  }
  std::vector<double> x, y, s;
  for (const auto& p : pts) x.push_back(p.inertial_number), y.push_back(p.mu - r.mu0), s.push_back(p.mu_error);
  r.ok = fit_power_law(x, y, s, r.d, r.alpha);
  return r;
}

}  // namespace

bool fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
                   double& d, double& alpha) {
  // Start from the log-log line through the positive points.
  std::vector<double> lx, ly, w;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (y[k] > 0.0) lx.push_back(std::log(x[k])), ly.push_back(std::log(y[k])), w.push_back(y[k] * y[k] / (sigma[k] * sigma[k]));
  if (lx.size() < 2) return false;
  const Eigen::VectorXd line = polyfit(lx, ly, w, 1);
  Eigen::VectorXd p(2);
  p << std::exp(line(0)), line(1);
  auto model = [&](const Eigen::VectorXd& q, Eigen::VectorXd& f, Eigen::MatrixXd& J) {
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double xa = std::pow(x[k], q(1));
      f(k) = q(0) * xa;
      J(k, 0) = xa;
      J(k, 1) = q(0) * xa * std::log(x[k]);
    }
  };
  Eigen::MatrixXd cov;
  double chi2 = 0.0;
  const bool ok = least_squares(model, y, sigma, p, cov, chi2);
  d = p(0), alpha = p(1);
  return ok;
}

RheologyFit fit_rheology(const std::vector<RheologyPoint>& points, Mu0Rule rule, const RheologyOptions& options) {
  const std::size_t need = rule == Mu0Rule::no_curvature ? std::max<std::size_t>(4, options.small_points) : 3;
  if (points.size() < need)
    throw Error("rheology", fmt::format("{} points; the {} rule needs at least {}", points.size(),
                                        rule == Mu0Rule::no_curvature ? "no-curvature" : "linear-intercept", need));
  if (rule == Mu0Rule::no_curvature && options.small_points < 4)
    throw Error("rheology", "small_points must be at least 4 (a quadratic through 3 points has no residual)");
  for (const auto& p : points)
    if (!(p.inertial_number > 0.0) || !(p.mu_error > 0.0) || !std::isfinite(p.mu))
      throw Error("rheology", "every point needs I > 0, a finite mu~ and an error > 0");
  RheologyFit f;
  f.rule = rule;
  f.points = static_cast<std::int64_t>(points.size());
  const Core core = fit_core(points, rule, options);
  if (!core.ok) throw Error("rheology", "the fit did not converge (no curvature root in [0, min mu~), or the power law)");
  f.mu0 = core.mu0, f.d = core.d, f.alpha = core.alpha, f.intercept_vs_lowest = core.intercept_vs_lowest;
  for (const auto& p : points) {
    const double r = (f.mu0 + f.d * std::pow(p.inertial_number, f.alpha) - p.mu) / p.mu_error;
    f.chi2 += r * r;
  }
  // Free three-parameter fit, from the rule's values.
  std::vector<double> y, s;
  for (const auto& p : points) y.push_back(p.mu), s.push_back(p.mu_error);
  Eigen::VectorXd p(3);
  p << f.mu0, f.d, f.alpha;
  auto model = [&](const Eigen::VectorXd& q, Eigen::VectorXd& v, Eigen::MatrixXd& J) {
    for (std::size_t k = 0; k < points.size(); ++k) {
      const double x = points[k].inertial_number, xa = std::pow(x, q(2));
      v(k) = q(0) + q(1) * xa;
      J(k, 0) = 1.0;
      J(k, 1) = xa;
      J(k, 2) = q(1) * xa * std::log(x);
    }
  };
  Eigen::MatrixXd cov;
  double free_chi2 = 0.0;
  if (points.size() > 3) {
    f.free_converged = least_squares(model, y, s, p, cov, free_chi2);
    f.free_mu0 = p(0), f.free_d = p(1), f.free_alpha = p(2);
    // Errors scaled by the reduced chi^2 when it exceeds 1 (the given errors are then too small).
    const double scale = std::max(1.0, free_chi2 / static_cast<double>(points.size() - 3));
    f.free_mu0_error = std::sqrt(scale * cov(0, 0));
    f.free_d_error = std::sqrt(scale * cov(1, 1));
    f.free_alpha_error = std::sqrt(scale * cov(2, 2));
  }
  // Parametric resampling for the errors. Where the points scatter about a least-squares fit by
  // more than their errors say (reduced chi^2 above 1: seeds at one rate differ by more than a
  // run's block error), every error is enlarged by the Birge ratio before drawing. The reduced
  // chi^2 is the smaller of the free fit's (n - 3 degrees of freedom) and, for the linear rule,
  // the line's (n - 2); not the rule's own fit, whose mu0 is not a least-squares value (the
  // no-curvature root can leave chi^2 several times n on data with the right errors).
  double reduced = INFINITY;
  if (f.free_converged) reduced = free_chi2 / static_cast<double>(points.size() - 3);
  if (rule == Mu0Rule::linear_intercept) {
    double line_chi2 = 0.0;
    for (const auto& pt : points) {
      const double r = (core.mu0 + core.slope * pt.inertial_number - pt.mu) / pt.mu_error;
      line_chi2 += r * r;
    }
    reduced = std::min(reduced, line_chi2 / static_cast<double>(points.size() - 2));
  }
  f.error_scale = std::isfinite(reduced) ? std::max(1.0, std::sqrt(reduced)) : 1.0;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> m0, dd, aa, sl;
  for (int k = 0; k < options.resamples; ++k) {
    std::vector<RheologyPoint> q = points;
    for (auto& pt : q) pt.mu += f.error_scale * pt.mu_error * gauss(rng);
    const Core c = fit_core(q, rule, options);
    if (!c.ok) continue;
    m0.push_back(c.mu0), dd.push_back(c.d), aa.push_back(c.alpha), sl.push_back(c.slope);
  }
  // Half the central 68.3% range (the standard deviation for a Gaussian): a few resampled sets
  // whose power law runs away (d to 1e7 where mu~ is flat) do not decide it, as they would an SD.
  auto spread = [](std::vector<double> v) -> double {
    if (v.size() < 2) return static_cast<double>(NAN);
    std::sort(v.begin(), v.end());
    auto at = [&](double q) {
      const double x = q * static_cast<double>(v.size() - 1);
      const std::size_t k = std::min(static_cast<std::size_t>(x), v.size() - 2);
      return v[k] + (x - static_cast<double>(k)) * (v[k + 1] - v[k]);
    };
    return 0.5 * (at(0.841345) - at(0.158655));
  };
  f.mu0_error = spread(m0), f.d_error = spread(dd), f.alpha_error = spread(aa);
  if (rule == Mu0Rule::linear_intercept) f.slope = core.slope, f.slope_error = spread(sl);
  return f;
}

nlohmann::json rheology_fit_json(const RheologyFit& f) {
  nlohmann::json j = {{"rule", f.rule == Mu0Rule::no_curvature ? "no_curvature" : "linear_intercept"},
                      {"mu0", f.mu0},
                      {"mu0_error", f.mu0_error},
                      {"d", f.d},
                      {"d_error", f.d_error},
                      {"alpha", f.alpha},
                      {"alpha_error", f.alpha_error},
                      {"chi2", f.chi2},
                      {"points", f.points},
                      {"free_fit",
                       {{"mu0", f.free_mu0},
                        {"mu0_error", f.free_mu0_error},
                        {"d", f.free_d},
                        {"d_error", f.free_d_error},
                        {"alpha", f.free_alpha},
                        {"alpha_error", f.free_alpha_error},
                        {"converged", f.free_converged}}}};
  j["error_scale"] = f.error_scale;
  if (f.rule == Mu0Rule::linear_intercept) {
    j["intercept_vs_lowest_mu"] = f.intercept_vs_lowest;
    j["slope"] = f.slope;
    j["slope_error"] = f.slope_error;
  }
  return j;
}

}  // namespace superdem
