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
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "cli/commands.hpp"
#include "dynamics/simulation.hpp"
#include "io/body_states.hpp"
#include "io/error.hpp"
#include "io/shape_file.hpp"
#include "version/version.hpp"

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
  /// superdem's skin for the scene, its best of 0.02, 0.03, 0.05, 0.07 (tests/perf/
  /// bench_2026-12-21_spheres.txt): the clumps' lists are long, so the thinnest. The sheared
  /// spheres rebuild every 30 steps at 0.02; since their candidate scan costs 1.6 ns a pair
  /// (the row scan), 0.12 is their best, 7% over 0.05 (bench_skin_shear_2026-12-23.txt).
  double skin = 0.02;
};

const std::vector<Scene> scenes = {
    {"spheres-dilute", "bodies_spheres.eq.txt", "superball_s2.txt", "bench/in.bench", "bench/data.spheres.eq", false, 0, 20000},
    {"s3-dilute", "bodies_s3.eq.txt", "superball_s3.txt", "bench/in.bench", "bench/data.s3.eq", true, 0, 3000},
    {"s6-dilute", "bodies_s6.eq.txt", "superball_s6.txt", "bench/in.bench", "bench/data.s6.eq", true, 0, 1500},
    {"spheres-dense", "bodies_spheres.dense.txt", "superball_s2.txt", "bench_dense/in.dense", "bench_dense/data.spheres.dense", false, 0, 5000},
    {"s3-dense", "bodies_s3.dense.txt", "superball_s3.txt", "bench_dense/in.dense", "bench_dense/data.s3.dense", true, 0, 1000},
    {"s6-dense", "bodies_s6.dense.txt", "superball_s6.txt", "bench_dense/in.dense", "bench_dense/data.s6.dense", true, 0, 1000},
    {"spheres-shear", "bodies_spheres.dense.txt", "superball_s2.txt", "bench_dense/in.dense", "bench_dense/data.spheres.dense", false, 0.1, 5000, 0.12},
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

/// The deck LAMMPS runs. The dense deck fixes its skin (`neighbor 0.2 bin`); for any other
/// skin a copy is written into `work` with that one line replaced by `${skin}`, so every other
/// line (and the `include in.contacts` relative to the deck's folder, our working directory)
/// stays the anchors' own.
std::filesystem::path lammps_deck(const Scene& sc, const std::string& anchors, double skin,
                                  const std::filesystem::path& work) {
  const std::filesystem::path deck = std::filesystem::path(anchors) / sc.lammps_deck;
  if (sc.lammps_deck.find("in.bench") != std::string::npos || skin == 0.2) return deck;
  const std::filesystem::path patched = work / "in.dense.skin";
  if (std::filesystem::exists(patched)) return patched;
  std::ifstream in(deck);
  std::ostringstream text;
  text << in.rdbuf();
  std::string deck_text = text.str();
  const std::string fixed = "neighbor       0.2 bin";
  const std::size_t at = deck_text.find(fixed);
  if (at == std::string::npos) throw Error(deck.string(), "no '" + fixed + "' line to give the skin scan its skin");
  deck_text.replace(at, fixed.size(), "variable       skin index 0.2\nneighbor       ${skin} bin");
  std::ofstream(patched) << deck_text;
  return patched;
}

/// Runs LAMMPS by argument vector (no shell) and reads its loop time.
double run_lammps(const Scene& sc, const std::string& anchors, std::int64_t steps, int ranks, double skin,
                  const std::filesystem::path& work) {
  const std::filesystem::path deck = lammps_deck(sc, anchors, skin, work);
  const std::filesystem::path log = work / fmt::format("{}_np{}.log", sc.name, ranks);
  std::vector<std::string> args = {"mpirun", "--allow-run-as-root", "--oversubscribe", "-np", std::to_string(ranks),
                                   "lmp", "-in", deck.string(), "-var", "data",
                                   (std::filesystem::path(anchors) / sc.lammps_data).string(), "-var", "rigid",
                                   sc.rigid ? "1" : "0", "-var", "nrun", std::to_string(steps), "-log", log.string(),
                                   "-screen", "none", "-var", "skin", fmt::format("{}", skin)};
  const std::filesystem::path deck_folder = (std::filesystem::path(anchors) / sc.lammps_deck).parent_path();
  if (sc.lammps_deck.find("in.bench") == std::string::npos) {
    args.insert(args.end(), {"-var", "erate", fmt::format("{}", sc.erate), "-var", "tag",
                             (work / sc.name).string()});
  }
  const pid_t pid = fork();
  if (pid == 0) {
    // The dense deck includes in.contacts from its own folder; everything it writes goes to `work`.
    if (chdir(deck_folder.c_str()) != 0) _exit(127);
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
  double scale = 1.0, skin = 0.0, lammps_skin = 0.2;
  bool no_lammps = false;
  std::string json_out;
  app.add_option("--anchors", anchors, "the anchors folder (decks, states, clumps)");
  app.add_option("--scene", only, "run only these scenes");
  app.add_option("--repeats", repeats, "timed repeats per scene (the median is reported)")->check(CLI::Range(1, 99));
  app.add_option("--scale", scale, "multiply every scene's step count")->check(CLI::Range(1e-3, 1e3));
  app.add_option("--skin", skin, "superdem's Verlet skin for every scene (default: each scene's own)")
      ->check(CLI::Range(1e-4, 2.0));
  bool skin_scan = false;
  app.add_option("--lammps-skin", lammps_skin, "LAMMPS' neighbour skin")->check(CLI::Range(1e-3, 2.0));
  app.add_flag("--lammps-skin-scan", skin_scan,
               "also run LAMMPS at skins 0.2, 0.1, 0.05, 0.02 on 1 and 2 ranks and report its best");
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
  fmt::print("# superdem {} bench: mu 0.5, dt 1e-4, skin {} (LAMMPS {}), medians of {}{}\n", code_version(),
             skin > 0 ? fmt::format("{:g}", skin) : "per scene", lammps_skin, repeats, lammps ? "" : " (LAMMPS not run)");
  fmt::print("{:<15} {:>7} {:>7} {:>11} {:>13} {:>12} {:>11} {:>9} {:>9} {:>11} {:>11} {:>10} {:>6} {:>5}\n", "scene", "bodies", "steps",
             "steps/s", "sphere-st/s", "body-st/s", "LAMMPS st/s", "ratio", "L 2rk", "contacts", "KE end/start", "candidates", "builds",
             "skin");
  nlohmann::json table = nlohmann::json::array();
  for (const Scene& sc : scenes) {
    if (!only.empty() && std::find(only.begin(), only.end(), sc.name) == only.end()) continue;
    const SystemState probe = scene_state(sc, anchors);
    const std::size_t bodies = probe.bodies.size();
    const std::size_t spheres = bodies * probe.shapes[0].spheres.size();
    const std::int64_t steps = std::max<std::int64_t>(10, std::llround(sc.steps * scale));
    const double scene_skin = skin > 0 ? skin : sc.skin;
    // Repeats interleave the codes (superdem, then LAMMPS at each skin on 1 and 2 ranks), so
    // that the shared machine's load drifts over all of them alike.
    std::vector<double> skins = {lammps_skin};
    if (skin_scan)
      for (double k : {0.2, 0.1, 0.05, 0.02})
        if (k != lammps_skin) skins.push_back(k);
    std::vector<double> rates;
    std::vector<std::vector<double>> l1(skins.size()), l2(skins.size());
    Timing last;
    for (int r = 0; r < repeats; ++r) {
      last = run_superdem(sc, anchors, steps, scene_skin);
      rates.push_back(last.steps_per_second);
      if (!lammps) continue;
      for (std::size_t k = 0; k < skins.size(); ++k) {
        l1[k].push_back(run_lammps(sc, anchors, steps, 1, skins[k], work));
        l2[k].push_back(run_lammps(sc, anchors, steps, 2, skins[k], work));
      }
    }
    const double ours = median(rates);
    std::vector<double> m1(skins.size(), 0.0), m2(skins.size(), 0.0);
    for (std::size_t k = 0; k < skins.size() && lammps; ++k) m1[k] = median(l1[k]), m2[k] = median(l2[k]);
    const double theirs = m1[0], theirs2 = m2[0];
    fmt::print("{:<15} {:>7} {:>7} {:>11.4g} {:>13.4g} {:>12.4g} {:>11.4g} {:>9} {:>9.4g} {:>5}/{:<5} {:>11.5f} {:>10} {:>6} {:>5g}\n",
               sc.name, bodies, steps, ours, ours * spheres, ours * bodies, theirs,
               theirs > 0 ? fmt::format("{:.2f}", ours / theirs) : "-", theirs2, last.contacts_start,
               last.contacts_end, last.ke_end / std::max(last.ke_start, 1e-300), last.candidates, last.builds, scene_skin);
    nlohmann::json row = {{"scene", sc.name}, {"bodies", bodies}, {"spheres", spheres}, {"steps", steps},
                          {"steps_per_second", ours}, {"sphere_steps_per_second", ours * spheres}, {"skin", scene_skin},
                          {"lammps_skin", lammps_skin},
                          {"lammps_steps_per_second_1rank", theirs}, {"lammps_steps_per_second_2ranks", theirs2},
                          {"ratio_1rank", theirs > 0 ? ours / theirs : 0.0}, {"contacts_start", last.contacts_start},
                          {"contacts_end", last.contacts_end}, {"ke_start", last.ke_start}, {"ke_end", last.ke_end},
                          {"candidate_pairs", last.candidates}, {"list_builds", last.builds}};
    if (skin_scan && lammps) {
      const std::size_t b1 = std::max_element(m1.begin(), m1.end()) - m1.begin();
      const std::size_t b2 = std::max_element(m2.begin(), m2.end()) - m2.begin();
      std::string l1_text, l2_text;
      nlohmann::json scan = nlohmann::json::array();
      for (std::size_t k = 0; k < skins.size(); ++k) {
        l1_text += fmt::format(" {:g}:{:.4g}", skins[k], m1[k]);
        l2_text += fmt::format(" {:g}:{:.4g}", skins[k], m2[k]);
        scan.push_back({{"skin", skins[k]}, {"steps_per_second_1rank", m1[k]}, {"steps_per_second_2ranks", m2[k]}});
      }
      fmt::print("  LAMMPS skin:steps/s  1 rank{}  best {:g} -> ratio {:.2f}  |  2 ranks{}  best {:g} -> ratio {:.2f}\n",
                 l1_text, skins[b1], ours / m1[b1], l2_text, skins[b2], ours / m2[b2]);
      row["lammps_skin_scan"] = scan;
      row["lammps_best_1rank"] = {{"skin", skins[b1]}, {"steps_per_second", m1[b1]}, {"ratio", ours / m1[b1]}};
      row["lammps_best_2ranks"] = {{"skin", skins[b2]}, {"steps_per_second", m2[b2]}, {"ratio", ours / m2[b2]}};
    }
    std::fflush(stdout);
    table.push_back(row);
  }
  if (skin_scan && lammps) {
    fmt::print("\n# against LAMMPS' best skin (medians of {}): superdem steps/s over LAMMPS steps/s\n", repeats);
    fmt::print("{:<15} {:>11} {:>11} {:>6} {:>8} {:>11} {:>6} {:>8} {:>10} {:>10}\n", "scene", "superdem", "L 1rk best",
               "skin", "ratio", "L 2rk best", "skin", "ratio", fmt::format("ratio@{:g}", lammps_skin),
               fmt::format("ratio2@{:g}", lammps_skin));
    for (const nlohmann::json& row : table) {
      const auto& s0 = row["lammps_skin_scan"][0];
      fmt::print("{:<15} {:>11.4g} {:>11.4g} {:>6g} {:>8.2f} {:>11.4g} {:>6g} {:>8.2f} {:>10.2f} {:>10.2f}\n",
                 row["scene"].get<std::string>(), row["steps_per_second"].get<double>(),
                 row["lammps_best_1rank"]["steps_per_second"].get<double>(), row["lammps_best_1rank"]["skin"].get<double>(),
                 row["lammps_best_1rank"]["ratio"].get<double>(),
                 row["lammps_best_2ranks"]["steps_per_second"].get<double>(), row["lammps_best_2ranks"]["skin"].get<double>(),
                 row["lammps_best_2ranks"]["ratio"].get<double>(),
                 row["steps_per_second"].get<double>() / s0["steps_per_second_1rank"].get<double>(),
                 row["steps_per_second"].get<double>() / s0["steps_per_second_2ranks"].get<double>());
    }
  }
  if (!json_out.empty()) std::ofstream(json_out) << table.dump(2) << "\n";
  if (lammps) std::filesystem::remove_all(work);
  return 0;
}

}  // namespace superdem
