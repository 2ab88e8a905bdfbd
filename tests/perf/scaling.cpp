// Scaling chart (issue 10, "cost grows linearly"): body-steps/s against the number of bodies N
// (s = 6, dense) and against spheres per clump (the builder's ladder for s = 6 and s = 3).
//
// Each dense state is made, untimed, by compressing a random gas with the Simulation API:
// bodies placed at random (bounding spheres apart) at phi 0.08, then 6000 steps of
// Simulation::scale_box (affine, LAMMPS' remap x; ln L falls as 1 - exp(-5 k/6000), slowing down to
// the end) with a viscous drag (drag time 1, as the
// anchors' jamming deck in.jam6b) at dt = t_c/50, then 1000 steps at fixed box with the drag on,
// all under the runtime guard. The compression is frictionless and ends at one union packing
// fraction (the union of the spheres over the box: 0.571, phi = 0.60 for s6_f0.95, more for the
// rungs of lower fill): tries at mu 0.5 jammed near phi 0.5 and, squeezed on, overlapped past the
// guard's 10% (it stopped them, naming the pair); a pressure-targeted squeeze did not stay
// jammed once held. So these states are dense fluids at rest (z about 1), with fewer candidate
// pairs per body than a jammed packing: the chart also runs the anchors' jammed s = 6 packing
// (125 x 229 spheres, z = 3.6) tiled k x k x k. The timed runs continue with the drag off: mu 0.5,
// the default damping and lever arm, dt 1e-4 and skin 0.02 (the bench's), median of repeats
// (this thread's CPU time: the machine is shared), each from the same state. The biggest runs
// are kept short (steps = 4e6 / N, 200 to 5000).
//
//   build-speed/scaling [--out DIR] [--repeats R] [--ns 100,200,...] [--ladder-bodies N]
//                       [--tiles k,AxBxC,...] [--rung FILE:s]... [--no-ladder] [--append]
//
// --append keeps the rows of DIR/scaling.csv that this run does not measure again (same series
// and N), so that one point can be added without rerunning the chart; --ns '' runs no gas.
//
// Writes scaling.csv, scaling.gp and runs gnuplot (scaling.png, scaling.svg) in DIR.
#include <sys/wait.h>
#include <unistd.h>

#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/process.hpp"
#include "dynamics/guard.hpp"
#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "io/error.hpp"
#include "io/shape_file.hpp"
#include "version/version.hpp"

#include "thread_clock.hpp"

using namespace superdem;

