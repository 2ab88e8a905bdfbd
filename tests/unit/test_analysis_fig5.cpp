// Fig. 5 on the hand-written shear fixtures (tests/data/analysis/shear_campaign, on exact
// rheology laws; see its make_fixtures.py): the fit parameters against mu per shape, the
// study's values beside them, and `superdem figures` running all five analysis binaries.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "fig5.hpp"
#include "io/error.hpp"
#include "test_analysis_support.hpp"

using namespace superdem;
using namespace superdem::analysis;
using namespace superdem::analysis_test;

TEST(AnalysisFig5, ParametersAgainstFrictionAndTheStudysValues) {
  const std::string out = fresh_folder("fig5");
  const ShearResults r = read_shear_results(fixture("shear_campaign"));
  write_fig5(r, fit_groups(r), out, false);
  const auto rows = read_csv(out + "/fig5.csv");
  ASSERT_EQ(rows.size(), 4u);
  // the laws of the fixture: (s, mu) -> (mu0, d, alpha); mu = 0 drawn at 5e-4
  EXPECT_DOUBLE_EQ(num(rows[0], "mu_plot"), 5e-4);
  EXPECT_NEAR(num(rows[0], "mu0"), 0.1, 1e-9);
  EXPECT_NEAR(num(rows[0], "d"), 0.5, 1e-8);
  EXPECT_NEAR(num(rows[0], "alpha"), 0.5, 1e-8);
  EXPECT_DOUBLE_EQ(num(rows[1], "mu_plot"), 0.5);
  EXPECT_NEAR(num(rows[1], "mu0"), 0.3, 1e-9);
  EXPECT_NEAR(num(rows[1], "d"), 0.8, 1e-8);
  EXPECT_NEAR(num(rows[1], "alpha"), 1.0, 1e-8);
  EXPECT_EQ(rows[2].at("mu0"), "");  // s = 3: too few points
  EXPECT_NEAR(num(rows[3], "mu0"), 0.2, 1e-9);
  EXPECT_NEAR(num(rows[3], "d"), 1.0, 1e-8);

  // the study's values: mu~0 = 0.10 for frictionless spheres; d = 5 mu~0 at mu = 0 (here
  // 5 x 0.1 and 5 x 0.2); alpha = 0.5 at mu = 0 and 1 with friction, for the fitted groups.
  const auto study = read_csv(out + "/fig5_study.csv");
  ASSERT_EQ(study.size(), 6u);
  struct Expected {
    const char* quantity;
    double s, mu, mu_plot, value;
  };
  const Expected expected[] = {{"mu0", 2, 0, 5e-4, 0.10},   {"d", 2, 0, 5e-4, 0.5},   {"alpha", 2, 0, 5e-4, 0.5},
                               {"alpha", 2, 0.5, 0.5, 1.0}, {"d", 6, 0, 5e-4, 1.0},   {"alpha", 6, 0, 5e-4, 0.5}};
  for (std::size_t k = 0; k < study.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(study[k].at("quantity"), expected[k].quantity);
    EXPECT_DOUBLE_EQ(num(study[k], "s"), expected[k].s);
    EXPECT_DOUBLE_EQ(num(study[k], "mu"), expected[k].mu);
    EXPECT_DOUBLE_EQ(num(study[k], "mu_plot"), expected[k].mu_plot);
    EXPECT_NEAR(num(study[k], "value"), expected[k].value, 1e-8);
  }
  EXPECT_NE(study[0].at("source").find("Peyneau & Roux 2008"), std::string::npos);
  // d's reference carries five times our mu~0 error
  EXPECT_NEAR(num(study[1], "error"), 5.0 * num(rows[0], "mu0_err"), 1e-5);
  EXPECT_TRUE(std::filesystem::exists(out + "/fig5.gp"));
  std::filesystem::remove_all(out);
}

