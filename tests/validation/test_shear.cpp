// Plane shear of frictionless bidisperse spheres between rough walls (protocols/shear.hpp,
// issue 7), a small cell (187 spheres, 12 x 7 a cross-section, gap about 22 a, I about 1e-2):
//  - no slip: the near-wall velocity profile meets each wall's velocity at the frozen layer's
//    edge (within 10% of v_upp), and the first mobile layer moves with its wall;
//  - momentum balance: the shear stress on the two walls, and on the walls and in the bulk
//    (contact + kinetic stress of a slab away from the walls), agree within their errors, and
//    the normal stress equals the servo's target Pxx on both walls and in the bulk;
//  - frictionless spheres follow Peyneau & Roux (2008): mu~ = 0.1 + 0.5 I^0.5 (mu0 = 0.1,
//    d = 5 mu0, alpha = 0.5; PHYSICS.md §8), here within 0.03 (a small cell);
//  - the protocol's state round-trips through its JSON: a copy continues bit for bit;
//  - mu~ is the ratio of the mean stresses per block, not the mean of per-sample ratios (a series
//    whose two estimators differ by a known amount), and wall and bulk mu~ agree.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <tuple>
#include <vector>

#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "io/error.hpp"
#include "protocols/shear.hpp"

using namespace superdem;

namespace {

nlohmann::json shear_case(double mu, double v_upp) {
  return {{"shapes", {{{"name", "small"}, {"sphere", 1.0}}, {{"name", "large"}, {"sphere", 1.4}}}},
          {"bodies", {{{"shape", "small"}, {"count", 137}}, {{"shape", "large"}, {"count", 50}}}},
          {"box", {{"size", {60.0, 12.0, 7.0}}, {"x", "walls"}}},
          {"contact", {{"mu", mu}}},
          {"seed", 1},
          {"protocol",
           {{"type", "shear"},
            {"pressure", 1e-3},
            {"v_upp", v_upp},
            {"fill_gamma_factor", 11.0},
            {"average_strain", 2.0},
            {"window_strain", 1.0},
            {"min_transient_strain", 1.0},
            {"max_transient_strain", 6.0}}}};
}

struct Sheared {
  nlohmann::json result;
  double seconds = 0.0;
};

const Sheared& frictionless() {
  static const Sheared run = [] {
    const CaseConfig c = read_case(shear_case(0.0, 1.0), ".");
    Simulation sim(initial_state(c), c.settings);
    ShearProtocol protocol(read_shear_settings(c.protocol, "/protocol"));
    const auto start = std::chrono::steady_clock::now();
    while (!protocol.advance(sim)) {
    }
    Sheared s;
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    s.result = protocol.result(sim);
    return s;
  }();
  return run;
}

/// The case's settings with a fill that ends fast (its quality is not what these tests test).
ShearSettings quick_fill_settings(const CaseConfig& c) {
  ShearSettings settings = read_shear_settings(c.protocol, "/protocol");
  settings.fill_hold_time = 0.1;
  settings.fill_tolerance = 0.5;
  return settings;
}

/// Advances through the fill (at most 100,000 intervals).
void run_fill(ShearProtocol& protocol, Simulation& sim) {
  for (int k = 0; k < 100000 && protocol.phase() == ShearPhase::fill; ++k) protocol.advance(sim);
}

double mean(const nlohmann::json& j) { return j.at("mean").get<double>(); }
double error(const nlohmann::json& j) { return j.at("error").get<double>(); }

}  // namespace

TEST(Shear, SteadyStateIsDetected) {
  const nlohmann::json& r = frictionless().result;
  EXPECT_TRUE(r["steady_state"]["detected"].get<bool>()) << r["steady_state"].dump();
  std::printf("shear run: %.1f s; steady at strain %.2f\n", frictionless().seconds,
              r["steady_state"]["strain_at_start_of_average"].get<double>());
}

TEST(Shear, NoSlipAtTheRoughWalls) {
  // The near-wall velocity profile, extrapolated to the frozen layer's edge, meets the wall's
  // velocity within 10% of v_upp (a flat frictionless wall lets such a layer slide at a large
  // fraction of v_upp); and the first mobile layer moves with its wall, not with the middle.
  const nlohmann::json& r = frictionless().result;
  const double lower = r["wall_slip"]["lower"].get<double>(), upper = r["wall_slip"]["upper"].get<double>();
  std::printf("wall slip (v_upp = 1): lower %.4f, upper %.4f; first layer relative to its wall: %.4f, %.4f\n", lower,
              upper, r["first_layer"]["relative_lower"].get<double>(), r["first_layer"]["relative_upper"].get<double>());
  EXPECT_LT(std::abs(lower), 0.1);
  EXPECT_LT(std::abs(upper), 0.1);
  EXPECT_LT(std::abs(r["first_layer"]["relative_lower"].get<double>()), 0.25);
  EXPECT_LT(std::abs(r["first_layer"]["relative_upper"].get<double>()), 0.25);
}