namespace {

struct Rung {
  std::string file;
  double s;
};

struct Row {
  std::string series, clump;
  double s = 0;
  std::size_t spheres = 0, contact_spheres = 0, bodies = 0;
  std::int64_t steps = 0;
  double steps_per_second = 0, phi = 0, z = 0, compress_seconds = 0;
  std::size_t candidates = 0;
  std::int64_t builds = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Dense {
  SystemState state;
  SimulationSettings settings;
  double seconds = 0;
};

/// The clump's union fill (header `fill`, written by the builder); 1 when the file has none.
double clump_fill(const std::string& file) {
  const ClumpFile c = read_clump_file(file);
  const auto it = c.metadata.find("fill");
  return it == c.metadata.end() ? 1.0 : std::stod(it->second);
}

/// Compresses a random gas of n bodies to the union packing fraction `union_phi` (the spheres'
/// union volume over the box: as dense in matter for every rung of the ladder, whose fills
/// differ), frictionless, with drag, at the case's default dt (t_c/50), watched by the runtime
/// guard; then relaxes at fixed box with the drag on.
Dense compress(const Rung& rung, std::int64_t n, double union_phi, int compress_steps, int relax_steps) {
  const double phi_start = 0.08, phi_end = union_phi / clump_fill(rung.file);
  const nlohmann::json j = {{"shapes", {{{"name", "c"}, {"file", rung.file}, {"s", rung.s}, {"mass", "ideal"}}}},
                            {"bodies", {{{"shape", "c"}, {"count", n}}}},
                            {"box", {{"packing_fraction", phi_start}}},
                            {"contact", {{"mu", 0.5}}},
                            {"skin", 0.02},
                            {"steps", 1},
                            {"seed", 1},
                            {"initial", {{"speed", 0.1}}}};
  const CaseConfig c = read_case(j, ".");
  const auto t0 = std::chrono::steady_clock::now();
  SimulationSettings squeeze = c.settings;
  squeeze.drag_time = 1.0;
  squeeze.contact.mu = 0.0;
  squeeze.skin = 0.3;  // the shrinking box counts toward the rebuild test: a 0.02 skin rebuilt every few steps
  Simulation sim(initial_state(c), squeeze);
  RuntimeGuard guard(sim, {.interval = 100, .energy_may_grow = true});
  // ln L follows 1 - exp(-5 k / K): fast while dilute, 30 times slower than the mean at the end,
  // where a uniform rate left pairs 11% of a radius deep (the guard stopped it at N = 500).
  const double log_ratio = std::log(phi_start / phi_end) / 3.0;
  const auto progress = [&](int k) { return (1.0 - std::exp(-5.0 * k / compress_steps)) / (1.0 - std::exp(-5.0)); };
  for (int k = 0; k < compress_steps + relax_steps; ++k) {
    if (k < compress_steps) sim.scale_box(Vec3::Constant(std::exp(log_ratio * (progress(k + 1) - progress(k)))));
    sim.step();
    if (guard.due(sim.state().step))
      if (const auto v = guard.check(sim)) throw Error(rung.file, "compression failed: " + v->message);
  }
  Dense d;
  d.state = sim.snapshot();
  d.settings = c.settings;  // drag off, mu 0.5
  d.settings.dt = 1e-4;     // the bench's dt
  d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

/// The anchors' jammed s = 6 packing (125 clumps of 229 spheres, z = 3.6, P a/kn = 5e-5) tiled
/// k[0] x k[1] x k[2]: the contact network of a real packing at any N (its tiles move alike, so
/// the list rebuilds as often as in one tile).
Dense tiled_anchor(const std::array<int, 3>& k) {
  const std::string anchors = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps";
  const nlohmann::json j = {{"shapes", {{{"name", "s6"}, {"file", anchors + "/clumps/superball_s6.txt"}, {"mass", "file"}}}},
                            {"start", {{"file", anchors + "/states/bodies_s6.dense.txt"}, {"shape", "s6"}}},
                            {"contact", {{"mu", 0.5}}},
                            {"dt", 1e-4},
                            {"skin", 0.02},
                            {"steps", 1}};
  const CaseConfig c = read_case(j, ".");
  const SystemState one = initial_state(c);
  Dense d;
  d.settings = c.settings;
  d.state = one;
  d.state.bodies = Bodies();
  d.state.box.length = one.box.length.cwiseProduct(Vec3(k[0], k[1], k[2]));
  std::int64_t id = 1;
  for (int a = 0; a < k[0]; ++a)
    for (int b = 0; b < k[1]; ++b)
      for (int e = 0; e < k[2]; ++e)
        for (std::size_t i = 0; i < one.bodies.size(); ++i)
          d.state.bodies.add(id++, 0, one.bodies.position[i] + one.box.length.cwiseProduct(Vec3(a, b, e)),
                             one.bodies.orientation[i], one.bodies.velocity[i], one.bodies.angular_momentum[i]);
  return d;
}

Row measure(const std::string& series, const Rung& rung, std::int64_t n, int repeats, const Dense& d) {
  Row row;
  row.series = series;
  row.clump = std::filesystem::path(rung.file).stem().string();
  row.s = rung.s;
  row.bodies = n;
  row.spheres = d.state.shapes[0].spheres.size();
  row.contact_spheres = d.state.shapes[0].contact_spheres.size();
  row.compress_seconds = d.seconds;
  row.steps = std::clamp<std::int64_t>(std::llround(4e6 / static_cast<double>(n)), 200, 5000);
  double volume = 0;
  for (int s : d.state.bodies.shape) volume += d.state.shapes[s].mass();
  row.phi = volume / d.state.box.volume();
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    Simulation sim(d.state, d.settings);
    if (r == 0) {
      const Observation o = sim.observe();
      row.z = 2.0 * o.body_contacts / static_cast<double>(n);
    }
    const std::int64_t builds0 = sim.list_builds();
    const double t0 = cpu_seconds();
    sim.run(row.steps);
    rates.push_back(row.steps / (cpu_seconds() - t0));
    row.candidates = sim.candidate_pairs();
    row.builds = sim.list_builds() - builds0;
  }
  row.steps_per_second = median(rates);
  std::printf("%-6s %-14s s %-4g spheres %4zu (%4zu exposed) N %6zu phi %.3f z %.2f steps %5lld: %9.4g steps/s %10.4g body-steps/s "
              "%10.4g sphere-steps/s  candidates %zu builds %lld (compress %.0f s)\n",
              series.c_str(), row.clump.c_str(), row.s, row.spheres, row.contact_spheres, row.bodies, row.phi, row.z,
              static_cast<long long>(row.steps), row.steps_per_second, row.steps_per_second * n,
              row.steps_per_second * n * row.spheres, row.candidates, static_cast<long long>(row.builds), d.seconds);
  std::fflush(stdout);
  return row;
}


/// A scaling.csv row's series and body count (its first and sixth fields).
std::pair<std::string, long long> series_and_bodies(const std::string& line) {
  std::stringstream in(line);
  std::string series, clump, s, spheres, exposed, bodies;
  std::getline(in, series, ',');
  std::getline(in, clump, ',');
  std::getline(in, s, ',');
  std::getline(in, spheres, ',');
  std::getline(in, exposed, ',');
  std::getline(in, bodies, ',');
  return std::make_pair(series, bodies.empty() ? 0LL : std::stoll(bodies));
}

/// The ladder's body count as the CSV's ladder rows give it ("varied" if they differ; an
/// --append run without the ladder keeps the rows of an earlier one).
std::string ladder_bodies_in(const std::string& csv) {
  std::set<long long> counts;
  std::stringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("ladder,", 0) == 0) counts.insert(series_and_bodies(line).second);  // (not the header)
  }
  return counts.size() == 1 ? std::to_string(*counts.begin()) + " bodies" : counts.empty() ? "no rows" : "bodies varied";
}