TEST(AnalysisFig5, NoFitAtAllIsAnError) {
  const ShearResults r = read_shear_results(fixture("shear_too_few"));
  ASSERT_EQ(r.cases.size(), 2u);
  const std::string out = fresh_folder("fig5_too_few");
  try {
    write_fig5(r, fit_groups(r), out, false);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no (s, mu) group has a rheology fit"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(AnalysisFig5Binary, PlotsAndSkipsAFolderWithoutShear) {
  const std::string out = fresh_folder("fig5_binary");
  const std::string log = out + ".log";
  ASSERT_EQ(run_process({SUPERDEM_FIG5_BINARY, fixture("shear_campaign"), "-o", out}, log), 0) << read_text(log);
  for (const char* f : {"/fig5.png", "/fig5.svg", "/fig5.csv", "/fig5_study.csv"}) {
    ASSERT_TRUE(std::filesystem::exists(out + f)) << f;
    EXPECT_GT(std::filesystem::file_size(out + f), 400u) << f;  // the smallest, fig5_study.csv, is 464 bytes
  }
  EXPECT_EQ(run_process({SUPERDEM_FIG5_BINARY, fixture("campaign"), "-o", out + "_none"}, log), 5);
  const std::string text = read_text(log);
  EXPECT_NE(text.find("superdem-fig5: no data: no finished shear case"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  std::filesystem::remove_all(out);
  std::filesystem::remove(log);
}

TEST(AnalysisFigures, SuperdemFiguresRunsTheFlowFigures) {
  const std::string out = fresh_folder("figures_flow");
  const std::string log = out + ".log";
  ASSERT_EQ(run_process({SUPERDEM_BINARY, "figures", fixture("shear_campaign"), "-o", out}, log), 0)
      << read_text(log);
  std::string text = read_text(log);
  for (const char* f : {"/fig4/fig4.png", "/fig4/fig4.svg", "/fig4/fig4.csv", "/fig5/fig5.png", "/fig5/fig5.csv"})
    EXPECT_TRUE(std::filesystem::exists(out + f)) << f;
  // the shear campaign holds one packing: Figs. 2 and 3 are made from it too; Fig. 1's panel a
  // needs no results; no shape was run at two fidelities, so no speed/accuracy chart
  EXPECT_NE(text.find("5 made, 0 failed, 1 without data"), std::string::npos) << text;
  // the packing fixture: the flow figures are skipped with a line each
  ASSERT_EQ(run_process({SUPERDEM_BINARY, "figures", fixture("campaign"), "-o", out + "_packings"}, log), 0)
      << read_text(log);
  text = read_text(log);
  EXPECT_NE(text.find("superdem figures: fig4: no data in"), std::string::npos) << text;
  EXPECT_NE(text.find("superdem figures: fig5: no data in"), std::string::npos) << text;
  EXPECT_NE(text.find("3 made, 0 failed, 3 without data"), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(out + "_packings/fig4"));
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(out + "_packings");
  std::filesystem::remove(log);
}

TEST(AnalysisFigures, SuperdemFiguresDrawsSeveralCampaignsTogether) {
  const std::string out = fresh_folder("figures_two");
  const std::string log = out + ".log";
  ASSERT_EQ(run_process({SUPERDEM_BINARY, "figures", fixture("shear_campaign"), fixture("shear_too_few"), "-o", out,
                         "--no-plot"},
                        log),
            0)
      << read_text(log);
  const std::string csv = read_text(out + "/fig4/fig4.csv");
  EXPECT_NE(csv.find(",shear_too_few/s2_mu0_I1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",shear_fixture/s2_mu0_I0,"), std::string::npos) << csv;
  EXPECT_NE(read_text(log).find("shear_campaign + "), std::string::npos) << read_text(log);
  // The same folder twice: refused before any figure is made.
  const std::string again = out + "_again";
  EXPECT_EQ(run_process({SUPERDEM_BINARY, "figures", fixture("shear_too_few"), fixture("shear_too_few"), "-o", again},
                        log),
            2);
  EXPECT_NE(read_text(log).find("a second time"), std::string::npos) << read_text(log);
  EXPECT_FALSE(std::filesystem::exists(again));
  std::filesystem::remove_all(out);
  std::filesystem::remove(log);
}
