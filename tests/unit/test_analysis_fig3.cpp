// Fig. 3 on the hand-written fixture campaign (tests/data/analysis/campaign): g(r) means over
// seeds with differing bins (linear interpolation worked by hand), the face-face fraction, the
// pooled P(f) histogram and the pooled sphere-contacts-per-pair distribution; and
// `superdem figures` running both binaries.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "fig3.hpp"
#include "results.hpp"
#include "test_analysis_support.hpp"

using namespace superdem;
using namespace superdem::analysis;
using namespace superdem::analysis_test;

namespace {

std::vector<std::map<std::string, std::string>> of_group(
    const std::vector<std::map<std::string, std::string>>& rows, int group) {
  std::vector<std::map<std::string, std::string>> out;
  for (const auto& r : rows)
    if (std::stoi(r.at("group")) == group) out.push_back(r);
  return out;
}

}  // namespace

class AnalysisFig3 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = new std::string(fresh_folder("fig3"));
    write_fig3(read_campaign_results(fixture("campaign")), *out_, false);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*out_);
    delete out_;
  }
  static std::string* out_;
};
std::string* AnalysisFig3::out_ = nullptr;

// Groups, in order: 0 s2 mu0, 1 s2 mu1, 2 s3* mu0, 3 s6 mu0, 4 s6 mu1.
TEST_F(AnalysisFig3, RadialDistributionSameBins) {
  const auto rows = of_group(read_csv(*out_ + "/fig3_gr.csv"), 0);
  ASSERT_EQ(rows.size(), 4u);
  // g = [0 0 2 1] and [0 0 3 1.5]: mean [0 0 2.5 1.25], sem = |difference| / 2
  const double mean[] = {0, 0, 2.5, 1.25}, sem[] = {0, 0, 0.5, 0.25};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(num(rows[k], "r"), 0.25 + 0.5 * k, 1e-12);
    EXPECT_NEAR(num(rows[k], "g_mean"), mean[k], 1e-6);
    EXPECT_NEAR(num(rows[k], "g_sem"), sem[k], 1e-6);
    EXPECT_EQ(std::stoi(rows[k].at("seeds")), 2);
  }
}

TEST_F(AnalysisFig3, RadialDistributionInterpolatesOntoTheFirstSeedsBins) {
  const auto rows = of_group(read_csv(*out_ + "/fig3_gr.csv"), 3);
  // seed 1 bins 0.5, 1.5, 2.5, 3.5; seed 2 ends at 2.75, so the curve stops at 2.5.
  ASSERT_EQ(rows.size(), 3u);
  // r = 1.5: seeds 1 and 3 give 1; seed 2 (0 at 0.55, 2 at 1.65) gives 2 * 0.95/1.1 = 1.727273;
  // mean 1.242424; deviations -0.242424, 0.484848, -0.242424: sd 0.419891, sem 0.242424.
  EXPECT_NEAR(num(rows[1], "g_mean"), 1.242424, 2e-6);
  EXPECT_NEAR(num(rows[1], "g_sem"), 0.242424, 2e-6);
  // r = 2.5: 3, 2 (between 2 and 2), 1: mean 2, sd 1, sem 1/sqrt(3)
  EXPECT_NEAR(num(rows[2], "g_mean"), 2.0, 1e-6);
  EXPECT_NEAR(num(rows[2], "g_sem"), 1.0 / std::sqrt(3.0), 2e-6);
  EXPECT_NEAR(num(rows[0], "g_mean"), 0.0, 1e-12);
}

TEST_F(AnalysisFig3, FaceFaceFractionOfNonSphericalShapes) {
  const auto rows = read_csv(*out_ + "/fig3_face_face.csv");
  ASSERT_EQ(rows.size(), 3u);  // s = 3* at mu 0, s = 6 at mu 0 and 1; no spheres
  EXPECT_EQ(rows[0].at("label"), "s = 3*");
  EXPECT_NEAR(num(rows[0], "fraction_mean"), 0.3, 1e-6);
  EXPECT_EQ(rows[1].at("label"), "s = 6");
  EXPECT_DOUBLE_EQ(num(rows[1], "mu_plot"), 5e-4);
  EXPECT_NEAR(num(rows[1], "fraction_mean"), 0.7, 1e-6);  // 0.6, 0.7, 0.8
  EXPECT_NEAR(num(rows[1], "fraction_sem"), 0.1 / std::sqrt(3.0), 1e-6);
  EXPECT_NEAR(num(rows[2], "fraction_mean"), 0.1, 1e-6);
  EXPECT_EQ(std::stoi(rows[2].at("seeds")), 1);
}

