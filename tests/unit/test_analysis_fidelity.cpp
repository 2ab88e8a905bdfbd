// The speed/accuracy reduction and the fidelity rule (analysis/fidelity.hpp), on hand-made
// results whose means, spreads and costs are worked out here, and the binary's "no data" exit.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fidelity.hpp"
#include "io/error.hpp"
#include "test_analysis_support.hpp"

using namespace superdem::analysis;
using namespace superdem::analysis_test;

namespace {

/// One finished packing as read_campaign_results would give it.
PackingCase packing(const std::string& fidelity, long spheres_per_body, double mu, long seed, double phi,
                    double z, double cpu_seconds, double steps_total = 1000, double steps_last = 1000) {
  PackingCase c;
  c.id = fidelity + "_mu" + std::to_string(mu) + "_seed" + std::to_string(seed);
  c.result_file = "results/test/" + c.id + "/result.json";
  c.s = 6.0;
  c.fidelity = fidelity;
  c.mu = mu;
  c.seed = seed;
  c.bodies = 100;
  c.spheres = 100 * spheres_per_body;
  c.packing = {{"packing_fraction", {{"phi", phi}}},
               {"coordination", {{"z_no_rattlers", z}}},
               {"contact_topology", {{"face_face_body_fraction", 0.9}}}};
  c.performance = {{"cpu_seconds_last_segment", cpu_seconds},
                   {"wall_seconds_last_segment", 2 * cpu_seconds},
                   {"steps_total", steps_total},
                   {"steps_last_segment", steps_last}};
  return c;
}

/// Three rungs at mu = 0, three seeds each. The reference (60 spheres) has phi 0.70, 0.71, 0.72:
/// mean 0.71, sample sd 0.01. `b_phi` and `a_phi` are the other rungs' (constant) phi.
CampaignResults ladder(double a_phi, double b_phi) {
  CampaignResults r;
  r.folder = "results/test";
  for (long seed = 1; seed <= 3; ++seed) {
    r.packings.push_back(packing("n9", 9, 0.0, seed, a_phi, 7.0, 10.0));
    r.packings.push_back(packing("n21", 21, 0.0, seed, b_phi, 7.0, 12.0));
    r.packings.push_back(packing("n60", 60, 0.0, seed, 0.69 + 0.01 * seed, 7.0, 30.0 + seed));
  }
  return r;
}

}  // namespace

TEST(AnalysisFidelity, SeedMeansAndCostsPerRung) {
  const std::vector<FidelityPoint> points = reduce_fidelity(ladder(0.74, 0.715));
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].fidelity, "n9");  // sorted by spheres per body within (s, mu)
  EXPECT_EQ(points[2].fidelity, "n60");
  EXPECT_DOUBLE_EQ(points[2].spheres_per_body, 60.0);
  EXPECT_NEAR(points[2].phi.mean, 0.71, 1e-12);
  EXPECT_NEAR(points[2].phi.sd, 0.01, 1e-12);
  EXPECT_NEAR(points[2].cost_seconds.mean, 32.0, 1e-12);  // 31, 32, 33 CPU seconds
  EXPECT_TRUE(points[2].cost_is_cpu);
  ASSERT_TRUE(points[2].face_face.has_value());
}

TEST(AnalysisFidelity, RuleChoosesTheFewestSpheresWithinTheReferenceSpread) {
  // n21 is 0.005 from the reference mean (spread 0.01): it agrees; n9 is 0.03 off: it does not.
  const std::vector<FidelityChoice> rule = fidelity_rule(reduce_fidelity(ladder(0.74, 0.715)));
  ASSERT_EQ(rule.size(), 1u);
  EXPECT_EQ(rule[0].reference, "n60");
  EXPECT_EQ(rule[0].chosen, "n21");
  EXPECT_DOUBLE_EQ(rule[0].chosen_spheres, 21.0);
  EXPECT_NEAR(rule[0].cost_ratio, 32.0 / 12.0, 1e-12);
  ASSERT_EQ(rule[0].verdicts.size(), 2u);
  EXPECT_NE(rule[0].verdicts[0].find("phi off by +0.0300"), std::string::npos) << rule[0].verdicts[0];

  // Both within: the cheapest rung is chosen.
  EXPECT_EQ(fidelity_rule(reduce_fidelity(ladder(0.705, 0.715)))[0].chosen, "n9");
}

