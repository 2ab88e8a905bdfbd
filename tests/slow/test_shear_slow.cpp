// The mu(I) law of frictionless spheres against Peyneau & Roux (2008): mu0 about 0.10, alpha near
// 0.5 (PHYSICS.md §8), from the reduced campaign's cell and estimator
// (campaigns/reduced_shear_spheres.json at mu = 0: its base case, the bidisperse 187-sphere cell
// with a gap of about 22 a, its seven upper-wall speeds and two seeds, one point per speed from
// the seeds' mean, and the no-curvature rule over every point; analysis/fig45_shear.cpp). Slow:
// fourteen runs, the smallest speed about as costly as the others together. The tolerances are
// those of a small cell (figures/README.md, Fig. 4: mu0 = 0.104 +- 0.014, alpha = 0.39 +- 0.09).
//
// Until 2026-12-24 the test took four speeds (I = 1e-3 to 0.024) and one seed, and the
// no-curvature rule over those four had no root: over so narrow a range the lowest point, within
// its error, decided whether log(mu~ - mu0) against log I could be made straight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "measure/rheology.hpp"
#include "protocols/shear.hpp"
#include "stats.hpp"

using namespace superdem;

TEST(ShearSlow, FrictionlessSpheresMuOfIFollowsPeyneauRoux) {
  const std::filesystem::path base = std::filesystem::path(SUPERDEM_SOURCE_DIR) / "campaigns/cases/shear_spheres_mu0_v0.3.json";
  std::ifstream in(base);
  ASSERT_TRUE(in) << base;
  const nlohmann::json base_case = nlohmann::json::parse(in);
  ASSERT_EQ(base_case["contact"]["mu"].get<double>(), 0.0);
  std::vector<RheologyPoint> points;
  for (double v_upp : {0.1, 0.3, 0.6, 1.0, 2.0, 3.0, 10.0}) {
    std::vector<double> is, mus;
    double block = 0.0;
    for (int seed : {1, 2}) {
      nlohmann::json j = base_case;
      j["protocol"]["v_upp"] = v_upp;
      j["seed"] = seed;
      const CaseConfig c = read_case(j, base.parent_path().string());
      Simulation sim(initial_state(c), c.settings);
      ShearProtocol protocol(read_shear_settings(c.protocol, "/protocol"));
      while (!protocol.advance(sim)) {
      }
      const nlohmann::json r = protocol.result(sim);
      is.push_back(r["inertial_number"]["bulk"]["mean"].get<double>());
      mus.push_back(r["mu"]["mean"].get<double>());
      const double err = r["mu"]["error"].get<double>();
      block += err * err;
      std::printf("v_upp %.2f seed %d: I = %.4g, mu~ = %.4f +- %.4f\n", v_upp, seed, is.back(), mus.back(), err);
    }
    // The seeds' mean, with the larger of the runs' own error and the seeds' standard error
    // (analysis/fig45_shear.cpp's point per speed).
    const analysis::SeedMean mu = analysis::seed_mean(mus);
    points.push_back({analysis::seed_mean(is).mean, mu.mean, std::max(std::sqrt(block) / mu.n, mu.sem)});
  }
  const RheologyFit f = fit_rheology(points, Mu0Rule::no_curvature,
                                     {.small_points = static_cast<int>(points.size()), .resamples = 200});
  std::printf("%s\n", rheology_fit_json(f).dump(1).c_str());
  EXPECT_NEAR(f.mu0, 0.10, 0.03);
  EXPECT_NEAR(f.alpha, 0.5, 0.2);
}
