// Kernel microbenchmark (issue 10, "near the limit"): on each bench scene's own contact list
// (the anchor states of `superdem bench`, with its settings: mu 0.5, dt 1e-4, its skin per
// scene, LAMMPS' lever arm), the force kernel alone (compute_forces on the built list, repeated) against
// the whole step, and the step's other parts timed one by one: the two half kicks, the drift
// (translation + rotation), wrapping into the box, the sphere frames (the listed spheres', as a
// step between builds moves them), the rebuild test, and the
// list builds (the time of one build times the builds per step of the scene's run). Medians of
// repeats of this thread's CPU time; each part is timed on copies of the scene's state, so nothing
// changes the scene.
//
//   build-speed/kernel [--repeats R] [--scale S] [--scene NAME]...
//
// The force pass's first pass (find_touching: branch vectors and the candidate test) is timed
// alone too, to split the kernel into its candidate scan and its contact law.

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "boundary/periodic.hpp"
#include "dynamics/force_pass.hpp"
#include "dynamics/guard.hpp"
#include "dynamics/integrator.hpp"
#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "version/version.hpp"

#include "thread_clock.hpp"

using namespace superdem;

namespace {

struct Scene {
  std::string name, states, clump;
  double erate;
  std::int64_t steps;  ///< the bench's step count
  double skin = 0.02;  ///< the bench's (src/cli/bench_command.cpp)
};

const std::vector<Scene> scenes = {
    {"spheres-dilute", "bodies_spheres.eq.txt", "superball_s2.txt", 0, 20000},
    {"s3-dilute", "bodies_s3.eq.txt", "superball_s3.txt", 0, 3000},
    {"s6-dilute", "bodies_s6.eq.txt", "superball_s6.txt", 0, 1500},
    {"spheres-dense", "bodies_spheres.dense.txt", "superball_s2.txt", 0, 5000},
    {"s3-dense", "bodies_s3.dense.txt", "superball_s3.txt", 0, 1000},
    {"s6-dense", "bodies_s6.dense.txt", "superball_s6.txt", 0, 1000},
    {"spheres-shear", "bodies_spheres.dense.txt", "superball_s2.txt", 0.1, 5000, 0.12},
    {"s3-shear", "bodies_s3.dense.txt", "superball_s3.txt", 0.1, 1000},
    {"s6-shear", "bodies_s6.dense.txt", "superball_s6.txt", 0.1, 1000},
};

/// The bench's scene: the anchors' start state, the deck's affine profile for the sheared ones.
SystemState scene_state(const Scene& sc, SimulationSettings& settings) {
  const std::string anchors = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps";
  const nlohmann::json j = {{"shapes", {{{"name", "c"}, {"file", anchors + "/clumps/" + sc.clump}, {"mass", "file"}}}},
                            {"start", {{"file", anchors + "/states/" + sc.states}, {"shape", "c"}}},
                            {"contact", {{"mu", 0.5}, {"lever_arm", "sphere_radius"}}},
                            {"dt", 1e-4},
                            {"skin", sc.skin},
                            {"steps", 1}};
  const CaseConfig c = read_case(j, ".");
  settings = c.settings;
  SystemState s = initial_state(c);
  if (sc.erate > 0) {
    const double y_mid = s.box.lo.y() + 0.5 * s.box.length.y();
    for (std::size_t b = 0; b < s.bodies.size(); ++b) s.bodies.velocity[b].x() += sc.erate * (s.bodies.position[b].y() - y_mid);
    s.box.tilt_xy_rate = sc.erate * s.box.length.y();
  }
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Seconds per call of `body` (called `n` times per repeat), median over repeats; `setup` runs
/// untimed before each repeat.
double time_per_call(int repeats, std::int64_t n, const std::function<void()>& setup,
                     const std::function<void()>& body) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    setup();
    const double t0 = cpu_seconds();
    for (std::int64_t k = 0; k < n; ++k) body();
    t.push_back((cpu_seconds() - t0) / n);
  }
  return median(t);
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 5;
  double scale = 0.2;
  std::vector<std::string> only;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string a = argv[k];
    if (a == "--repeats") repeats = std::stoi(argv[k + 1]);
    else if (a == "--scale") scale = std::stod(argv[k + 1]);
    else if (a == "--scene") only.push_back(argv[k + 1]);
    else {
      std::fprintf(stderr, "kernel: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::printf("# superdem %s kernel microbenchmark: the bench's scenes and settings, medians of %d, CPU microseconds per step\n",
              code_version(), repeats);
  std::printf("%-15s %8s %8s %8s | %9s %9s %6s | %8s %8s %7s %7s %7s %7s %7s %7s | %8s %6s | %7s\n", "scene",
              "cands", "touch", "steps", "step", "kernel", "x", "scan*", "law*", "kicks", "drift", "wrap", "frames",
              "rebld?", "builds", "other", "b/step", "guard%");
  for (const Scene& sc : scenes) {
    if (!only.empty() && std::find(only.begin(), only.end(), sc.name) == only.end()) continue;
    SimulationSettings settings;
    const SystemState start = scene_state(sc, settings);
    const std::int64_t steps = std::max<std::int64_t>(20, std::llround(sc.steps * scale));

    // The whole step, from the scene's start (a fresh Simulation per repeat: the same trajectory).
    std::unique_ptr<Simulation> sim;
    std::int64_t builds = 0;
    const double step = time_per_call(
        repeats, steps, [&] { sim = std::make_unique<Simulation>(start, settings); }, [&] { sim->step(); });
    builds = sim->list_builds() - 1;  // the constructor's build is not the run's
    const double builds_per_step = static_cast<double>(builds) / steps;

    // The force kernel alone on the list and frames of the run's last step (its actual contacts).
    SystemState state = sim->state();
    const SphereFrames frames = sim->frames();
    ContactList list = sim->contact_list();
    WallContacts walls;
    ForceScratch scratch;
    const std::int64_t evaluation = state.step + 1;
    ContactTotals totals = compute_forces(state, frames, list, walls, settings.contact, settings.dt, evaluation,
                                          {.update_springs = false, .observe = true}, scratch);
    const std::int64_t touching = totals.sphere_contacts;
    // Every call is the next step's force evaluation of this state: springs and their last-touch
    // steps are put back before each call (else a spring repeated on fixed positions would grow to
    // the Coulomb cap and slide, which real steps mostly do not); the put-back is timed alone and
    // taken off.
    const std::vector<Vec3> springs = list.spring;
    const std::vector<std::int64_t> touched = list.last_touch;
    auto put_back = [&] {
      std::copy(springs.begin(), springs.end(), list.spring.begin());
      std::copy(touched.begin(), touched.end(), list.last_touch.begin());
    };
    const double put_back_time = time_per_call(repeats, steps, [] {}, put_back);
    const double kernel = time_per_call(
                              repeats, steps, [] {},
                              [&] {
                                put_back();
                                compute_forces(state, frames, list, walls, settings.contact, settings.dt, evaluation,
                                               {.update_springs = true, .observe = false}, scratch);
                              }) -
                          put_back_time;

    // The kernel's first pass alone (find_touching: branch vectors and the candidate test),
    // to split scan from contact law.
    // (On a copy of the list: for one sphere per body the scan marks the touching pairs.)
    ForceScratch scan_scratch;
    ContactList scan_list = list;
    volatile std::size_t scan_hits = 0;
    const double scan = time_per_call(repeats, steps, [] {}, [&] {
      scan_hits = find_touching(state, frames, scan_list, state.step + 1, scan_scratch);
    });

    // The other parts of the step, each on a copy of the state.
    Bodies bodies = state.bodies;
    // (As the run's last step kicked: only the bodies in contact when its force pass listed them.)
    const std::vector<std::int32_t>* only = sim->forced_bodies().listed();
    const double kicks = 2.0 * time_per_call(
                                   repeats, steps, [&] { bodies = state.bodies; },
                                   [&] { kick(bodies, state.shapes, 0.5 * settings.dt, all_bodies, only); });
    const double drift_time = time_per_call(
        repeats, steps, [&] { bodies = state.bodies; },
        [&] { drift(bodies, state.shapes, settings.dt, settings.rotation); });
    const double wrap = time_per_call(
        repeats, steps, [&] { bodies = state.bodies; }, [&] { wrap_into_box(state.box, bodies); });
    SphereFrames frames_copy = frames;
    const double frame_time = time_per_call(repeats, steps, [] {}, [&] {
      frames_copy.update_listed(state, 0, state.bodies.size(), list.listed_spheres);
    });
    // The rebuild test as a step runs it: after a drift of this state's largest coordinate move,
    // so that centred spheres measure only when MoveBound could reach the skin (with positions
    // fixed, less often than in a run, where the measured moves grow: 3% against 9% of the
    // dilute-sphere steps).
    double largest_move = 0.0;
    for (const Vec3& v : state.bodies.velocity) largest_move = std::max(largest_move, settings.dt * v.cwiseAbs().maxCoeff());
    const double rebuild_test = time_per_call(repeats, steps, [] {}, [&] {
      list.note_drift(largest_move, state.box);
      (void)list.needs_rebuild(state);
    });
    const std::int64_t build_calls = std::max<std::int64_t>(3, steps / 50);
    ContactList rebuilt = list;
    const double one_build = time_per_call(repeats, build_calls, [] {}, [&] { rebuilt.build(state, frames, state.step); });
    const double build_share = one_build * builds_per_step;
    // The runtime guard's check (checks + snapshot of the last good state), per step at its
    // default interval of 100 steps.
    RuntimeGuard guard(*sim, GuardSettings{});
    const double guard_check = time_per_call(repeats, 5, [] {}, [&] { (void)guard.check(*sim); });
    const double guard_observe = time_per_call(repeats, 5, [] {}, [&] { (void)sim->observe(); });
    const double guard_snapshot = time_per_call(repeats, 5, [] {}, [&] { (void)sim->snapshot(); });
    if (std::getenv("SUPERDEM_GUARD_PARTS")) {
      // (A protocol run's guard: energy may grow, so it is not computed.)
      RuntimeGuard growing(*sim, GuardSettings{.energy_may_grow = true});
      const double growing_check = time_per_call(repeats, 5, [] {}, [&] { (void)growing.check(*sim); });
      std::printf("# %s guard check %.1f us: observe %.1f us, snapshot %.1f us; with energy_may_grow %.1f us\n",
                  sc.name.c_str(), 1e6 * guard_check, 1e6 * guard_observe, 1e6 * guard_snapshot, 1e6 * growing_check);
    }
    const double other = step - kernel - kicks - drift_time - wrap - frame_time - rebuild_test - build_share;
    std::printf("%-15s %8zu %8lld %8lld | %9.2f %9.2f %6.2f | %8.2f %8.2f %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f | %8.2f %6.3f | %7.2f\n",
                sc.name.c_str(), list.sphere_a.size(), static_cast<long long>(touching), static_cast<long long>(steps),
                1e6 * step, 1e6 * kernel, step / kernel, 1e6 * scan, 1e6 * (kernel - scan), 1e6 * kicks,
                1e6 * drift_time, 1e6 * wrap, 1e6 * frame_time, 1e6 * rebuild_test, 1e6 * build_share, 1e6 * other,
                builds_per_step, 100.0 * guard_check / 100.0 / step);
    std::fflush(stdout);
  }
  std::printf("# step: whole Simulation::step; kernel: compute_forces alone on the last step's list; x = step / kernel.\n"
              "# scan*: the kernel's first pass alone (find_touching: branch vectors + distance test; for\n"
              "#   one sphere per body also the touching pairs' compaction),\n"
              "#   law* = kernel - scan*.\n"
              "# rebld?: the rebuild test after a drift (centred spheres measure only when the move bound could reach\n"
              "#   the skin); builds: one list build times builds per step (b/step); other = step - every part timed.\n"
              "# guard%%: one RuntimeGuard::check (checks, energy, snapshot) every 100 steps, in %% of the step.\n");
  return 0;
}
