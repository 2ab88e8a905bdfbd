// Stability audit of the packing protocol (issue 6): how many finished packings relax when run
// on with the drag off, against the protocol's drag-off hold time.
//
//   build/packing_stability [--seeds N] [--holds 2,8] [--run-on T] [--scenes a,b] [--root DIR]
//
// Each scene is packed by the protocol (the demo campaign's 100 bodies from phi = 0.15), seeds
// 1..N, once per hold time; the finished state is then run on without compression and without
// drag for T time units (default 10, twice the validation tests' run-on), and z (rattlers
// removed) and the total pressure are measured every T/20. A packing *relaxed* when at any of
// those times z moved by more than 0.05 or P by more than 5% from the finished state (the
// validation tests' bounds, tests/packing_support.hpp). Prints one line per packing and, per
// scene and hold, the relaxed count, the mean cost in simulated time and CPU seconds.
// Scenes: spheres (mu 0), bidisperse (1 : 1.4 spheres, 50 + 50, mu 0), spheres_mu1, s6 (the
// reduced campaign's 125-sphere clump, mu 0), s6_mu1. --root is the project's root (clumps).
#include <fmt/format.h>

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "io/error.hpp"
#include "protocols/driver.hpp"
#include "protocols/packing.hpp"

using namespace superdem;

namespace {

nlohmann::json scene_case(const std::string& scene, const std::string& root, int seed, double hold) {
  nlohmann::json c = {{"box", {{"packing_fraction", 0.15}}},
                      {"seed", seed},
                      {"initial", {{"speed", 0.1}}},
                      {"protocol", {{"type", "packing"}, {"hold_time", hold}}}};
  const double mu = scene.ends_with("_mu1") ? 1.0 : 0.0;
  c["contact"] = {{"mu", mu}};
  if (scene == "bidisperse") {
    c["shapes"] = {{{"name", "small"}, {"sphere", 1.0}}, {{"name", "large"}, {"sphere", 1.4}}};
    c["bodies"] = {{{"shape", "small"}, {"count", 50}}, {{"shape", "large"}, {"count", 50}}};
  } else if (scene == "spheres" || scene == "spheres_mu1") {
    c["shapes"] = {{{"name", "ball"}, {"sphere", 1.0}}};
    c["bodies"] = {{{"shape", "ball"}, {"count", 100}}};
  } else if (scene == "s6" || scene == "s6_mu1") {
    c["shapes"] = {{{"name", "cube"}, {"file", root + "/clumps/ladder/s6_n125.txt"}}};
    c["bodies"] = {{{"shape", "cube"}, {"count", 100}}};
  } else {
    throw Error("--scenes", "unknown scene \"" + scene + "\" (spheres, bidisperse, spheres_mu1, s6, s6_mu1)");
  }
  return c;
}

struct Outcome {
  double phi = 0, z = 0, pressure = 0, time = 0, cpu = 0;
  double worst_dz = 0, worst_dp = 0, relaxed_at = -1;  // relaxed_at < 0: never
};

Outcome audit(const nlohmann::json& j, double run_on) {
  const CaseConfig c = read_case(j, ".");
  Simulation sim(initial_state(c), c.settings);
  PackingProtocol protocol(read_packing_settings(c.protocol, "/protocol"));
  const std::clock_t start = std::clock();
  while (!protocol.advance(sim)) {
  }
  Outcome o;
  o.cpu = double(std::clock() - start) / CLOCKS_PER_SEC;
  o.time = sim.state().time;
  const nlohmann::json packed = measure_packing(sim);
  o.phi = packed["packing_fraction"]["phi"].get<double>();
  o.z = packed["coordination"]["z_no_rattlers"].get<double>();
  o.pressure = packed["stress"]["pressure_kn_units"].get<double>();
  sim.mutable_settings().drag_time = 0.0;
  const std::int64_t slice = static_cast<std::int64_t>(run_on / 20.0 / sim.settings().dt);
  for (int k = 1; k <= 20; ++k) {
    sim.run(slice);
    const nlohmann::json m = measure_packing(sim);
    const double dz = std::abs(m["coordination"]["z_no_rattlers"].get<double>() - o.z);
    const double dp = std::abs(m["stress"]["pressure_kn_units"].get<double>() / o.pressure - 1.0);
    o.worst_dz = std::max(o.worst_dz, dz);
    o.worst_dp = std::max(o.worst_dp, dp);
    if (o.relaxed_at < 0 && (dz > 0.05 || dp > 0.05)) o.relaxed_at = run_on * k / 20.0;
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"How many finished packings relax when run on with the drag off, against the hold time"};
  int seeds = 8;
  std::vector<double> holds = {2.0, 8.0};
  double run_on = 10.0;
  std::vector<std::string> scenes = {"spheres", "bidisperse", "spheres_mu1"};
  std::string root = ".";
  app.add_option("--seeds", seeds, "seeds 1..N per scene and hold")->check(CLI::Range(1, 1000));
  app.add_option("--holds", holds, "hold times to compare")->delimiter(',')->check(CLI::PositiveNumber);
  app.add_option("--run-on", run_on, "drag-off run-on after each packing, time units")->check(CLI::PositiveNumber);
  app.add_option("--scenes", scenes, "spheres, bidisperse, spheres_mu1, s6, s6_mu1")->delimiter(',');
  app.add_option("--root", root, "the project's root (for clumps/)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (const std::string& scene : scenes) scene_case(scene, root, 1, holds.front());  // bad names before any work
    std::printf("# packing stability audit: %d seeds, run on %g time units without drag; relaxed = |dz| > 0.05 or "
                "|dP/P| > 0.05 at any of 20 times\n", seeds, run_on);
    std::printf("%-12s %5s %4s %8s %7s %10s %8s %7s %8s %8s %10s\n", "scene", "hold", "seed", "phi", "z", "P", "t",
                "cpu_s", "max|dz|", "max|dP|", "relaxed_at");
    std::vector<std::string> summary;
    for (const std::string& scene : scenes) {
      for (double hold : holds) {
        int relaxed = 0;
        double time = 0, cpu = 0;
        for (int seed = 1; seed <= seeds; ++seed) {
          const Outcome o = audit(scene_case(scene, root, seed, hold), run_on);
          std::printf("%-12s %5g %4d %8.4f %7.3f %10.4e %8.1f %7.1f %8.3f %8.3f %10s\n", scene.c_str(), hold, seed,
                      o.phi, o.z, o.pressure, o.time, o.cpu, o.worst_dz, o.worst_dp,
                      o.relaxed_at < 0 ? "never" : fmt::format("{:g}", o.relaxed_at).c_str());
          std::fflush(stdout);
          relaxed += o.relaxed_at >= 0;
          time += o.time / seeds;
          cpu += o.cpu / seeds;
        }
        summary.push_back(fmt::format("{:<12} hold {:>4g}: {}/{} relaxed; mean t {:.1f}, mean cpu {:.1f} s", scene, hold,
                                      relaxed, seeds, time, cpu));
      }
    }
    std::printf("# summary\n");
    for (const std::string& line : summary) std::printf("# %s\n", line.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "packing_stability: %s\n", e.what());
    return 2;
  }
}
