// Strong scaling of the distributed engine on the bench scenes (a benchmark, never a test), with
// LAMMPS on the same decks and rank counts beside it, and the performance model of
// docs/parallel.md computed from what was measured.
//
//   build-mpi/mpi_scaling [--ranks 1,2] [--scene s3-dense ...] [--repeats 3] [--no-lammps]
//                         [--model-only FILE.json] [--json FILE.json] [--pair-ceiling]
//
// Without --worker it is the driver: it starts itself under `mpirun -n R --oversubscribe` for
// every rank count (one fresh job per count and repeat), runs LAMMPS' deck of the scene with
// `mpirun -n R lmp` (as `superdem bench` runs it for one rank), prints the scaling table, then
// the model's table. With --worker (under mpirun) it times one scene and rank 0 writes JSON.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
#include <sys/wait.h>
#include <unistd.h>

#include "geometry/superball.hpp"
#include "io/body_states.hpp"
#include "io/error.hpp"
#include "io/shape_file.hpp"
#include "parallel/distributed_simulation.hpp"
#include "parallel/mpi_session.hpp"

using namespace superdem;

namespace {

struct Scene {
  std::string name, states, clump, lammps_deck, lammps_data;
  bool rigid;
  std::int64_t steps;
  std::string builder_clump;  ///< clumps/<stem>.txt in place of the anchor clump (ideal s = 6 mass)
  double erate = 0.0;         ///< homogeneous shear rate of the sheared scenes (Lees-Edwards; x is not split)
  double skin = 0.02;         ///< superdem's skin, the bench's per scene (src/cli/bench_command.cpp)
};

// The bench's scenes (src/cli/bench_command.cpp) that can be split in two (the single spheres
// since 2026-12-21: issue 10 asks for both rank counts on every scene), and the s = 6 dense
// packing with the builder's 60-sphere clump in place of the 229-sphere one (same poses), for
// the model's smaller-clump column. LAMMPS has no deck for the last.
const std::vector<Scene> scenes = {
    {"spheres-dilute", "bodies_spheres.eq.txt", "superball_s2.txt", "bench/in.bench", "bench/data.spheres.eq", false, 20000, ""},
    {"spheres-dense", "bodies_spheres.dense.txt", "superball_s2.txt", "bench_dense/in.dense", "bench_dense/data.spheres.dense", false, 5000, ""},
    {"s3-dilute", "bodies_s3.eq.txt", "superball_s3.txt", "bench/in.bench", "bench/data.s3.eq", true, 3000, ""},
    {"s3-dense", "bodies_s3.dense.txt", "superball_s3.txt", "bench_dense/in.dense", "bench_dense/data.s3.dense", true, 1000, ""},
    {"s6-dense", "bodies_s6.dense.txt", "superball_s6.txt", "bench_dense/in.dense", "bench_dense/data.s6.dense", true, 1000, ""},
    {"s6-dense-b60", "bodies_s6.dense.txt", "superball_s6.txt", "", "", true, 1000, "s6_f0.95"},
    // The sheared scenes (added 2026-12-21): a tilted box, split along y or z only.
    {"spheres-shear", "bodies_spheres.dense.txt", "superball_s2.txt", "bench_dense/in.dense", "bench_dense/data.spheres.dense", false, 5000, "", 0.1, 0.12},
    {"s3-shear", "bodies_s3.dense.txt", "superball_s3.txt", "bench_dense/in.dense", "bench_dense/data.s3.dense", true, 1000, "", 0.1},
    {"s6-shear", "bodies_s6.dense.txt", "superball_s6.txt", "bench_dense/in.dense", "bench_dense/data.s6.dense", true, 1000, "", 0.1},
};

/// superdem's skin for a scene: `--skin` when given (> 0), else the scene's own.
double scene_skin(const Scene& sc, double skin) { return skin > 0 ? skin : sc.skin; }

const Scene& find_scene(const std::string& name) {
  for (const Scene& s : scenes)
    if (s.name == name) return s;
  throw Error("--scene", "unknown scene \"" + name + "\"");
}

std::string anchors_dir() { return std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps"; }

SystemState scene_state(const Scene& sc) {
  const std::string anchors = anchors_dir();
  SystemState s;
  if (sc.builder_clump.empty()) {
    const ClumpFile clump = read_clump_file(anchors + "/clumps/" + sc.clump);
    s.shapes = {make_shape(sc.clump, clump.spheres, *clump.mass, Vec3::Zero(), Mat3(clump.inertia->asDiagonal()),
                           anchors + "/clumps/" + sc.clump)};
  } else {
    const std::string file = std::string(SUPERDEM_SOURCE_DIR) + "/clumps/" + sc.builder_clump + ".txt";
    const ClumpFile clump = read_clump_file(file);
    s.shapes = {make_shape(sc.builder_clump, clump.spheres, superball_volume(6.0), Vec3::Zero(),
                           Mat3(Vec3::Constant(superball_principal_moment(6.0)).asDiagonal()), file)};
  }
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

// ---------------------------------------------------------------------------------------------
// Worker: one scene on the ranks of this job.

int worker(const std::string& scene_name, double scale, double skin, const std::string& out) {
  tune_mpi_transport();  // as every command does (src/parallel/mpi_session.hpp)
  MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const Scene& sc = find_scene(scene_name);
  SimulationSettings settings;
  settings.dt = 1e-4;
  settings.skin = scene_skin(sc, skin);
  settings.contact.mu = 0.5;
  settings.contact.lever_arm = LeverArm::sphere_radius;  // the decks' physics, as `superdem bench`
  const SystemState start = scene_state(sc);
  const std::int64_t steps = std::max<std::int64_t>(10, std::llround(sc.steps * scale));
  DistributedSimulation sim(start, settings);
  const DistributedCounters before = sim.counters();
  MPI_Barrier(MPI_COMM_WORLD);
  const double t0 = MPI_Wtime();
  sim.run(steps);
  MPI_Barrier(MPI_COMM_WORLD);
  const double seconds = MPI_Wtime() - t0;
  const DistributedCounters& c = sim.counters();
  // Per rank: owned, ghosts, candidates, refresh bytes and messages, rebuild bytes, phase times.
  const std::vector<double> mine = {static_cast<double>(sim.owned_count()),
                                    static_cast<double>(sim.ghost_count()),
                                    static_cast<double>(sim.candidate_pairs()),
                                    static_cast<double>(c.refresh.bytes - before.refresh.bytes),
                                    static_cast<double>(c.refresh.messages - before.refresh.messages),
                                    static_cast<double>(c.refresh.calls - before.refresh.calls),
                                    c.refresh.seconds - before.refresh.seconds,
                                    static_cast<double>(c.migration.bytes + c.ghosts.bytes - before.migration.bytes -
                                                        before.ghosts.bytes),
                                    static_cast<double>(c.migration.messages + c.ghosts.messages -
                                                        before.migration.messages - before.ghosts.messages),
                                    c.migration.seconds + c.ghosts.seconds - before.migration.seconds - before.ghosts.seconds,
                                    c.collective.seconds - before.collective.seconds,
                                    static_cast<double>(c.rebuilds - before.rebuilds),
                                    c.integrate_seconds - before.integrate_seconds,
                                    c.frames_seconds - before.frames_seconds,
                                    c.build_seconds - before.build_seconds,
                                    c.force_seconds - before.force_seconds,
                                    static_cast<double>(sim.neighbours().size()),
                                    static_cast<double>(sim.ghost_contact_spheres()),
                                    static_cast<double>(sim.ghost_spheres_in_list()),
                                    c.pack_seconds - before.pack_seconds,
                                    c.migrate_seconds - before.migrate_seconds,
                                    static_cast<double>(sim.listed_ghosts())};
  std::vector<double> all(mine.size() * size);
  MPI_Gather(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.data(), static_cast<int>(mine.size()),
             MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (rank == 0) {
    nlohmann::json per_rank = nlohmann::json::array();
    const char* names[] = {"owned", "ghosts", "candidates", "refresh_bytes", "refresh_messages", "refresh_calls",
                           "refresh_seconds", "rebuild_bytes", "rebuild_messages", "rebuild_comm_seconds",
                           "collective_seconds", "rebuilds", "integrate_seconds", "frames_seconds", "build_seconds",
                           "force_seconds", "neighbours", "ghost_contact_spheres", "ghost_spheres_in_list",
                           "pack_seconds", "migrate_seconds", "listed_ghosts"};
    for (int r = 0; r < size; ++r) {
      nlohmann::json j;
      for (std::size_t k = 0; k < mine.size(); ++k) j[names[k]] = all[r * mine.size() + k];
      per_rank.push_back(j);
    }
    std::size_t spheres = 0;
    for (int s : start.bodies.shape) spheres += start.shapes[s].spheres.size();
    const nlohmann::json result = {{"scene", sc.name},
                                   {"ranks", size},
                                   {"grid", sim.decomposition().grid()},
                                   {"bodies", start.bodies.size()},
                                   {"spheres", spheres},
                                   {"box", {start.box.length.x(), start.box.length.y(), start.box.length.z()}},
                                   {"ghost_width", sim.ghost_width()},
                                   {"steps", steps},
                                   {"seconds", seconds},
                                   {"steps_per_second", steps / seconds},
                                   {"per_rank", per_rank}};
    std::ofstream(out) << result.dump(1) << "\n";
  }
  MPI_Finalize();
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Driver.

/// Forks and runs `args` (looked up on PATH) in `cwd`, with Open MPI's permission to run as root.
pid_t start_argv(std::vector<std::string> args, const std::string& cwd = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(127);
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int run_argv(std::vector<std::string> args, const std::string& cwd = "") {
  const pid_t pid = start_argv(std::move(args), cwd);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

/// Runs several commands at once (fork + exec each, then wait for all).
void run_argv_together(std::vector<std::vector<std::string>> commands) {
  std::vector<pid_t> pids;
  for (auto& args : commands) pids.push_back(start_argv(std::move(args)));
  for (pid_t pid : pids) waitpid(pid, nullptr, 0);
}

/// LAMMPS' loop rate on the scene's deck, as `superdem bench` runs it (skin 0.2, the decks').
double lammps_rate(const Scene& sc, std::int64_t steps, int ranks, const std::filesystem::path& work) {
  const std::string anchors = anchors_dir();
  const std::filesystem::path deck = std::filesystem::path(anchors) / sc.lammps_deck;
  const std::filesystem::path log = work / fmt::format("{}_np{}.log", sc.name, ranks);
  std::vector<std::string> args = {"mpirun", "--oversubscribe", "-np", std::to_string(ranks), "lmp", "-in",
                                   deck.string(), "-var", "data", (std::filesystem::path(anchors) / sc.lammps_data).string(),
                                   "-var", "rigid", sc.rigid ? "1" : "0", "-var", "nrun", std::to_string(steps),
                                   "-log", log.string(), "-screen", "none"};
  if (sc.lammps_deck.find("in.bench") != std::string::npos)
    args.insert(args.end(), {"-var", "skin", "0.2"});
  else
    args.insert(args.end(), {"-var", "erate", fmt::format("{}", sc.erate), "-var", "tag", (work / sc.name).string()});
  run_argv(args, deck.parent_path().string());
  std::ifstream in(log);
  std::string line;
  static const std::regex loop(R"(Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps)");
  double seconds = 0;
  std::smatch m;
  while (std::getline(in, line))
    if (std::regex_search(line, m, loop) && std::stoll(m[2]) == steps) seconds = std::stod(m[1]);
  return seconds > 0 ? steps / seconds : 0.0;
}

/// The machine's 1-minute load average (the timings mean little on a loaded machine).
double load_average() {
  std::ifstream in("/proc/loadavg");
  double load = 0;
  in >> load;
  return load;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

/// The performance model of docs/parallel.md for the flow cell, from measured inputs.
struct ModelInputs {
  std::string label;
  double seconds_per_body_step;  ///< one rank, dense packing of this clump
  double ghost_cost;             ///< cost of a ghost relative to an owned body (from 2 ranks)
  double large_bounding_radius;  ///< of the large species (1.4 x the small)
  double refresh_bytes_per_ghost;
  double rebuild_bytes_per_ghost;
  double rebuild_interval;       ///< steps between rebuilds
  std::array<double, 4> shares{}; ///< one-rank shares of integration, frames, pairs; duplication d
  double listed_fraction = 1.0;   ///< ghosts' contact spheres the list refers to
};

/// The busiest rank of one decomposition of the flow cell under the model.
struct Busiest {
  double seconds = 0, bytes = 0, neighbours = 0, ghost_fraction = 0;
};

Busiest busiest_rank(const ModelInputs& in, const std::array<int, 3>& grid, const Box& box, const std::vector<Vec3>& x,
                     double width, double latency, double bandwidth) {
  const int ranks = grid[0] * grid[1] * grid[2];
  Busiest worst;
  double total_ghosts = 0;
  for (int r = 0; r < ranks; ++r) {
    const Decomposition d(grid, r);
    int own = 0, ghosts = 0;
    std::vector<char> sender(ranks, 0);
    for (const Vec3& p : x) {
      const int owner = d.owner_of(box, p);
      if (owner == r) {
        ++own;
      } else if (d.distance_to(box, r, p) <= width) {
        ++ghosts;
        sender[owner] = 1;
      }
    }
    total_ghosts += ghosts;
    const double neighbours = std::count(sender.begin(), sender.end(), 1);
    const double compute = (own + in.ghost_cost * ghosts) * in.seconds_per_body_step;
    const double bytes = ghosts * (in.refresh_bytes_per_ghost + in.rebuild_bytes_per_ghost / in.rebuild_interval);
    // Per step: the refresh (one message per neighbour each way, concurrent), its bytes, the
    // rebuild vote (an allreduce, 2 log2 P latencies, at these rank counts: not every rank is a
    // neighbour) and the rebuilds' messages amortised (migration and ghosts with their sizes,
    // 2 each, and the listed-ghost flags, 1: 5 per neighbour).
    const double comm = neighbours * latency + bytes / bandwidth + 2.0 * std::log2(ranks) * latency +
                        5.0 * neighbours * latency / in.rebuild_interval;
    if (compute + comm > worst.seconds) {
      worst.seconds = compute + comm;
      worst.bytes = bytes;
      worst.neighbours = neighbours;
    }
  }
  worst.ghost_fraction = total_ghosts / static_cast<double>(x.size());
  return worst;
}

/// The least-ghost x-y(-z) grid ignoring the ghost width (for rank counts that do not fit it).
std::array<int, 3> unconstrained_grid(const Box& box, int ranks, double width) {
  std::array<int, 3> best = {ranks, 1, 1};
  double cost = 1e300;
  for (int pz : {1, 2})
    for (int px = 1; px <= ranks; ++px)
      if (ranks % (px * pz) == 0) {
        const std::array<int, 3> g = {px, ranks / (px * pz), pz};
        const double c = ghost_volume_fraction(g, box.length, box.periodic, width);
        if (c < cost) {
          cost = c;
          best = g;
        }
      }
  return best;
}

nlohmann::json model(const ModelInputs& in, double latency, double bandwidth) {
  // The flow cell: 90 x 70 x 10, walls in x, periodic y and z, 6250 bodies, uniform density.
  Box box;
  box.length = Vec3(90.0, 70.0, 10.0);
  box.periodic = {false, true, true};
  const std::vector<Wall> walls = {Wall{Vec3::UnitX(), Vec3::Zero(), Vec3::Zero()},
                                   Wall{-Vec3::UnitX(), Vec3(90.0, 0, 0), Vec3::Zero()}};
  const int n = 6250;
  const double width = ghost_width(0.02, in.large_bounding_radius);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x(n);
  for (Vec3& p : x) p = Vec3(90.0 * u(rng), 70.0 * u(rng), 10.0 * u(rng));
  const double t1 = n * in.seconds_per_body_step;
  auto grid_for = [&](int ranks, bool& feasible) {
    feasible = true;
    try {
      return choose_grid(box, walls, ranks, width);
    } catch (const Error&) {
      feasible = false;  // ghosts would come from beyond the adjacent ranks
      return unconstrained_grid(box, ranks, width);
    }
  };
  nlohmann::json rows = nlohmann::json::array();
  for (int ranks : {16, 64, 256, 1024}) {
    bool feasible = true;
    const std::array<int, 3> grid = grid_for(ranks, feasible);
    const Busiest b = busiest_rank(in, grid, box, x, width, latency, bandwidth);
    rows.push_back({{"ranks", ranks},
                    {"grid", grid},
                    {"nearest_neighbour_ghosts", feasible},
                    {"ghost_fraction", b.ghost_fraction},
                    {"seconds_per_step", b.seconds},
                    {"bytes_per_step_busiest_rank", b.bytes},
                    {"neighbours", b.neighbours},
                    {"efficiency", t1 / (ranks * b.seconds)}});
  }
  // The smallest power-of-two rank count whose efficiency is below 50%.
  int half = 0;
  for (int ranks = 2; ranks <= 4096 && !half; ranks *= 2) {
    bool feasible = true;
    const std::array<int, 3> grid = grid_for(ranks, feasible);
    const Busiest b = busiest_rank(in, grid, box, x, width, latency, bandwidth);
    if (t1 / (ranks * b.seconds) < 0.5) half = ranks;
  }
  return {{"label", in.label},
          {"inputs",
           {{"seconds_per_body_step", in.seconds_per_body_step},
            {"ghost_cost", in.ghost_cost},
            {"ghost_width", width},
            {"refresh_bytes_per_ghost", in.refresh_bytes_per_ghost},
            {"rebuild_bytes_per_ghost", in.rebuild_bytes_per_ghost},
            {"rebuild_interval", in.rebuild_interval},
            {"one_rank_shares_integrate_frames_pairs", {in.shares[0], in.shares[1], in.shares[2]}},
            {"duplicated_pairs_per_ghost", in.shares[3]},
            {"ghost_listed_sphere_fraction", in.listed_fraction},
            {"latency", latency},
            {"bandwidth", bandwidth}}},
          {"serial_seconds_per_step", t1},
          {"rows", rows},
          {"efficiency_below_half_at", half}};
}

void print_model(const nlohmann::json& m) {
  fmt::print("\n# model: flow cell 90 x 70 x 10, 6250 bodies, {}; one rank {:.4g} s/step\n", m["label"].get<std::string>(),
             m["serial_seconds_per_step"].get<double>());
  fmt::print("#   inputs: {}\n", m["inputs"].dump());
  fmt::print("{:>6} {:>10} {:>10} {:>14} {:>16} {:>6} {:>11}\n", "ranks", "grid", "ghosts/N", "s/step",
             "bytes/step/rank", "neigh.", "efficiency");
  for (const auto& r : m["rows"]) {
    const auto g = r["grid"];
    fmt::print("{:>6} {:>10} {:>10.3f} {:>14.4g} {:>16.4g} {:>6} {:>10.1f}%{}\n", r["ranks"].get<int>(),
               fmt::format("{}x{}x{}", g[0].get<int>(), g[1].get<int>(), g[2].get<int>()),
               r["ghost_fraction"].get<double>(), r["seconds_per_step"].get<double>(),
               r["bytes_per_step_busiest_rank"].get<double>(), r["neighbours"].get<double>(),
               100.0 * r["efficiency"].get<double>(),
               r["nearest_neighbour_ghosts"].get<bool>() ? "" : "  (sub-domains below the ghost width)");
  }
  fmt::print("#   efficiency below 50% from {} ranks (powers of two)\n", m["efficiency_below_half_at"].get<int>());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Strong scaling of the distributed engine, LAMMPS beside it, and the performance model"};
  std::vector<int> rank_counts = {1, 2};
  std::vector<std::string> only;
  int repeats = 3;
  double scale = 1.0, skin = 0.0, latency = 1.5e-6, bandwidth = 1e10;
  bool no_lammps = false, is_worker = false, pair_ceiling = false;
  std::string out, json_out, model_only;
  app.add_option("--ranks", rank_counts, "rank counts to time (each a fresh mpirun job)");
  app.add_option("--scene", only, "scenes (default: all)");
  app.add_option("--repeats", repeats, "jobs per rank count (median)")->check(CLI::Range(1, 99));
  app.add_option("--scale", scale, "multiply the scenes' step counts");
  app.add_option("--skin", skin, "superdem's Verlet skin for every scene (default: each scene's, the bench's)")
      ->check(CLI::Range(1e-4, 2.0));
  app.add_option("--latency", latency, "model: network latency per message, s (default an InfiniBand-class 1.5 us)");
  app.add_option("--bandwidth", bandwidth, "model: bandwidth per rank, bytes/s (default 10 GB/s)");
  app.add_flag("--no-lammps", no_lammps, "do not run LAMMPS");
  app.add_flag("--pair-ceiling", pair_ceiling,
               "also time two independent 1-rank jobs at once: the rate each keeps over the solo rate is "
               "what two cores of this machine give two processes, the ceiling of any 2-rank efficiency");
  app.add_flag("--worker", is_worker, "internal: time one scene under mpirun");
  app.add_option("--out", out, "internal: the worker's JSON");
  app.add_option("--json", json_out, "write every measurement and the model as JSON");
  app.add_option("--model-only", model_only, "recompute the model from a JSON written by --json");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (is_worker) return worker(only.at(0), scale, skin, out);

    nlohmann::json report = {{"runs", nlohmann::json::array()}};
    if (!model_only.empty()) {
      std::ifstream in(model_only);
      report = nlohmann::json::parse(in);
    } else {
      const std::string self = std::filesystem::canonical("/proc/self/exe").string();
      const std::filesystem::path work =
          std::filesystem::temp_directory_path() / fmt::format("superdem-mpi-scaling-{}", getpid());
      std::filesystem::create_directories(work);
      fmt::print("{:<14} {:>6} {:>8} {:>7} {:>11} {:>10} {:>9} {:>9} {:>11} {:>12} {:>12} {:>11} {:>11}\n", "scene",
                 "ranks", "grid", "steps", "steps/s", "efficiency", "work eff.", "ghosts/N", "cand. ratio",
                 "refresh B/st", "rebuild B/st", "comm share", "LAMMPS st/s");
      for (const Scene& sc : scenes) {
        if (!only.empty() && std::find(only.begin(), only.end(), sc.name) == only.end()) continue;
        double one_rank = 0, one_rank_candidates = 0, one_rank_compute = 0;
        for (int ranks : rank_counts) {
          std::vector<double> rates;
          nlohmann::json last;
          for (int r = 0; r < repeats; ++r) {
            const std::string file = (work / fmt::format("{}_{}_{}.json", sc.name, ranks, r)).string();
            run_argv({"mpirun", "--oversubscribe", "-np", std::to_string(ranks), self, "--worker", "--scene", sc.name,
                      "--scale", fmt::format("{}", scale), "--skin", fmt::format("{}", scene_skin(sc, skin)), "--out", file});
            std::ifstream in(file);
            if (!in) throw Error(file, "the worker wrote no result");
            last = nlohmann::json::parse(in);
            rates.push_back(last["steps_per_second"].get<double>());
          }
          last["steps_per_second_median"] = median(rates);
          last["steps_per_second_all"] = rates;
          double ghosts = 0, candidates = 0, refresh = 0, rebuild = 0, comm = 0, busiest_compute = 0;
          for (const auto& pr : last["per_rank"]) {
            ghosts += pr["ghosts"].get<double>();
            candidates += pr["candidates"].get<double>();
            refresh += pr["refresh_bytes"].get<double>();
            rebuild += pr["rebuild_bytes"].get<double>();
            comm += pr["refresh_seconds"].get<double>() + pr["rebuild_comm_seconds"].get<double>() +
                    pr["collective_seconds"].get<double>();
            busiest_compute = std::max(busiest_compute, pr["integrate_seconds"].get<double>() +
                                                            pr["frames_seconds"].get<double>() +
                                                            pr["build_seconds"].get<double>() +
                                                            pr["force_seconds"].get<double>());
          }
          const double steps = last["steps"].get<double>();
          const double rate = median(rates);
          if (ranks == 1) {
            one_rank = rate;
            one_rank_candidates = candidates;
            one_rank_compute = busiest_compute;
          }
          // The efficiency of the work alone (the busiest rank's compute phases against the
          // one-rank run's), what the wall clock would show without waiting for messages.
          const double work_efficiency = busiest_compute > 0 ? one_rank_compute / (ranks * busiest_compute) : 0.0;
          last["work_efficiency"] = work_efficiency;
          const double efficiency = one_rank > 0 ? rate / (ranks * one_rank) : 0.0;
          double lammps = 0;
          if (!no_lammps && !sc.lammps_deck.empty()) {
            std::vector<double> l;
            for (int r = 0; r < repeats; ++r) l.push_back(lammps_rate(sc, last["steps"].get<std::int64_t>(), ranks, work));
            lammps = median(l);
          }
          last["efficiency"] = efficiency;
          if (pair_ceiling && ranks == 1) {
            // Two copies of the one-rank job at once, no communication between them: whatever
            // they lose against the solo rate (shared caches, memory bandwidth, the host's
            // scheduling of two vCPUs, other tenants) a 2-rank run loses too.
            std::vector<double> kept;
            for (int r = 0; r < repeats; ++r) {
              std::vector<std::string> files;
              std::vector<std::vector<std::string>> commands;
              for (int copy = 0; copy < 2; ++copy) {
                files.push_back((work / fmt::format("{}_pair{}_{}.json", sc.name, copy, r)).string());
                // --bind-to none: Open MPI binds a 1-rank job to core 0, so two of them would
                // share one core (measured: 49% each).
                commands.push_back({"mpirun", "--oversubscribe", "--bind-to", "none", "-np", "1", self, "--worker", "--scene", sc.name,
                                    "--scale", fmt::format("{}", scale), "--skin", fmt::format("{}", scene_skin(sc, skin)), "--out", files.back()});
              }
              run_argv_together(commands);
              double sum = 0;
              for (const std::string& file : files) {
                std::ifstream in(file);
                if (!in) throw Error(file, "the worker wrote no result");
                sum += nlohmann::json::parse(in)["steps_per_second"].get<double>();
              }
              kept.push_back(sum / (2.0 * rate));
            }
            last["pair_ceiling"] = median(kept);
            last["pair_ceiling_all"] = kept;
            fmt::print("# {}: two independent 1-rank jobs at once keep {:.1f}% of the solo rate each (median of {})\n",
                       sc.name, 100.0 * median(kept), repeats);
          }
          last["load_average_after"] = load_average();
          last["lammps_steps_per_second"] = lammps;
          const auto g = last["grid"];
          fmt::print("{:<14} {:>6} {:>8} {:>7} {:>11.4g} {:>9.1f}% {:>8.1f}% {:>9.3f} {:>11.3f} {:>12.4g} {:>12.4g} {:>10.1f}% {:>11.4g}\n",
                     sc.name, ranks, fmt::format("{}x{}x{}", g[0].get<int>(), g[1].get<int>(), g[2].get<int>()),
                     last["steps"].get<std::int64_t>(), rate, 100 * efficiency, 100 * work_efficiency,
                     ghosts / last["bodies"].get<double>(),
                     one_rank_candidates > 0 ? candidates / one_rank_candidates : 0.0, refresh / steps / ranks,
                     rebuild / steps / ranks, 100.0 * comm / (ranks * last["seconds"].get<double>()), lammps);
          fmt::print("# load average {:.2f} on {} cores\n", load_average(), sysconf(_SC_NPROCESSORS_ONLN));
          std::fflush(stdout);
          report["runs"].push_back(last);
        }
      }
      std::filesystem::remove_all(work);
    }

    // The model's inputs, from the runs: one-rank cost per body of the dense s = 6 packings, the
    // relative cost of a ghost and the bytes per ghost from their 2-rank runs.
    auto find_run = [&](const std::string& scene, int ranks) -> const nlohmann::json* {
      for (const auto& r : report["runs"])
        if (r["scene"] == scene && r["ranks"] == ranks) return &r;
      return nullptr;
    };
    nlohmann::json models = nlohmann::json::array();
    for (const auto& [scene, label, radius] :
         {std::tuple{"s6-dense", "229-sphere s = 6 clumps (anchors)", 1.4 * 1.4434},
          std::tuple{"s6-dense-b60", "60-sphere s = 6 clumps (clumps/s6_f0.95.txt)", 1.4 * 1.4434}}) {
      const nlohmann::json* one = find_run(scene, 1);
      const nlohmann::json* two = find_run(scene, 2);
      if (!one || !two) continue;
      ModelInputs in;
      in.label = label;
      const double bodies = (*one)["bodies"].get<double>();
      // The cost of a *small* body; the large ones (1.4x) hold the same number of spheres, so the
      // per-body cost is taken as the same (the contacts per body are similar in a dense flow).
      in.seconds_per_body_step = 1.0 / ((*one)["steps_per_second_median"].get<double>() * bodies);
      // The cost of a ghost relative to an owned body, from counts and one-rank shares (not
      // from 2-rank timings, which a shared machine distorts): a ghost costs its sphere frames
      // and the duplicated pairs it brings, d per ghost in units of an owned body's pairs, with
      // d = (candidates summed over the 2 ranks / one-rank candidates - 1) / (ghosts / N).
      const auto& pr1 = (*one)["per_rank"][0];
      const double integrate = pr1["integrate_seconds"].get<double>(), frames = pr1["frames_seconds"].get<double>(),
                   pairs = pr1["build_seconds"].get<double>() + pr1["force_seconds"].get<double>();
      const double total = integrate + frames + pairs;
      double candidates = 0, refresh_bytes = 0, rebuild_bytes = 0, ghosts = 0, rebuilds = 0, ghost_spheres = 0,
             listed = 0;
      for (const auto& pr : (*two)["per_rank"]) {
        ghost_spheres += pr.value("ghost_contact_spheres", 1.0);
        listed += pr.value("ghost_spheres_in_list", 1.0);
        candidates += pr["candidates"].get<double>();
        refresh_bytes += pr["refresh_bytes"].get<double>();
        rebuild_bytes += pr["rebuild_bytes"].get<double>();
        ghosts += pr["ghosts"].get<double>();
        rebuilds = std::max(rebuilds, pr["rebuilds"].get<double>());
      }
      const double duplication = (candidates / pr1["candidates"].get<double>() - 1.0) / (ghosts / bodies);
      // Between rebuilds a ghost moves only its listed spheres (a fraction of its contact spheres).
      const double listed_fraction = listed / std::max(ghost_spheres, 1.0);
      in.ghost_cost = (listed_fraction * frames + duplication * pairs) / total;
      in.shares = {integrate / total, frames / total, pairs / total, duplication};
      in.listed_fraction = listed_fraction;
      const double steps = (*two)["steps"].get<double>();
      in.refresh_bytes_per_ghost = refresh_bytes / steps / std::max(ghosts, 1.0);
      // Rebuild traffic per ghost and rebuild; dense packings at rest rarely rebuild, the flow
      // does: take one rebuild every 20 steps, the bench's sheared dense scenes' rate.
      in.rebuild_interval = 20.0;
      in.rebuild_bytes_per_ghost = rebuilds > 0 ? rebuild_bytes / rebuilds / std::max(ghosts, 1.0) : 128.0 + 176.0 * 0.1;
      in.large_bounding_radius = radius;
      const nlohmann::json m = model(in, latency, bandwidth);
      print_model(m);
      models.push_back(m);
    }
    report["models"] = models;
    if (!json_out.empty()) std::ofstream(json_out) << report.dump(1) << "\n";
  } catch (const Error& e) {
    std::fprintf(stderr, "mpi_scaling: %s\n", e.what());
    return 2;
  }
  return 0;
}