TEST(Shear, WallAndBulkStressesAgree) {
  const nlohmann::json& r = frictionless().result;
  const nlohmann::json& w = r["wall_stress"];
  const nlohmann::json& b = r["bulk"];
  auto agree = [](const nlohmann::json& x, const nlohmann::json& y, const char* what) {
    const double tol = 3.0 * std::hypot(error(x), error(y));
    std::printf("%s: %.3f +- %.3f vs %.3f +- %.3f\n", what, mean(x), error(x), mean(y), error(y));
    EXPECT_LT(std::abs(mean(x) - mean(y)), tol) << what;
  };
  agree(w["tau_upper"], w["tau_lower"], "shear stress, upper vs lower wall");
  agree(w["tau_upper"], b["sigma_xy"], "shear stress, upper wall vs bulk");
  agree(w["p_upper"], b["sigma_xx"], "normal stress, upper wall vs bulk");
  agree(w["p_upper"], w["p_lower"], "normal stress, upper vs lower wall");
  agree(r["mu"], b["mu"], "mu~, upper wall vs bulk");
  // The servo holds Pxx = 1e-3 kn = 200.
  EXPECT_LT(std::abs(mean(w["p_upper"]) - 200.0), 3.0 * error(w["p_upper"]));
  // The bulk stress is symmetric for spheres (torque balance of frictionless contacts).
  EXPECT_NEAR(mean(b["sigma_xy"]), mean(b["sigma_yx"]), 1e-9 * std::abs(mean(b["sigma_xy"])));
}

TEST(Shear, FrictionlessSpheresFollowPeyneauRoux) {
  const nlohmann::json& r = frictionless().result;
  const double i = mean(r["inertial_number"]["bulk"]);
  const double mu = mean(r["mu"]);
  const double expected = 0.1 + 0.5 * std::sqrt(i);
  std::printf("I = %.4g (nominal %.4g), mu~ = %.4f +- %.4f (wall), %.4f +- %.4f (bulk); Peyneau-Roux %.4f\n", i,
              r["inertial_number"]["nominal"].get<double>(), mu, error(r["mu"]), mean(r["bulk"]["mu"]),
              error(r["bulk"]["mu"]), expected);
  EXPECT_GT(i, 1e-3);
  EXPECT_LT(i, 3e-2);
  EXPECT_NEAR(mu, expected, 0.03);
}

TEST(Shear, WallFrictionIsTheRatioOfTheMeanStressesOfEachBlock) {
  // tau = 3 throughout while P alternates 1, 3: the mean of the per-sample ratios is 2 (the
  // estimator before 2026-12-19), the ratio of the means 3 / 2. Four blocks of six samples.
  std::vector<double> tau(24, -3.0), p(24);
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = k % 2 == 0 ? 1.0 : 3.0;
  const MeanError alternating = wall_friction(tau, p, 0, 24, 4);
  EXPECT_DOUBLE_EQ(alternating.mean, 1.5);
  EXPECT_DOUBLE_EQ(alternating.error, 0.0);
  // Blocks of different ratios: block b has tau = b + 1, P = 2 (mu 0.5, 1, 1.5, 2; mean 1.25,
  // standard error sqrt(var / n) = sqrt((0.5625 + 0.0625) * 2 / 3 / 4)).
  for (std::size_t k = 0; k < tau.size(); ++k) {
    tau[k] = static_cast<double>(k / 6 + 1);
    p[k] = 2.0;
  }
  const MeanError blocks = wall_friction(tau, p, 0, 24, 4);
  EXPECT_DOUBLE_EQ(blocks.mean, 1.25);
  EXPECT_NEAR(blocks.error, std::sqrt((0.5625 + 0.0625) * 2.0 / 3.0 / 4.0), 1e-15);
  // Only the samples [first, last) count: the first six (block 0) dropped, three blocks of six.
  EXPECT_DOUBLE_EQ(wall_friction(tau, p, 6, 24, 3).mean, 1.5);
  // Fewer samples than blocks: nothing to average.
  EXPECT_EQ(wall_friction(tau, p, 0, 3, 4).mean, 0.0);
}

TEST(Shear, ProtocolStateRoundTripsBitForBit) {
  // Mid-fill and mid-shear: a copy of the simulation and of the protocol's JSON state continues
  // exactly as the original.
  const CaseConfig c = read_case(shear_case(0.5, 1.0), ".");
  Simulation sim(initial_state(c), c.settings);
  const ShearSettings settings = quick_fill_settings(c);
  ShearProtocol protocol(settings);
  run_fill(protocol, sim);
  ASSERT_EQ(protocol.phase(), ShearPhase::shear);
  for (int k = 0; k < 20; ++k) protocol.advance(sim);
  Simulation copy(sim.snapshot(), sim.settings());
  ShearProtocol restored(settings);
  restored.restore(nlohmann::json::parse(protocol.state_json().dump()));
  for (int k = 0; k < 20; ++k) {
    protocol.advance(sim);
    restored.advance(copy);
  }
  for (std::size_t b = 0; b < sim.state().bodies.size(); ++b) {
    ASSERT_EQ(sim.state().bodies.position[b], copy.state().bodies.position[b]) << b;
    ASSERT_EQ(sim.state().bodies.velocity[b], copy.state().bodies.velocity[b]) << b;
  }
  EXPECT_EQ(sim.state().walls[1].point, copy.state().walls[1].point);
  EXPECT_EQ(protocol.state_json().dump(), restored.state_json().dump());
}

