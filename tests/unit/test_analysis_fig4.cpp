// Fig. 4 and the shear reader on the hand-written shear fixtures (tests/data/analysis/
// shear_campaign, written by its make_fixtures.py): every point lies on an exact law
// mu~ = mu~0 + d I^alpha, so the study's two rules for mu~0 (src/measure/rheology.hpp) must give
// back the law's numbers, and the collapse mu~/mu~0 - 1 = 5 I^(1/2) of the two frictionless
// shapes is known by hand. Also: a folder without shear cases, damaged shear results, and the
// binary's one-line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include "fig4.hpp"
#include "figure_main.hpp"
#include "io/error.hpp"
#include "test_analysis_support.hpp"

using namespace superdem;
using namespace superdem::analysis;
using namespace superdem::analysis_test;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

const double frictionless_i[] = {1e-4, 4e-4, 1.6e-3, 6.4e-3, 2.56e-2, 0.1024};
const double frictional_i[] = {1e-4, 1e-3, 1e-2, 0.05, 0.1};

}  // namespace

class AnalysisFig4 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new std::string(fresh_folder("fig4"));
    const ShearResults r = read_shear_results(fixture("shear_campaign"));
    write_fig4(r, fit_groups(r), *out_, false);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*out_);
    delete out_;
  }
  static std::string* out_;
};
std::string* AnalysisFig4::out_ = nullptr;

TEST(AnalysisShear, SeveralCampaignsAreReadAsOneWithTheirNamesInTheIds) {
  // shear_campaign (20 flows: s = 2, 3, 6) and shear_too_few (2 flows at s = 2, mu = 0): one
  // Fig. 4 of 22 points, the s = 2, mu = 0 group holding both campaigns' points.
  const ShearResults r = read_shear_results(std::vector<std::string>{fixture("shear_campaign"), fixture("shear_too_few")});
  EXPECT_EQ(r.name, "shear_fixture + shear_too_few");
  ASSERT_EQ(r.cases.size(), 22u);
  EXPECT_EQ(r.cases.front().id.rfind("shear_fixture/", 0), 0u) << r.cases.front().id;
  EXPECT_EQ(r.cases.back().id, "shear_too_few/s2_mu0_I1");
  EXPECT_EQ(r.other_cases, 1);
  ASSERT_EQ(r.unfinished.size(), 1u);
  EXPECT_EQ(r.unfinished[0].id, "shear_fixture/s6_mu0_I6");
  std::size_t sphere_mu0 = 0;
  for (const RheologyGroup& g : fit_groups(r))
    if (g.s == 2.0 && g.mu == 0.0) sphere_mu0 = g.points.size();
  EXPECT_EQ(sphere_mu0, 8u);  // 6 + 2
  // One folder reads as before: no prefix.
  EXPECT_EQ(read_shear_results(std::vector<std::string>{fixture("shear_too_few")}).cases.front().id, "s2_mu0_I0");
  // The same campaign twice, or none, is refused.
  std::string e = error_of([] {
    read_shear_results(std::vector<std::string>{fixture("shear_too_few"), fixture("shear_too_few")});
  });
  EXPECT_NE(e.find("holds campaign shear_too_few"), std::string::npos) << e;
  EXPECT_NE(e.find("a campaign can be read only once"), std::string::npos) << e;
  e = error_of([] { read_campaign_results(std::vector<std::string>{}); });
  EXPECT_NE(e.find("no results folder given"), std::string::npos) << e;
}