TEST_F(AnalysisFig3, ForceDistributionPooledOverSeeds) {
  const auto rows = of_group(read_csv(*out_ + "/fig3_pf.csv"), 0);
  // f = 0.1 0.5 1.3 2.1 and 0.3 0.7 0.9 1.1 1.5 1.5: M = 10, bins of 0.2 from 0 to 2.2
  ASSERT_EQ(rows.size(), 11u);
  const int counts[] = {1, 1, 1, 1, 1, 1, 1, 2, 0, 0, 1};
  for (int k = 0; k < 11; ++k) {
    SCOPED_TRACE(k);
    EXPECT_NEAR(num(rows[k], "f_lo"), 0.2 * k, 1e-9);
    EXPECT_EQ(std::stoi(rows[k].at("count")), counts[k]);
    EXPECT_NEAR(num(rows[k], "density"), counts[k] / (10 * 0.2), 1e-9);
    EXPECT_EQ(std::stoi(rows[k].at("contacts")), 10);
  }
  // a tensile force (-0.1) opens a bin below 0; 4 contacts, bins [-0.2, 2.6)
  const auto tensile = of_group(read_csv(*out_ + "/fig3_pf.csv"), 4);
  ASSERT_EQ(tensile.size(), 14u);
  EXPECT_NEAR(num(tensile[0], "f_lo"), -0.2, 1e-9);
  EXPECT_EQ(std::stoi(tensile[0].at("count")), 1);
  EXPECT_NEAR(num(tensile[0], "density"), 1.25, 1e-9);
  EXPECT_EQ(std::stoi(tensile[13].at("count")), 1);  // 2.5 in [2.4, 2.6)
}

TEST_F(AnalysisFig3, SphereContactsPerPairPooled) {
  const auto rows = of_group(read_csv(*out_ + "/fig3_sphere_contacts.csv"), 3);
  // [0 10 5 1] + [0 8 6] + [0 12 4 2 1] = [0 30 15 3 1], 49 pairs
  ASSERT_EQ(rows.size(), 4u);
  const int pairs[] = {30, 15, 3, 1};
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(std::stoi(rows[k].at("k")), k + 1);
    EXPECT_EQ(std::stoi(rows[k].at("pairs")), pairs[k]);
    EXPECT_NEAR(num(rows[k], "fraction"), pairs[k] / 49.0, 1e-6);
    EXPECT_EQ(std::stoi(rows[k].at("total_pairs")), 49);
  }
}

TEST(AnalysisFigures, SuperdemFiguresRunsEveryBinary) {
  const std::string out = fresh_folder("figures");
  const std::string log = out + ".log";
  ASSERT_EQ(run_process({SUPERDEM_BINARY, "figures", fixture("campaign"), "-o", out}, log), 0)
      << read_text(log);
  for (const char* f : {"/fig1/fig1a_shapes.png", "/fig1/fig1.csv", "/fig2/fig2.csv", "/fig2/fig2.png",
                        "/fig3/fig3_gr.csv", "/fig3/fig3.png", "/fig3/fig3.svg", "/fig3/fig3_sphere_contacts.png"})
    EXPECT_TRUE(std::filesystem::exists(out + f)) << f;
  // Fig. 1's panel a needs no results; the fixture's s = 6 cases have no states: no b, c
  EXPECT_FALSE(std::filesystem::exists(out + "/fig1/fig1b_s6_mu0.png"));
  EXPECT_NE(read_text(log).find("3 made, 0 failed"), std::string::npos) << read_text(log);
  // a damaged campaign: every binary fails with the file named, superdem figures exits 1
  EXPECT_EQ(run_process({SUPERDEM_BINARY, "figures", fixture("damaged_json"), "-o", out}, log), 1);
  EXPECT_NE(read_text(log).find("damaged_json/s2_mu0_seed1/result.json"), std::string::npos);
  // neither a folder nor a file
  EXPECT_EQ(run_process({SUPERDEM_BINARY, "figures", fixture("nothing_here"), "-o", out}, log), 2);
  EXPECT_NE(read_text(log).find("is neither a results folder nor a campaign file"),
            std::string::npos);
  std::filesystem::remove_all(out);
  std::filesystem::remove(log);
}
