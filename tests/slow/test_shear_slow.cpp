// The mu(I) law of frictionless spheres against Peyneau & Roux (2008): mu0 about 0.10, alpha near
// 0.5, d about 5 mu0 (PHYSICS.md §8), from four shear rates of the small cell of
// tests/validation/test_shear.cpp (187 bidisperse spheres, 12 x 7 a, gap about 22 a), with the
// study's no-curvature rule for mu0 (measure/rheology.hpp). Slow: the smallest rate needs about
// 5e6 steps. The tolerances are those of a small cell (the full check is the campaign).
#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "measure/rheology.hpp"
#include "protocols/shear.hpp"

using namespace superdem;

TEST(ShearSlow, FrictionlessSpheresMuOfIFollowsPeyneauRoux) {
  std::vector<RheologyPoint> points;
  for (double v_upp : {0.1, 0.3, 1.0, 3.0}) {
    const nlohmann::json j = {
        {"shapes", {{{"name", "small"}, {"sphere", 1.0}}, {{"name", "large"}, {"sphere", 1.4}}}},
        {"bodies", {{{"shape", "small"}, {"count", 137}}, {{"shape", "large"}, {"count", 50}}}},
        {"box", {{"size", {60.0, 12.0, 7.0}}, {"x", "walls"}}},
        {"contact", {{"mu", 0.0}}},
        {"seed", 1},
        {"protocol",
         {{"type", "shear"}, {"pressure", 1e-3}, {"v_upp", v_upp}, {"fill_gamma_factor", 11.0},
          {"average_strain", 3.0}, {"max_transient_strain", 8.0}}}};
    const CaseConfig c = read_case(j, ".");
    Simulation sim(initial_state(c), c.settings);
    ShearProtocol protocol(read_shear_settings(c.protocol, "/protocol"));
    while (!protocol.advance(sim)) {
    }
    const nlohmann::json r = protocol.result(sim);
    const double i = r["inertial_number"]["bulk"]["mean"].get<double>();
    const double mu = r["mu"]["mean"].get<double>(), err = r["mu"]["error"].get<double>();
    std::printf("v_upp %.2f: I = %.4g, mu~ = %.4f +- %.4f\n", v_upp, i, mu, err);
    points.push_back({i, mu, err});
  }
  const RheologyFit f = fit_rheology(points, Mu0Rule::no_curvature, {.small_points = 4, .resamples = 200});
  std::printf("%s\n", rheology_fit_json(f).dump(1).c_str());
  EXPECT_NEAR(f.mu0, 0.10, 0.03);
  EXPECT_NEAR(f.alpha, 0.5, 0.2);
}
