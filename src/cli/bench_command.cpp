// superdem bench: the reference scenes of ../shared/anchors/lammps from the same start states,
// timed (median of repeats), and LAMMPS run side by side on the same machine where `lmp` is
// installed. A benchmark, never a test.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/commands.hpp"
#include "dynamics/simulation.hpp"
#include "io/body_states.hpp"
#include "io/error.hpp"
#include "io/shape_file.hpp"

namespace superdem {

namespace {

struct Scene {
  std::string name;
  std::string states;      ///< file in anchors/states
  std::string clump;       ///< file in anchors/clumps
  std::string lammps_deck; ///< bench/in.bench or bench_dense/in.dense
  std::string lammps_data;
  bool rigid;
  double erate;            ///< homogeneous shear rate (0: as is)
  std::int64_t steps;      ///< steps per timed run (LAMMPS' own counts, scaled by --scale)
};

const std::vector<Scene> scenes = {
    {"spheres-dilute", "bodies_spheres.eq.txt", "superball_s2.txt", "bench/in.bench", "bench/data.spheres.eq", false, 0, 20000},
    {"s3-dilute", "bodies_s3.eq.txt", "superball_s3.txt", "bench/in.bench", "bench/data.s3.eq", true, 0, 3000},
    {"s6-dilute", "bodies_s6.eq.txt", "superball_s6.txt", "bench/in.bench", "bench/data.s6.eq", true, 0, 1500},
    {"spheres-dense", "bodies_spheres.dense.txt", "superball_s2.txt", "bench_dense/in.dense", "bench_dense/data.spheres.dense", false, 0, 5000},
    {"s3-dense", "bodies_s3.dense.txt", "superball_s3.txt", "bench_dense/in.dense", "bench_dense/data.s3.dense", true, 0, 1000},
    {"s6-dense", "bodies_s6.dense.txt", "superball_s6.txt", "bench_dense/in.dense", "bench_dense/data.s6.dense", true, 0, 1000},
    {"spheres-shear", "bodies_spheres.dense.txt", "superball_s2.txt", "bench_dense/in.dense", "bench_dense/data.spheres.dense", false, 0.1, 5000},
    {"s3-shear", "bodies_s3.dense.txt", "superball_s3.txt", "bench_dense/in.dense", "bench_dense/data.s3.dense", true, 0.1, 1000},
    {"s6-shear", "bodies_s6.dense.txt", "superball_s6.txt", "bench_dense/in.dense", "bench_dense/data.s6.dense", true, 0.1, 1000},
};

struct Timing {
  double steps_per_second = 0;
  std::size_t candidates = 0;   ///< sphere pairs in the list at the end
  std::int64_t builds = 0;      ///< list builds during the run
  std::int64_t contacts_start = 0, contacts_end = 0;
  double ke_start = 0, ke_end = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

SystemState scene_state(const Scene& sc, const std::string& anchors) {
  const ClumpFile clump = read_clump_file(anchors + "/clumps/" + sc.clump);
  SystemState s;
  s.shapes = {make_shape(sc.clump, clump.spheres, *clump.mass, Vec3::Zero(), Mat3(clump.inertia->asDiagonal()),
                         anchors + "/clumps/" + sc.clump)};
  const BodyStatesFile file = read_body_states(anchors + "/states/" + sc.states);
  s.box.lo = file.box->first;
  s.box.length = file.box->second - file.box->first;
  const Shape& sh = s.shapes[0];
  const double y_mid = s.box.lo.y() + 0.5 * s.box.length.y();
  for (const BodyStateRecord& b : file.bodies) {
    Vec3 v = b.velocity;
    if (sc.erate > 0) v.x() += sc.erate * (b.position.y() - y_mid);  // the deck's affine start profile
    const Vec3 body_w = b.orientation.conjugate() * b.angular_velocity;
    s.bodies.add(b.id, 0, b.position, b.orientation, v, b.orientation * body_w.cwiseProduct(sh.inertia()));
  }
  s.box.tilt_xy_rate = sc.erate * s.box.length.y();
  return s;
}

Timing run_superdem(const Scene& sc, const std::string& anchors, std::int64_t steps, double skin) {
  SimulationSettings settings;
  settings.dt = 1e-4;
  settings.skin = skin;
  settings.contact.mu = 0.5;
  settings.contact.lever_arm = LeverArm::sphere_radius;  // the same physics as the LAMMPS decks
  Simulation sim(scene_state(sc, anchors), settings);
  Timing t;
  Observation o = sim.observe();
  t.contacts_start = o.sphere_contacts;
  t.ke_start = o.kinetic.total();
  const auto start = std::chrono::steady_clock::now();
  sim.run(steps);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  o = sim.observe();
  t.contacts_end = o.sphere_contacts;
  t.ke_end = o.kinetic.total();
  t.steps_per_second = steps / seconds;
  t.candidates = sim.candidate_pairs();
  t.builds = sim.list_builds() - 1;
  return t;
}

/// Runs LAMMPS by argument vector (no shell) and reads its loop time.
double run_lammps(const Scene& sc, const std::string& anchors, std::int64_t steps, int ranks, double skin,
                  const std::filesystem::path& work) {
  const std::filesystem::path deck = std::filesystem::path(anchors) / sc.lammps_deck;
  const std::filesystem::path log = work / fmt::format("{}_np{}.log", sc.name, ranks);
  std::vector<std::string> args = {"mpirun", "--allow-run-as-root", "--oversubscribe", "-np", std::to_string(ranks),
                                   "lmp", "-in", deck.string(), "-var", "data",
                                   (std::filesystem::path(anchors) / sc.lammps_data).string(), "-var", "rigid",
                                   sc.rigid ? "1" : "0", "-var", "nrun", std::to_string(steps), "-log", log.string(),
                                   "-screen", "none"};
  if (sc.lammps_deck.find("in.bench") != std::string::npos) {
    args.insert(args.end(), {"-var", "skin", fmt::format("{}", skin)});
  } else {
    args.insert(args.end(), {"-var", "erate", fmt::format("{}", sc.erate), "-var", "tag",
                             (work / sc.name).string()});
  }
  const pid_t pid = fork();
  if (pid == 0) {
    // The dense deck includes in.contacts from its own folder; everything it writes goes to `work`.
    if (chdir(deck.parent_path().c_str()) != 0) _exit(127);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream in(log);
  std::string line;
  static const std::regex loop(R"(Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps)");
  double seconds = 0;
  std::smatch m;
  // The decks also run zero-step segments (contact counts): take the timed one.
  while (std::getline(in, line))
    if (std::regex_search(line, m, loop) && std::stoll(m[2]) == steps) seconds = std::stod(m[1]);
  return seconds > 0 ? steps / seconds : 0.0;
}

bool have_lammps() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string p(path);
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = p.find(':', start);
    const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!dir.empty() && access((dir + "/lmp").c_str(), X_OK) == 0) return true;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return false;
}

}  // namespace

int bench_command(int argc, char** argv) {
  CLI::App app{"The reference scenes, timed, side by side with LAMMPS", "superdem bench"};
  std::string anchors = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps";
  std::vector<std::string> only;
  int repeats = 3;
  double scale = 1.0, skin = 0.02, lammps_skin = 0.2;
  bool no_lammps = false;
  std::string json_out;
  app.add_option("--anchors", anchors, "the anchors folder (decks, states, clumps)");
  app.add_option("--scene", only, "run only these scenes");
  app.add_option("--repeats", repeats, "timed repeats per scene (the median is reported)")->check(CLI::Range(1, 99));
  app.add_option("--scale", scale, "multiply every scene's step count")->check(CLI::Range(1e-3, 1e3));
  app.add_option("--skin", skin, "superdem's Verlet skin")->check(CLI::Range(1e-4, 2.0));
  app.add_option("--lammps-skin", lammps_skin, "LAMMPS' neighbour skin (dilute decks only)");
  app.add_flag("--no-lammps", no_lammps, "do not run LAMMPS beside");
  app.add_option("--json", json_out, "also write the table as JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (!std::filesystem::exists(anchors + "/states")) throw Error("--anchors", "no states/ folder under " + anchors);
  for (const std::string& name : only)
    if (std::none_of(scenes.begin(), scenes.end(), [&](const Scene& s) { return s.name == name; }))
      throw Error("--scene", "unknown scene \"" + name + "\"");
  const bool lammps = !no_lammps && have_lammps();
  const std::filesystem::path work = std::filesystem::temp_directory_path() / fmt::format("superdem-bench-{}", getpid());
  if (lammps) std::filesystem::create_directories(work);
  fmt::print("# superdem {} bench: mu 0.5, dt 1e-4, skin {} (LAMMPS {}), medians of {}{}\n", SUPERDEM_VERSION, skin,
             lammps_skin, repeats, lammps ? "" : " (LAMMPS not run)");
  fmt::print("{:<15} {:>7} {:>7} {:>11} {:>13} {:>12} {:>11} {:>9} {:>9} {:>11} {:>11} {:>10} {:>6}\n", "scene", "bodies", "steps",
             "steps/s", "sphere-st/s", "body-st/s", "LAMMPS st/s", "ratio", "L 2rk", "contacts", "KE end/start", "candidates", "builds");
  nlohmann::json table = nlohmann::json::array();
  for (const Scene& sc : scenes) {
    if (!only.empty() && std::find(only.begin(), only.end(), sc.name) == only.end()) continue;
    const SystemState probe = scene_state(sc, anchors);
    const std::size_t bodies = probe.bodies.size();
    const std::size_t spheres = bodies * probe.shapes[0].spheres.size();
    const std::int64_t steps = std::max<std::int64_t>(10, std::llround(sc.steps * scale));
    std::vector<double> rates;
    Timing last;
    for (int r = 0; r < repeats; ++r) {
      last = run_superdem(sc, anchors, steps, skin);
      rates.push_back(last.steps_per_second);
    }
    const double ours = median(rates);
    double theirs = 0, theirs2 = 0;
    if (lammps) {
      std::vector<double> l1, l2;
      for (int r = 0; r < repeats; ++r) {
        l1.push_back(run_lammps(sc, anchors, steps, 1, lammps_skin, work));
        l2.push_back(run_lammps(sc, anchors, steps, 2, lammps_skin, work));
      }
      theirs = median(l1);
      theirs2 = median(l2);
    }
    fmt::print("{:<15} {:>7} {:>7} {:>11.4g} {:>13.4g} {:>12.4g} {:>11.4g} {:>9} {:>9.4g} {:>5}/{:<5} {:>11.5f} {:>10} {:>6}\n",
               sc.name, bodies, steps, ours, ours * spheres, ours * bodies, theirs,
               theirs > 0 ? fmt::format("{:.2f}", ours / theirs) : "-", theirs2, last.contacts_start,
               last.contacts_end, last.ke_end / std::max(last.ke_start, 1e-300), last.candidates, last.builds);
    std::fflush(stdout);
    table.push_back({{"scene", sc.name}, {"bodies", bodies}, {"spheres", spheres}, {"steps", steps},
                     {"steps_per_second", ours}, {"sphere_steps_per_second", ours * spheres},
                     {"lammps_steps_per_second_1rank", theirs}, {"lammps_steps_per_second_2ranks", theirs2},
                     {"ratio_1rank", theirs > 0 ? ours / theirs : 0.0}, {"contacts_start", last.contacts_start},
                     {"contacts_end", last.contacts_end}, {"ke_start", last.ke_start}, {"ke_end", last.ke_end},
                     {"candidate_pairs", last.candidates}, {"list_builds", last.builds}});
  }
  if (!json_out.empty()) std::ofstream(json_out) << table.dump(2) << "\n";
  if (lammps) std::filesystem::remove_all(work);
  return 0;
}

}  // namespace superdem