TEST(AnalysisShear, ReadsShearCasesAndSetsTheOthersAside) {
  const ShearResults r = read_shear_results(fixture("shear_campaign"));
  EXPECT_EQ(r.name, "shear_fixture");
  ASSERT_EQ(r.cases.size(), 20u);  // 6 + 5 + 3 + 6
  EXPECT_EQ(r.other_cases, 1);     // the packing
  ASSERT_EQ(r.unfinished.size(), 1u);
  EXPECT_EQ(r.unfinished[0].id, "s6_mu0_I6");
  const ShearCase& spheres = r.cases[0];
  EXPECT_EQ(spheres.id, "s2_mu0_I0");
  EXPECT_EQ(spheres.s, 2.0);  // two sizes of sphere
  EXPECT_DOUBLE_EQ(spheres.mu_tilde, 0.105);
  EXPECT_DOUBLE_EQ(spheres.mu_tilde_error, 0.002);
  EXPECT_DOUBLE_EQ(spheres.mu_tilde_bulk, 0.106);  // the bulk slab's, not used for the fit
  EXPECT_DOUBLE_EQ(spheres.inertial_number, 1e-4);
  EXPECT_DOUBLE_EQ(spheres.inertial_number_error, 2e-6);
  EXPECT_NEAR(spheres.inertial_number_nominal, 1.05e-4, 1e-18);
  EXPECT_DOUBLE_EQ(spheres.pressure, 1e-3);
  EXPECT_DOUBLE_EQ(spheres.gap, 22.0);
  EXPECT_TRUE(spheres.steady);
  EXPECT_EQ(r.cases[6].mu, 0.5);
  EXPECT_FALSE(r.cases[10].steady);  // s2_mu0.5_I4
  EXPECT_EQ(r.cases[11].s, 3.0);     // clumps: the resolved shapes' s
  EXPECT_EQ(r.cases[19].s, 6.0);
}

TEST_F(AnalysisFig4, FitsGiveBackTheExactLaws) {
  const auto rows = read_csv(*out_ + "/fig4_fits.csv");
  ASSERT_EQ(rows.size(), 4u);
  // sorted by s, then mu: (2, 0), (2, 0.5), (3, 0), (6, 0)
  struct Expected {
    double s, mu, mu_plot;
    int points;
    const char* rule;
    double mu0, d, alpha;
  };
  const Expected expected[] = {{2, 0, 5e-4, 6, "no_curvature", 0.1, 0.5, 0.5},
                               {2, 0.5, 0.5, 5, "linear_intercept", 0.3, 0.8, 1.0},
                               {3, 0, 5e-4, 3, "no_curvature", 0, 0, 0},
                               {6, 0, 5e-4, 6, "no_curvature", 0.2, 1.0, 0.5}};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    SCOPED_TRACE(k);
    const auto& row = rows[k];
    const Expected& e = expected[k];
    EXPECT_EQ(std::stoi(row.at("series")), static_cast<int>(k));
    EXPECT_DOUBLE_EQ(num(row, "s"), e.s);
    EXPECT_DOUBLE_EQ(num(row, "mu"), e.mu);
    EXPECT_DOUBLE_EQ(num(row, "mu_plot"), e.mu_plot);
    EXPECT_EQ(std::stoi(row.at("points")), e.points);
    EXPECT_EQ(row.at("rule"), e.rule);
    if (e.mu0 == 0.0) continue;
    EXPECT_NEAR(num(row, "mu0"), e.mu0, 1e-9);
    EXPECT_NEAR(num(row, "d"), e.d, 1e-8);
    EXPECT_NEAR(num(row, "alpha"), e.alpha, 1e-8);
    EXPECT_LT(num(row, "chi2"), 1e-12);  // exact data: no residual
    for (const char* err : {"mu0_err", "d_err", "alpha_err"}) EXPECT_GT(num(row, err), 0.0) << err;
    EXPECT_NEAR(num(row, "free_mu0"), e.mu0, 1e-7);  // the free 3-parameter fit agrees
    EXPECT_NEAR(num(row, "free_alpha"), e.alpha, 1e-6);
  }
  EXPECT_EQ(rows[0].at("label"), "s = 2; mu = 0");
  EXPECT_DOUBLE_EQ(num(rows[0], "I_min"), 1e-4);
  EXPECT_DOUBLE_EQ(num(rows[0], "I_max"), 0.1024);
  // linear intercept: (mu0 - lowest mu~) / lowest mu~, by hand with mu0 = 0.3, lowest 0.30008
  EXPECT_NEAR(num(rows[1], "intercept_vs_lowest_mu"), (0.3 - 0.30008) / 0.30008, 1e-9);
  EXPECT_EQ(rows[0].at("intercept_vs_lowest_mu"), "");  // only for the linear rule
  // three points cannot take the no-curvature rule: no fit, and the reason
  EXPECT_EQ(rows[2].at("mu0"), "");
  EXPECT_NE(rows[2].at("no_fit_reason").find("3 points; the no-curvature rule needs at least 4"), std::string::npos)
      << rows[2].at("no_fit_reason");
}

