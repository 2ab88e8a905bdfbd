// A flow's neighbour list against its skin (issue 10): from a checkpoint of a run (e.g. a
// sheared clump flow of a reduced campaign), the engine steps on as the checkpoint left it (walls
// at their velocities, no servo) for a number of steps, once per skin, and reports this thread's
// CPU time per step, the list builds per step and the candidates. The forces do not depend on the
// skin (contact_list.hpp, "Order"), so every skin must end in the same bits: the tool checks
// the final kinetic energy and contacts agree, and says so.
//
//   build-speed/flow_list CHECKPOINT [--case FILE] [--steps N] [--repeats R] [--skin S]...
//
// The case is the run's input.json (default: the one beside the checkpoints folder).
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dynamics/simulation.hpp"
#include "neighbor/contact_list.hpp"
#include "neighbor/sphere_frames.hpp"
#include "io/case_config.hpp"
#include "io/checkpoint.hpp"
#include "io/error.hpp"

#include "thread_clock.hpp"

using namespace superdem;

namespace {

int run(int argc, char** argv) {
  std::string path, case_path;
  std::int64_t steps = 2000;
  int repeats = 3;
  std::vector<double> skins;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) throw Error("flow_list", arg + " needs a value");
      return argv[++a];
    };
    if (arg == "--steps") steps = std::stoll(value());
    else if (arg == "--repeats") repeats = std::stoi(value());
    else if (arg == "--case") case_path = value();
    else if (arg == "--skin") skins.push_back(std::stod(value()));
    else if (!arg.empty() && arg[0] == '-') throw Error("flow_list", "unknown option " + arg);
    else path = arg;
  }
  if (path.empty()) throw Error("flow_list", "usage: flow_list CHECKPOINT [--steps N] [--repeats R] [--skin S]...");
  if (steps < 1 || repeats < 1) throw Error("flow_list", "--steps and --repeats must be positive");
  const Checkpoint cp = read_checkpoint(path);
  namespace fs = std::filesystem;
  if (case_path.empty()) case_path = (fs::path(path).parent_path().parent_path() / "input.json").string();
  std::ifstream in(case_path);
  if (!in) throw Error("flow_list", "cannot read the case " + case_path + " (give it with --case)");
  const CaseConfig config = read_case(nlohmann::json::parse(in), fs::path(case_path).parent_path().string());
  if (skins.empty()) skins.push_back(config.settings.skin);
  std::printf("# superdem flow_list: %s, %zu bodies, dt %.4g, %lld steps, medians of %d (thread CPU time)\n",
              path.c_str(), cp.state.bodies.size(), config.settings.dt, static_cast<long long>(steps), repeats);
  std::printf("%8s %12s %10s %12s %10s %10s %22s %8s\n", "skin", "us/step", "steps/s", "builds/step", "us/build", "cands",
              "kinetic", "contacts");
  double reference_energy = 0.0;
  std::int64_t reference_contacts = -1;
  bool same = true;
  for (double skin : skins) {
    SimulationSettings settings = config.settings;
    settings.skin = skin;
    std::vector<double> times, build_times;
    Observation end;
    std::int64_t builds = 0, candidates = 0;
    for (int r = 0; r < repeats; ++r) {
      Simulation sim(cp.state, settings);
      const double t0 = cpu_seconds();
      sim.run(steps);
      times.push_back(cpu_seconds() - t0);
      end = sim.observe();
      builds = sim.contact_list().builds() - 1;  // the constructor's build is not the run's
      candidates = static_cast<std::int64_t>(sim.contact_list().sphere_a.size());
      // One build on the end state, alone (fresh frames: a build reads every offset).
      const SystemState state = sim.snapshot();
      SphereFrames frames;
      frames.layout(state);
      frames.update(state);
      ContactList list = sim.contact_list();
      const int calls = 20;
      const double b0 = cpu_seconds();
      for (int c = 0; c < calls; ++c) list.build(state, frames, state.step);
      build_times.push_back((cpu_seconds() - b0) / calls);
    }
    std::sort(build_times.begin(), build_times.end());
    std::sort(times.begin(), times.end());
    const double t = times[times.size() / 2] / static_cast<double>(steps);
    const double kinetic = end.kinetic.translational + end.kinetic.rotational;
    if (reference_contacts < 0) reference_energy = kinetic, reference_contacts = end.sphere_contacts;
    same = same && kinetic == reference_energy && end.sphere_contacts == reference_contacts;
    std::printf("%8.3f %12.2f %10.0f %12.4f %10.1f %10lld %22.16g %8lld\n", skin, 1e6 * t, 1.0 / t,
                static_cast<double>(builds) / static_cast<double>(steps), 1e6 * build_times[build_times.size() / 2],
                static_cast<long long>(candidates), kinetic,
                static_cast<long long>(end.sphere_contacts));
  }
  std::printf("# every skin ends in the same kinetic energy and contacts: %s\n", same ? "yes" : "NO");
  return same ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "flow_list: %s\n", e.what());
    return 2;
  }
}