void write_plot(const std::string& dir, const std::string& n_clump, const std::string& ladder_bodies) {
  std::ofstream gp(dir + "/scaling.gp");
  gp << "# Made by tests/perf/scaling.cpp: gnuplot scaling.gp (in this folder)\n"
        "set datafile separator ','\n"
        "set logscale xy\n"
        "set logscale y2\n"
        "set ytics nomirror\n"
        "set y2tics\n"
        "set y2label 'sphere-steps/s (dashed)'\n"
        "set grid\n"
        "set key below Left reverse maxrows 2\n"
        "set bmargin 9\n"
        "sel(series, s) = (strcol(1) eq series && $3 == s) ? 1 : 0\n"
        "do for [t in 'png svg'] {\n"
        "  if (t eq 'png') { set terminal pngcairo size 1400,620 font ',11'; set output 'scaling.png' }\n"
        "  else { set terminal svg size 1400,620 font ',11'; set output 'scaling.svg' }\n"
        "  set multiplot layout 1,2\n";
  gp << "  set title 'against N (s = 6, dense, mu 0.5, 1 core)'\n";
  gp << "  set xlabel 'bodies N'\n  set ylabel 'body-steps/s (solid)'\n  set xrange [70:30000]\n  set yrange [*:*]\n"
        "  plot 'scaling.csv' every ::1 using ($6):(sel('N',6) ? $9 : 1/0) with linespoints lw 2 pt 7 lc rgb '#1b9e77' "
        "title 'body-steps/s, compressed gas (" + n_clump + ", 60 spheres)' noenhanced, \\\n"
        "       'scaling.csv' every ::1 using ($6):(sel('N-anchor',6) ? $9 : 1/0) with linespoints lw 2 pt 9 lc rgb "
        "'#e7298a' title 'body-steps/s, anchors jammed packing tiled (229 spheres)', \\\n"
        "       'scaling.csv' every ::1 using ($6):(sel('N-anchor',6) ? $10 : 1/0) with linespoints lw 2 pt 8 dt 2 lc rgb "
        "'#e7298a' title 'sphere-steps/s, anchors tiled' axes x1y2, \\\n"
        "       'scaling.csv' every ::1 using ($6):(sel('N',6) ? $10 : 1/0) with linespoints lw 2 pt 5 dt 2 lc rgb "
        "'#7570b3' title 'sphere-steps/s, compressed gas' axes x1y2\n";
  gp << fmt::format("  set title 'against spheres per clump ({}, dense, mu 0.5, 1 core)' noenhanced\n",
                    ladder_bodies);
  gp << "  set xlabel 'spheres per clump'\n  set xrange [0.8:300]\n"
        "  plot 'scaling.csv' every ::1 using ($4):(sel('ladder',6) ? $9 : 1/0) with linespoints lw 2 pt 7 lc rgb "
        "'#1b9e77' title 's = 6 body-steps/s', \\\n"
        "       'scaling.csv' every ::1 using ($4):(sel('ladder',3) ? $9 : 1/0) with linespoints lw 2 pt 7 lc rgb "
        "'#d95f02' title 's = 3 body-steps/s', \\\n"
        "       'scaling.csv' every ::1 using ($4):(sel('ladder',6) ? $10 : 1/0) with linespoints lw 2 pt 5 dt 2 lc "
        "rgb '#1b9e77' title 's = 6 sphere-steps/s' axes x1y2, \\\n"
        "       'scaling.csv' every ::1 using ($4):(sel('ladder',3) ? $10 : 1/0) with linespoints lw 2 pt 5 dt 2 lc "
        "rgb '#d95f02' title 's = 3 sphere-steps/s' axes x1y2\n"
        "  unset multiplot\n}\n";
}