TEST_F(AnalysisFig4, InterceptErrorIsTheWeightedLeastSquaresOne) {
  // The linear rule's mu0 error comes from resampling the points with their errors; for a
  // straight line it must match the textbook intercept error sqrt(Sxx / (S Sxx - Sx^2)), S =
  // sum w, Sx = sum w x, Sxx = sum w x^2, w = 1 / 0.004^2 (within the 5% spread of a standard
  // deviation estimated from 200 resamples, 4 sigma).
  double s = 0, sx = 0, sxx = 0;
  for (double i : frictional_i) {
    const double w = 1.0 / (0.004 * 0.004);
    s += w, sx += w * i, sxx += w * i * i;
  }
  const double expected = std::sqrt(sxx / (s * sxx - sx * sx));
  const auto rows = read_csv(*out_ + "/fig4_fits.csv");
  EXPECT_NEAR(num(rows[1], "mu0_err"), expected, 0.2 * expected);
  // The line's slope (d at alpha = 1, here the exact 0.8) and its error, the textbook
  // sqrt(S / (S Sxx - Sx^2)); the exact points need no error scaling.
  EXPECT_NEAR(num(rows[1], "slope"), 0.8, 1e-9);
  const double expected_slope = std::sqrt(s / (s * sxx - sx * sx));
  EXPECT_NEAR(num(rows[1], "slope_err"), expected_slope, 0.2 * expected_slope);
  EXPECT_DOUBLE_EQ(num(rows[1], "error_scale"), 1.0);
  EXPECT_EQ(rows[0].at("slope"), "");  // only for the linear rule
}

TEST_F(AnalysisFig4, CsvHoldsThePointsAndTheCollapse) {
  const auto rows = read_csv(*out_ + "/fig4.csv");
  ASSERT_EQ(rows.size(), 20u);
  // frictionless spheres then cubes: mu~/mu~0 - 1 = 5 sqrt(I) for both (d = 5 mu~0, alpha = 1/2)
  for (int shape = 0; shape < 2; ++shape)
    for (int k = 0; k < 6; ++k) {
      SCOPED_TRACE(shape * 10 + k);
      const auto& row = rows[shape == 0 ? k : 14 + k];
      EXPECT_EQ(std::stoi(row.at("series")), shape == 0 ? 0 : 3);
      EXPECT_DOUBLE_EQ(num(row, "I"), frictionless_i[k]);
      EXPECT_NEAR(num(row, "scaled"), 5.0 * std::sqrt(frictionless_i[k]), 1e-7);
      EXPECT_NEAR(num(row, "scaled_err"), shape == 0 ? 0.002 / 0.1 : 0.003 / 0.2, 1e-9);
      EXPECT_NEAR(num(row, "shifted"), (shape == 0 ? 0.5 : 1.0) * std::sqrt(frictionless_i[k]), 1e-8);
      EXPECT_NEAR(num(row, "mu_tilde_bulk") - num(row, "mu_tilde"), 0.001, 1e-12);
    }
  // frictional spheres: mu~ - mu~0 = 0.8 I; the last one flagged not steady
  for (int k = 0; k < 5; ++k) {
    SCOPED_TRACE(k);
    const auto& row = rows[6 + k];
    EXPECT_EQ(row.at("case"), "s2_mu0.5_I" + std::to_string(k));
    EXPECT_NEAR(num(row, "shifted"), 0.8 * frictional_i[k], 1e-9);
    EXPECT_NEAR(num(row, "shifted_err"), 0.004, 1e-12);
    EXPECT_EQ(row.at("steady"), k == 4 ? "0" : "1");
    EXPECT_NEAR(num(row, "I_nominal"), 1.05 * frictional_i[k], 1e-12);
  }
  // no fit for s = 3: its points are in the table without the derived columns
  EXPECT_EQ(rows[11].at("label"), "s = 3; mu = 0");
  EXPECT_EQ(rows[11].at("scaled"), "");
  EXPECT_DOUBLE_EQ(num(rows[11], "mu_tilde"), 0.16);
  EXPECT_TRUE(std::filesystem::exists(*out_ + "/fig4.gp"));
}

