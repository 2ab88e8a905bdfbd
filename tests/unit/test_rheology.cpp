// The mu(I) fit on synthetic data of known parameters with Gaussian noise (measure/rheology.hpp):
// the no-curvature rule (frictionless data) and the linear-intercept rule (frictional data) must
// recover mu0, d and alpha within their reported errors (3 sigma), and the reported errors must be
// of the size of the true scatter (checked over independent noise realisations).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "io/error.hpp"
#include "measure/rheology.hpp"

using namespace superdem;

namespace {

std::vector<RheologyPoint> synthetic(double mu0, double d, double alpha, double rel_noise, std::uint64_t seed,
                                     double i_lo = 1e-4, double i_hi = 0.1, int n = 12) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<RheologyPoint> pts;
  for (int k = 0; k < n; ++k) {
    const double i = i_lo * std::pow(i_hi / i_lo, k / double(n - 1));
    const double mu = mu0 + d * std::pow(i, alpha);
    const double sigma = rel_noise * mu;
    pts.push_back({i, mu + sigma * g(rng), sigma});
  }
  return pts;
}

}  // namespace

TEST(Rheology, PowerLawFitIsExactOnExactData) {
  std::vector<double> x, y, s;
  for (int k = 0; k < 8; ++k) {
    x.push_back(std::pow(10.0, -4 + 0.4 * k));
    y.push_back(0.7 * std::pow(x.back(), 0.45));
    s.push_back(1e-3);
  }
  double d = 0, alpha = 0;
  ASSERT_TRUE(fit_power_law(x, y, s, d, alpha));
  EXPECT_NEAR(d, 0.7, 1e-9);
  EXPECT_NEAR(alpha, 0.45, 1e-9);
}

TEST(Rheology, NoCurvatureRuleFindsTheTrueMu0OnExactData) {
  // Frictionless spheres' values (Peyneau & Roux): mu0 = 0.1, d = 5 mu0, alpha = 0.5.
  std::vector<RheologyPoint> exact = synthetic(0.1, 0.5, 0.5, 1e-12, 1);
  for (auto& p : exact) p.mu = 0.1 + 0.5 * std::sqrt(p.inertial_number), p.mu_error = 1e-4;
  const RheologyFit f = fit_rheology(exact, Mu0Rule::no_curvature, {.small_points = 4, .resamples = 0});
  EXPECT_NEAR(f.mu0, 0.1, 1e-7);
  EXPECT_NEAR(f.d, 0.5, 1e-5);
  EXPECT_NEAR(f.alpha, 0.5, 1e-5);
}

TEST(Rheology, NoCurvatureRuleRecoversParametersFromNoisyData) {
  // 0.2% noise, as block-averaged mu~ of long runs. Over 20 realisations: the truth lies within
  // 4 reported sigma every time and within 3 sigma at least 18 times (mu0 from a curvature root
  // is not exactly Gaussian), and the spread of mu0 matches its reported error within a factor 2.
  std::vector<double> mu0s;
  double reported = 0.0;
  int beyond3 = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const auto pts = synthetic(0.1, 0.5, 0.5, 2e-3, 100 + trial);
    const RheologyFit f = fit_rheology(pts, Mu0Rule::no_curvature, {.small_points = 5, .resamples = 100, .seed = 7});
    const double z[] = {std::abs(f.mu0 - 0.1) / f.mu0_error, std::abs(f.alpha - 0.5) / f.alpha_error,
                        std::abs(f.d - 0.5) / f.d_error};
    for (double v : z) {
      EXPECT_LT(v, 4.0) << "trial " << trial;
      if (v > 3.0) ++beyond3;
    }
    mu0s.push_back(f.mu0);
    reported += f.mu0_error / 20.0;
  }
  EXPECT_LE(beyond3, 2);
  double m = 0, s = 0;
  for (double v : mu0s) m += v / mu0s.size();
  for (double v : mu0s) s += (v - m) * (v - m) / (mu0s.size() - 1);
  s = std::sqrt(s);
  EXPECT_GT(reported, 0.5 * s);
  EXPECT_LT(reported, 2.0 * s);
}

TEST(Rheology, LinearInterceptRuleForFrictionalData) {
  // Frictional: alpha = 1 (mu0 = 0.38, d = 1.2), I from 1e-3 to 0.1, 0.3% noise.
  const auto pts = synthetic(0.38, 1.2, 1.0, 3e-3, 5, 1e-3, 0.1, 8);
  const RheologyFit f = fit_rheology(pts, Mu0Rule::linear_intercept, {.resamples = 200});
  EXPECT_LT(std::abs(f.mu0 - 0.38), 3.0 * f.mu0_error);
  EXPECT_LT(std::abs(f.alpha - 1.0), 3.0 * f.alpha_error);
  EXPECT_LT(std::abs(f.d - 1.2), 3.0 * f.d_error);
  // The study's check: the intercept lies within 1.5% of the lowest measured mu~ (here the lowest
  // I = 1e-3 adds d I = 0.0012, 0.3% of mu0).
  EXPECT_LT(std::abs(f.intercept_vs_lowest), 0.015);
  // The free fit agrees.
  EXPECT_TRUE(f.free_converged);
  EXPECT_LT(std::abs(f.free_mu0 - 0.38), 3.0 * f.free_mu0_error);
}

TEST(Rheology, ErrorsTooSmallForTheScatterAreEnlarged) {
  // The points scatter by 3 times the errors they state (seeds differing by more than a run's
  // block error). Over 20 realisations the reported mu0 and slope errors must still match the
  // true spread within a factor 2: the Birge ratio (about 3 here) enlarges them; without it
  // they would be 3 times too small.
  std::vector<double> mu0s, slopes;
  double reported_mu0 = 0.0, reported_slope = 0.0, scale = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    auto pts = synthetic(0.38, 1.2, 1.0, 6e-3, 300 + trial, 1e-3, 0.1, 10);
    for (auto& p : pts) p.mu_error /= 3.0;
    const RheologyFit f = fit_rheology(pts, Mu0Rule::linear_intercept, {.resamples = 200, .seed = 9});
    mu0s.push_back(f.mu0), slopes.push_back(f.slope);
    reported_mu0 += f.mu0_error / 20.0, reported_slope += f.slope_error / 20.0, scale += f.error_scale / 20.0;
  }
  auto sd = [](const std::vector<double>& v) {
    double m = 0, s = 0;
    for (double x : v) m += x / v.size();
    for (double x : v) s += (x - m) * (x - m) / (v.size() - 1);
    return std::sqrt(s);
  };
  EXPECT_GT(scale, 2.0);
  EXPECT_LT(scale, 4.0);
  EXPECT_GT(reported_mu0, 0.5 * sd(mu0s));
  EXPECT_LT(reported_mu0, 2.0 * sd(mu0s));
  EXPECT_GT(reported_slope, 0.5 * sd(slopes));
  EXPECT_LT(reported_slope, 2.0 * sd(slopes));
}

TEST(Rheology, BadInputIsAnError) {
  EXPECT_THROW(fit_rheology({{0.01, 0.2, 0.01}, {0.1, 0.3, 0.01}}, Mu0Rule::linear_intercept), Error);
  EXPECT_THROW(fit_rheology({{0.0, 0.2, 0.01}, {0.01, 0.25, 0.01}, {0.1, 0.3, 0.01}, {0.2, 0.35, 0.01}},
                            Mu0Rule::no_curvature),
               Error);
  EXPECT_THROW(fit_rheology({{0.001, 0.2, 0.0}, {0.01, 0.25, 0.01}, {0.1, 0.3, 0.01}}, Mu0Rule::linear_intercept), Error);
}