std::vector<std::int64_t> parse_list(const std::string& text) {
  std::vector<std::int64_t> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::stoll(item));
  return out;
}

/// "k" (k x k x k) or "AxBxC", comma-separated.
std::vector<std::array<int, 3>> parse_tiles(const std::string& text) {
  std::vector<std::array<int, 3>> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    int a = 0, b = 0, c = 0;
    if (std::sscanf(item.c_str(), "%dx%dx%d", &a, &b, &c) == 3) out.push_back({a, b, c});
    else if (std::sscanf(item.c_str(), "%d", &a) == 1) out.push_back({a, a, a});
    if (out.empty() || out.back()[0] < 1 || out.back()[1] < 1 || out.back()[2] < 1)
      throw Error("--tiles", "expected k or AxBxC (positive), got " + item);
  }
  return out;
}

/// The rows of an earlier scaling.csv in DIR that this run does not measure again (same series
/// and N; every ladder row when the ladder runs), merged with this run's: --append.
std::string merged_csv(const std::string& path, const std::string& header, const std::vector<std::string>& fresh,
                       bool ladder_runs) {
  std::vector<std::pair<std::string, std::string>> lines;  // (series, line)
  const auto key = series_and_bodies;
  std::ifstream old(path);
  std::string line;
  std::getline(old, line);  // the header
  while (std::getline(old, line)) {
    const auto k = key(line);
    const bool replaced = (ladder_runs && k.first == "ladder") ||
                          std::any_of(fresh.begin(), fresh.end(), [&](const std::string& f) {
                            return k.first != "ladder" && key(f) == k;
                          });
    if (!replaced) lines.push_back({k.first, line});
  }
  for (const std::string& f : fresh) lines.push_back({key(f).first, f});
  // Series in their order of first appearance; N and N-anchor rows by N, the ladder as listed.
  std::vector<std::string> order;
  for (const auto& l : lines)
    if (std::find(order.begin(), order.end(), l.first) == order.end()) order.push_back(l.first);
  std::stable_sort(lines.begin(), lines.end(), [&](const auto& a, const auto& b) {
    const auto ia = std::find(order.begin(), order.end(), a.first) - order.begin();
    const auto ib = std::find(order.begin(), order.end(), b.first) - order.begin();
    if (ia != ib) return ia < ib;
    return a.first != "ladder" && key(a.second).second < key(b.second).second;
  });
  std::string text = header;
  for (const auto& l : lines) text += l.second + "\n";
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string src = SUPERDEM_SOURCE_DIR;
  std::string out = src + "/figures/speed";
  int repeats = 3, compress_steps = 6000, relax_steps = 1000;
  std::int64_t ladder_bodies = 1000;
  std::vector<std::int64_t> ns = {100, 200, 500, 1000, 2000, 5000, 10000, 20000};
  const Rung n_rung = {src + "/clumps/s6_f0.95.txt", 6};
  // Union packing fraction of every compressed state: phi = 0.60 for s6_f0.95 (fill 0.952).
  const double union_phi = 0.6 * clump_fill(n_rung.file);
  std::vector<std::array<int, 3>> tiles = {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {4, 4, 4}, {5, 5, 5}, {4, 5, 8}};
  bool append = false, no_ladder = false;
  std::vector<Rung> ladder;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= argc) throw Error(a, "needs a value");
      return argv[++k];
    };
    if (a == "--out") out = value();
    else if (a == "--repeats") repeats = std::stoi(value());
    else if (a == "--ns") ns = parse_list(value());
    else if (a == "--ladder-bodies") ladder_bodies = std::stoll(value());
    else if (a == "--tiles") tiles = parse_tiles(value());
    else if (a == "--append") append = true;
    else if (a == "--no-ladder") no_ladder = true;
    else if (a == "--compress-steps") compress_steps = std::stoi(value());
    else if (a == "--relax-steps") relax_steps = std::stoi(value());
    else if (a == "--rung") {
      const std::string v = value();
      const std::size_t colon = v.rfind(':');
      if (colon == std::string::npos) throw Error("--rung", "expected FILE:s, got " + v);
      ladder.push_back({v.substr(0, colon), std::stod(v.substr(colon + 1))});
    } else {
      std::fprintf(stderr, "scaling: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (ladder.empty() && !no_ladder)
    ladder = {{src + "/clumps/s6_f0.95.txt", 6}, {src + "/clumps/s6_f0.9633.txt", 6}, {src + "/clumps/s3_f0.95.txt", 3},
              {src + "/clumps/s3_f0.976.txt", 3}};
  std::filesystem::create_directories(out);
  std::printf("# superdem %s scaling: dense states from a random gas compressed to union fraction %.4f, and the "
              "anchors' jammed s6 packing tiled; medians of %d (CPU time)\n",
              code_version(), union_phi, repeats);
  std::vector<Row> rows;
  for (std::int64_t n : ns) {
    const Dense d = compress(n_rung, n, union_phi, compress_steps, relax_steps);
    rows.push_back(measure("N", n_rung, n, repeats, d));
  }
  for (const std::array<int, 3>& k : tiles) {
    const Dense d = tiled_anchor(k);
    rows.push_back(measure("N-anchor", {"superball_s6", 6}, static_cast<std::int64_t>(d.state.bodies.size()), repeats, d));
  }
  std::sort(ladder.begin(), ladder.end(), [](const Rung& a, const Rung& b) { return a.s > b.s; });
  for (const Rung& rung : ladder) {
    const Dense d = compress(rung, ladder_bodies, union_phi, compress_steps, relax_steps);
    rows.push_back(measure("ladder", rung, ladder_bodies, repeats, d));
  }
  {
    const std::string header =
        "series,clump,s,spheres_per_body,exposed_spheres,bodies,steps,steps_per_second,body_steps_per_second,"
        "sphere_steps_per_second,phi,z,candidate_pairs,list_builds,compress_seconds\n";
    std::vector<std::string> fresh;
    for (const Row& r : rows)
      fresh.push_back(fmt::format("{},{},{:g},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.4f},{:.3f},{},{},{:.1f}", r.series,
                                  r.clump, r.s, r.spheres, r.contact_spheres, r.bodies, r.steps, r.steps_per_second,
                                  r.steps_per_second * r.bodies, r.steps_per_second * r.bodies * r.spheres, r.phi, r.z,
                                  r.candidates, r.builds, r.compress_seconds));
    const std::string path = out + "/scaling.csv";
    std::string text = header;
    if (append) text = merged_csv(path, header, fresh, !ladder.empty());
    else
      for (const std::string& f : fresh) text += f + "\n";
    std::ofstream(path) << text;
    write_plot(out, std::filesystem::path(n_rung.file).stem().string(), ladder_bodies_in(text));
  }
  const int rc = run_in_folder({"gnuplot", "scaling.gp"}, out);
  if (rc != 0) std::fprintf(stderr, "scaling: gnuplot failed (%d)\n", rc);
  std::printf("wrote %s/scaling.{csv,gp,png,svg}\n", out.c_str());
  return rc == 0 ? 0 : 1;
}