TEST(AnalysisShear, NominalRateRescalesD) {
  // I_nominal = 1.05 I: mu~ = mu~0 + d (I_nominal / 1.05)^alpha, so d -> d / 1.05^alpha.
  const ShearResults r = read_shear_results(fixture("shear_campaign"), RateChoice::nominal);
  const std::vector<RheologyGroup> groups = fit_groups(r);
  ASSERT_EQ(groups.size(), 4u);
  ASSERT_TRUE(groups[0].fit && groups[1].fit && groups[3].fit);
  EXPECT_NEAR(groups[0].fit->mu0, 0.1, 1e-9);
  EXPECT_NEAR(groups[0].fit->d, 0.5 / std::sqrt(1.05), 1e-8);
  EXPECT_NEAR(groups[0].fit->alpha, 0.5, 1e-8);
  EXPECT_NEAR(groups[1].fit->mu0, 0.3, 1e-9);
  EXPECT_NEAR(groups[1].fit->d, 0.8 / 1.05, 1e-8);
  EXPECT_NEAR(groups[1].fit->alpha, 1.0, 1e-8);
  EXPECT_NEAR(groups[3].fit->d, 1.0 / std::sqrt(1.05), 1e-8);
  EXPECT_DOUBLE_EQ(r.cases[0].inertial_number_error, 0.0);
}

TEST(AnalysisShear, DamagedShearResultsNameTheFileAndKey) {
  std::string e = error_of([] { read_shear_results(fixture("shear_malformed")); });
  EXPECT_NE(e.find("shear_malformed/s2_mu0_I0/result.json: /shear/inertial_number/bulk/mean: missing"),
            std::string::npos)
      << e;
  e = error_of([] { read_shear_results(fixture("shear_two_shapes")); });
  EXPECT_NE(e.find("shear_two_shapes/mixed_mu0/result.json: /case/shapes/1/s"), std::string::npos) << e;
  EXPECT_NE(e.find("one shape per case"), std::string::npos) << e;
  e = error_of([] { read_shear_results(fixture("damaged_json")); });
  EXPECT_NE(e.find("damaged_json/s2_mu0_seed1/result.json"), std::string::npos) << e;
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
  // the packing fixture has no shear case: an empty result, not an error
  const ShearResults packings = read_shear_results(fixture("campaign"));
  EXPECT_TRUE(packings.cases.empty());
  EXPECT_EQ(packings.other_cases, 9);
  EXPECT_EQ(packings.unfinished.size(), 1u);
}