TEST(AnalysisFidelity, AgreementThatComesAndGoesAlongTheLadderIsNotConvergence) {
  // n9 happens to agree, n21 does not: nothing below the reference is chosen.
  const std::vector<FidelityChoice> rule = fidelity_rule(reduce_fidelity(ladder(0.712, 0.73)));
  EXPECT_TRUE(rule[0].chosen.empty());
}

TEST(AnalysisFidelity, OneSeedGivesNoSpreadAndNoChoice) {
  CampaignResults r;
  r.packings = {packing("n9", 9, 0.0, 1, 0.71, 7.0, 10.0), packing("n21", 21, 0.0, 1, 0.71, 7.0, 12.0),
                packing("n60", 60, 0.0, 1, 0.71, 7.0, 30.0)};
  const std::vector<FidelityChoice> rule = fidelity_rule(reduce_fidelity(r));
  EXPECT_FALSE(rule[0].usable);
  EXPECT_TRUE(rule[0].chosen.empty());
}

TEST(AnalysisFidelity, ResumedRunsCostInProportionToTheirSteps) {
  CampaignResults r;
  // 10 CPU s for the last 500 of 1000 steps: 20 s for the packing.
  r.packings = {packing("n9", 9, 0.0, 1, 0.71, 7.0, 10.0, 1000, 500), packing("n21", 21, 0.0, 1, 0.71, 7.0, 12.0),
                packing("n60", 60, 0.0, 1, 0.71, 7.0, 30.0)};
  EXPECT_NEAR(reduce_fidelity(r)[0].cost_seconds.mean, 20.0, 1e-12);
}

TEST(AnalysisFidelity, AResultWithoutItsSphereCountOrPerformanceIsNamed) {
  CampaignResults r = ladder(0.74, 0.715);
  r.packings[4].spheres = 0;
  try {
    reduce_fidelity(r);
    FAIL() << "no error";
  } catch (const superdem::Error& e) {
    EXPECT_NE(std::string(e.what()).find(r.packings[4].result_file + ": /spheres"), std::string::npos) << e.what();
  }
  r = ladder(0.74, 0.715);
  r.packings[2].performance = nullptr;
  EXPECT_THROW(reduce_fidelity(r), superdem::Error);
  // and one rung whose seeds disagree on the clump
  r = ladder(0.74, 0.715);
  r.packings[3].spheres = 100 * 10;
  EXPECT_THROW(reduce_fidelity(r), superdem::Error);
}

TEST(AnalysisFidelity, TwoFidelitiesOfAShapeAreAComparisonNotALadder) {
  // A figure campaign's `low` and `star` of one shape: no chart (it would overwrite the ladder's).
  CampaignResults r;
  r.packings = {packing("low", 1, 0.0, 1, 0.63, 6.0, 1.0), packing("star", 73, 0.0, 1, 0.64, 6.1, 9.0)};
  EXPECT_TRUE(reduce_fidelity(r).empty());
  EXPECT_FALSE(write_fidelity(r, fresh_folder("fidelity_two"), false));
}

TEST(AnalysisFidelity, BinaryExitsNoDataOnACampaignOfOneFidelityPerShape) {
  const std::string out = fresh_folder("fidelity_binary");
  const std::string log = out + ".log";
  EXPECT_EQ(run_process({SUPERDEM_FIDELITY_BINARY, fixture("campaign"), "-o", out}, log), 5) << read_text(log);
  EXPECT_NE(read_text(log).find("no shape of"), std::string::npos) << read_text(log);
  EXPECT_FALSE(std::filesystem::exists(out));
}