TEST(Shear, TheServoAnswersAStressExcessAtTheStudysRateInAnyCrossSection) {
  // dx/dt = (P - Pxx) A / Gamma with Gamma = 44 (m / tau) (A / 700 a^2): the same stress excess
  // moves the wall at the same speed in a 12 x 7 a cell and in one of four times its area, the
  // speed the study's Gamma = 44 m / tau gives its 70 x 10 a wall. gamma_area = 0 keeps Gamma
  // at 44 m / tau, and the small cell's wall then answers 700 / 84 times more slowly.
  const double m = 4.0 * M_PI / 3.0, tau = std::sqrt(m / 2e5);  // the small sphere, kn = 2e5
  const double excess = 0.5e-3 * 2e5;                            // P - Pxx in force / area
  const double study_speed = excess * 700.0 / (44.0 * m / tau);
  for (const double scale : {1.0, 2.0}) {
    nlohmann::json j = shear_case(0.0, 1.0);
    j["box"]["size"] = {60.0, 12.0 * scale, 7.0 * scale};
    j["bodies"] = {{{"shape", "small"}, {"count", 10}}, {{"shape", "large"}, {"count", 4}}};
    const CaseConfig c = read_case(j, ".");
    const Simulation sim(initial_state(c), c.settings);
    const double area = 84.0 * scale * scale;
    EXPECT_NEAR(excess * area / ShearProtocol::servo_gamma(sim, 44.0, 700.0), study_speed, 1e-12 * study_speed) << scale;
    EXPECT_NEAR(excess * area / ShearProtocol::servo_gamma(sim, 44.0, 0.0), study_speed * area / 700.0,
                1e-12 * study_speed)
        << scale;
  }
}

TEST(Shear, ARoughWallTooSparseIsRefusedWhenTheFillEnds) {
  // The frictionless run's layers cover 0.7-0.8 of each wall (equal-volume discs); asking for
  // more than a layer can cover stops the run at the end of the fill with the key to change.
  const nlohmann::json& walls = frictionless().result["rough_walls"];
  for (const char* key : {"coverage_lower", "coverage_upper"}) {
    EXPECT_GT(walls[key].get<double>(), 0.4) << walls.dump();
    EXPECT_LT(walls[key].get<double>(), 0.9) << walls.dump();
  }
  const CaseConfig c = read_case(shear_case(0.0, 1.0), ".");
  Simulation sim(initial_state(c), c.settings);
  ShearSettings settings = quick_fill_settings(c);
  settings.min_wall_coverage = 0.95;
  ShearProtocol protocol(settings);
  try {
    run_fill(protocol, sim);
    FAIL() << "the fill ended with a layer under min_wall_coverage and the run went on";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), "/protocol/wall_layer");
    EXPECT_NE(std::string(e.what()).find("rough wall would be"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("min_wall_coverage = 0.95"), std::string::npos) << e.what();
    // the largest body's circumradius: the 1.4 a sphere's
    EXPECT_NE(std::string(e.what()).find("(1.40 a for the largest body"), std::string::npos) << e.what();
  }
  EXPECT_EQ(protocol.phase(), ShearPhase::fill);
}

TEST(Shear, TheUpperWallSpeedsUpLinearlyOverRampTime) {
  // v_y = v_upp (t - t0) / ramp_time for the step that starts at t, t0 the end of the fill; then
  // v_upp. The averaging cannot start before the ramp is over.
  const CaseConfig c = read_case(shear_case(0.5, 1.0), ".");
  Simulation sim(initial_state(c), c.settings);
  ShearSettings settings = quick_fill_settings(c);
  settings.ramp_time = 1.0;
  ShearProtocol protocol(settings);
  run_fill(protocol, sim);
  ASSERT_EQ(protocol.phase(), ShearPhase::shear);
  const double t0 = protocol.state_json().at("shear_started_time").get<double>();
  const double dt = sim.settings().dt;
  for (int k = 0; k < 3; ++k) {
    protocol.advance(sim);
    const double expected = settings.v_upp * (sim.time() - dt - t0) / settings.ramp_time;
    EXPECT_NEAR(sim.walls()[1].velocity.y(), expected, 1e-9) << k;
    EXPECT_GT(expected, 0.0);
    EXPECT_LT(expected, 0.5 * settings.v_upp);
  }
  while (sim.time() - dt - t0 < settings.ramp_time) protocol.advance(sim);
  protocol.advance(sim);
  EXPECT_EQ(sim.walls()[1].velocity.y(), settings.v_upp);
}