TEST(AnalysisFig4Binary, PlotsSkipsAndReportsErrorsInOneLine) {
  const std::string out = fresh_folder("fig4_binary");
  const std::string log = out + ".log";
  ASSERT_EQ(run_process({SUPERDEM_FIG4_BINARY, fixture("shear_campaign"), "-o", out}, log), 0) << read_text(log);
  std::string text = read_text(log);
  EXPECT_NE(text.find("skipped case s6_mu0_I6: not finished"), std::string::npos) << text;
  EXPECT_NE(text.find("case s2_mu0.5_I4: steady state not detected"), std::string::npos) << text;
  EXPECT_NE(text.find("s = 3; mu = 0: no fit: rheology: 3 points"), std::string::npos) << text;
  EXPECT_NE(text.find("20 shear cases in 4 groups"), std::string::npos) << text;
  for (const char* f : {"/fig4.png", "/fig4.svg", "/fig4.csv", "/fig4_fits.csv", "/fig4.gp"}) {
    ASSERT_TRUE(std::filesystem::exists(out + f)) << f;
    EXPECT_GT(std::filesystem::file_size(out + f), 500u) << f;
  }
  // no shear case: exit 5 and one line saying what the folder holds
  EXPECT_EQ(run_process({SUPERDEM_FIG4_BINARY, fixture("campaign"), "-o", out + "_none"}, log), exit_no_data);
  text = read_text(log);
  EXPECT_NE(text.find("no finished shear case"), std::string::npos) << text;
  EXPECT_NE(text.find("(9 other finished, 1 unfinished)"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_FALSE(std::filesystem::exists(out + "_none"));
  // a damaged result: exit 2, one line naming the file and the key
  EXPECT_EQ(run_process({SUPERDEM_FIG4_BINARY, fixture("shear_malformed"), "-o", out + "_bad"}, log), 2);
  text = read_text(log);
  EXPECT_NE(text.find("superdem-fig4: error: "), std::string::npos) << text;
  EXPECT_NE(text.find("shear_malformed/s2_mu0_I0/result.json: /shear/inertial_number/bulk/mean"), std::string::npos)
      << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_FALSE(std::filesystem::exists(out + "_bad"));
  // a bad option
  EXPECT_EQ(run_process({SUPERDEM_FIG4_BINARY, fixture("shear_campaign"), "--rate", "wall"}, log), 2);
  std::filesystem::remove_all(out);
  std::filesystem::remove(log);
}

TEST(AnalysisShear, SeedsAtOneSpeedAreFittedAsTheirMean) {
  // Two seeds at each of four speeds (frictional, the linear rule): the fit takes one point per
  // speed, the mean of I and mu~, with the larger of sqrt(sum sigma^2) / n and SD / sqrt(n).
  ShearResults r;
  const double speeds[] = {1, 2, 4, 8};
  for (int k = 0; k < 4; ++k)
    for (int seed = 1; seed <= 2; ++seed) {
      ShearCase c;
      c.id = "v" + std::to_string(k) + "_seed" + std::to_string(seed);
      c.s = 3.0, c.mu = 0.5, c.seed = seed, c.v_upp = speeds[k];
      c.inertial_number = 0.01 * speeds[k] * (seed == 1 ? 0.9 : 1.1);
      // seed 2 sits 0.02 above seed 1 at the slowest speed only, otherwise 0.002 (under the block error)
      c.mu_tilde = 0.4 + 0.5 * 0.01 * speeds[k] + (seed == 2 ? (k == 0 ? 0.02 : 0.002) : 0.0);
      c.mu_tilde_error = 0.004;
      r.cases.push_back(c);
    }
  const std::vector<RheologyGroup> groups = fit_groups(r);
  ASSERT_EQ(groups.size(), 1u);
  const RheologyGroup& g = groups[0];
  ASSERT_EQ(g.points.size(), 8u);
  ASSERT_EQ(g.rates.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(g.rates[k].cases, 2);
    EXPECT_DOUBLE_EQ(g.rates[k].v_upp, speeds[k]);
    EXPECT_NEAR(g.rates[k].point.inertial_number, 0.01 * speeds[k], 1e-15);
    const double shift = k == 0 ? 0.02 : 0.002;
    EXPECT_NEAR(g.rates[k].point.mu, 0.4 + 0.5 * 0.01 * speeds[k] + shift / 2, 1e-14);
    // seeds' standard error: SD = shift / sqrt(2), over sqrt(2): shift / 2 (0.01 at the slowest);
    // the block error sqrt(2) 0.004 / 2 = 0.00283 wins elsewhere
    EXPECT_NEAR(g.rates[k].point.mu_error, k == 0 ? 0.01 : std::sqrt(2.0) * 0.004 / 2.0, 1e-12);
  }
  ASSERT_TRUE(g.fit.has_value());
  const std::string csv = fit_points_csv(groups);
  EXPECT_NE(csv.find("\n0,s = 3; mu = 0.5,1,2,"), std::string::npos) << csv;  // series, label, v_upp, cases
}
