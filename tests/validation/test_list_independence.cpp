// The contact list is derived data: its skin and rebuild times must not change a single bit
// of the trajectory (forces are summed in key order over touching pairs only).
#include <gtest/gtest.h>

#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"

using namespace superdem;

TEST(ContactListIndependence, SkinAndRebuildTimesDoNotChangeTheTrajectory) {
  const std::string anchors = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps";
  const nlohmann::json j = {{"shapes", {{{"name", "s3"}, {"file", anchors + "/clumps/superball_s3.txt"}, {"mass", "file"}}}},
                            {"start", {{"file", anchors + "/states/bodies_s3.eq.txt"}, {"shape", "s3"}}},
                            {"contact", {{"mu", 0.5}}},
                            {"dt", 1e-4},
                            {"steps", 1}};
  const CaseConfig c = read_case(j, ".");
  SimulationSettings tight = c.settings, loose = c.settings;
  tight.skin = 0.005;
  loose.skin = 0.3;
  Simulation a(initial_state(c), tight), b(initial_state(c), loose);
  a.run(400);
  b.run(400);
  EXPECT_GT(a.list_builds(), 5 * b.list_builds());  // very different rebuild histories
  const Bodies& x = a.state().bodies;
  const Bodies& y = b.state().bodies;
  for (std::size_t k = 0; k < x.size(); ++k) {
    ASSERT_EQ(x.position[k], y.position[k]) << "body " << k;
    ASSERT_EQ(x.angular_momentum[k], y.angular_momentum[k]) << "body " << k;
  }
  std::printf("list builds: skin 0.005 -> %lld, skin 0.3 -> %lld; trajectories identical\n",
              static_cast<long long>(a.list_builds()), static_cast<long long>(b.list_builds()));
}
