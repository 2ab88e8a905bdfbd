// Time-step chart (issue 10, figures/timestep/): the restitution coefficient e of binary
// collisions against dt/t_c, beside the energy drift of the undamped packing (the stability
// chart's data, ../stability/stability.csv) and the cost of a unit of simulated time.
//
//   build/timestep [--out DIR]      (about 10 s)
//
// Collisions, each at dt/t_c = 1/200 ... 1/3.125 in steps of 2:
//  - two unit spheres head on (analytic e = 0.8432, PHYSICS.md section 3);
//  - a unit sphere on a flat wall (analytic 0.7854);
//  - two s = 6 clumps (clumps/s6_f0.95.txt, 60 spheres), face on, four sphere contacts at once:
//    no closed form, so its reference is the smallest dt's value;
//  - the same clumps edge on (one clump turned 45 degrees about z): a single sphere contact.
// t_c is each pair's own binary contact time (contact_law.hpp), so dt/t_c is the resolution of
// that contact. e is the outgoing over the incoming normal relative speed, read once the pair
// has separated. Writes timestep.csv, timestep.gp and runs gnuplot (PNG, SVG) in DIR.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "contact/contact_law.hpp"
#include "dynamics/simulation.hpp"
#include "geometry/superball.hpp"
#include "io/error.hpp"
#include "io/process.hpp"
#include "io/shape_file.hpp"

using namespace superdem;

namespace {

struct Row {
  std::string scene;
  double dt_over_tc = 0, e = 0, reference = 0;
  std::int64_t steps = 0;
};

SystemState open_box(std::vector<Shape> shapes) {
  SystemState s;
  s.shapes = std::move(shapes);
  s.box.lo = Vec3::Constant(-50.0);
  s.box.length = Vec3::Constant(100.0);
  s.box.periodic = {false, false, false};
  return s;
}

/// Steps until the bodies touched and came apart again; the outgoing normal speed and the steps.
std::pair<double, std::int64_t> collide(Simulation& sim, auto&& normal_speed) {
  bool touched = false;
  for (std::int64_t k = 0; k < 10'000'000; ++k) {
    sim.step();
    const Observation o = sim.observe();
    const bool touching = o.sphere_contacts + o.wall_contacts > 0;
    touched = touched || touching;
    if (touched && !touching) return {normal_speed(), k + 1};
  }
  throw Error("timestep", "the pair did not separate");
}

Shape clump(const std::string& file) {
  const ClumpFile c = read_clump_file(file);
  const double moment = superball_principal_moment(6.0);
  return make_shape("s6", c.spheres, superball_volume(6.0), Vec3::Zero(), Mat3(Vec3::Constant(moment).asDiagonal()),
                    file);
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = "figures/timestep";
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--out" && k + 1 < argc) out = argv[++k];
    else {
      std::fprintf(stderr, "usage: timestep [--out DIR]\n");
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  const ContactParameters p;
  const Shape ball = make_sphere_shape("ball", 1.0);
  const Shape cube = clump(std::string(SUPERDEM_SOURCE_DIR) + "/clumps/s6_f0.95.txt");
  const double speed = 0.5;
  std::vector<Row> rows;
  const auto start = std::chrono::steady_clock::now();
  auto sweep = [&](const std::string& scene, double m_eff, double analytic, auto&& setup, auto&& normal_speed) {
    const double tc = contact_time(p, m_eff);
    std::vector<Row> mine;
    for (double ratio = 1.0 / 200.0; ratio < 0.33; ratio *= 2.0) {
      SystemState s = setup();
      SimulationSettings settings;
      settings.contact = p;
      settings.dt = ratio * tc;
      Simulation sim(s, settings);
      const auto [v_out, steps] = collide(sim, [&] { return normal_speed(sim.state().bodies); });
      mine.push_back({scene, ratio, v_out / speed, analytic, steps});
    }
    if (!(analytic > 0.0))
      for (Row& r : mine) r.reference = mine.front().e;  // the smallest dt's value
    rows.insert(rows.end(), mine.begin(), mine.end());
  };
  sweep("sphere pair", ball.mass() / 2, restitution_coefficient(p, ball.mass() / 2), [&] {
    SystemState s = open_box({ball});
    s.bodies.add(1, 0, Vec3(-1.01, 0, 0), Quat::Identity(), Vec3(0.5 * speed, 0, 0), Vec3::Zero());
    s.bodies.add(2, 0, Vec3(1.01, 0, 0), Quat::Identity(), Vec3(-0.5 * speed, 0, 0), Vec3::Zero());
    return s;
  }, [](const Bodies& b) { return b.velocity[1].x() - b.velocity[0].x(); });
  sweep("sphere on wall", ball.mass(), restitution_coefficient(p, ball.mass()), [&] {
    SystemState s = open_box({ball});
    s.walls.push_back({Vec3::UnitX(), Vec3(-2, 0, 0), Vec3::Zero()});
    s.bodies.add(1, 0, Vec3(-0.99, 0, 0), Quat::Identity(), Vec3(-speed, 0, 0), Vec3::Zero());
    return s;
  }, [](const Bodies& b) { return b.velocity[0].x(); });
  // Face on: the clumps' x faces parallel, 0.02 a apart.
  double face = 0.0;  // the clump's reach along +x
  for (const Sphere& sp : cube.spheres) face = std::max(face, sp.centre.x() + sp.radius);
  sweep("s6 face on", cube.mass() / 2, 0.0, [&] {
    SystemState s = open_box({cube});
    s.bodies.add(1, 0, Vec3(-face - 0.01, 0, 0), Quat::Identity(), Vec3(0.5 * speed, 0, 0), Vec3::Zero());
    s.bodies.add(2, 0, Vec3(face + 0.01, 0, 0), Quat::Identity(), Vec3(-0.5 * speed, 0, 0), Vec3::Zero());
    return s;
  }, [](const Bodies& b) { return b.velocity[1].x() - b.velocity[0].x(); });
  // Edge on: the right clump turned 45 degrees about z, so its vertical edge meets the face.
  const Quat turned(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()));
  double edge = 0.0;
  for (const Sphere& sp : cube.spheres) edge = std::max(edge, -(turned * sp.centre).x() + sp.radius);
  sweep("s6 edge on", cube.mass() / 2, 0.0, [&] {
    SystemState s = open_box({cube});
    s.bodies.add(1, 0, Vec3(-face - 0.01, 0, 0), Quat::Identity(), Vec3(0.5 * speed, 0, 0), Vec3::Zero());
    s.bodies.add(2, 0, Vec3(edge + 0.01, 0, 0), turned, Vec3(-0.5 * speed, 0, 0), Vec3::Zero());
    return s;
  }, [](const Bodies& b) { return b.velocity[1].x() - b.velocity[0].x(); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::string csv = "scene,dt_over_tc,steps_per_tc,e,e_reference,relative_error,steps\n";
  for (const Row& r : rows)
    csv += fmt::format("{},{},{},{:.8f},{:.8f},{:.3e},{}\n", r.scene, r.dt_over_tc, 1.0 / r.dt_over_tc, r.e, r.reference,
                       std::abs(r.e / r.reference - 1.0), r.steps);
  std::ofstream(out + "/timestep.csv") << csv;
  for (const Row& r : rows)
    std::printf("%-22s dt/t_c = %-8.5g e = %.6f  reference %.6f  rel. error %.2e  (%lld steps)\n", r.scene.c_str(),
                r.dt_over_tc, r.e, r.reference, std::abs(r.e / r.reference - 1.0), static_cast<long long>(r.steps));
  std::printf("collisions: %.1f s\n", seconds);

  const std::string gp = R"(# Time-step chart (issue 10): made by tests/perf/timestep.cpp; rerun here with `gnuplot timestep.gp`.
# (a) restitution error of binary collisions (this folder's timestep.csv); (b) the undamped
# frictionless s = 3 packing's largest energy error over 100 t_c (../stability/stability.csv,
# rotation no_squish), each against dt/t_c.
set datafile separator ','
set logscale xy
set xrange [0.003:0.5]
set format y '10^{%T}'
set key top left samplen 1.5 spacing 1.1
do for [t in 'png svg'] {
  if (t eq 'png') {
    set terminal pngcairo enhanced size 1020,1300 font 'DejaVu Sans,24' linewidth 3
    set output 'timestep.png'
  } else {
    set terminal svg enhanced size 340,433 font 'DejaVu Sans,8' linewidth 1
    set output 'timestep.svg'
  }
  set multiplot layout 2,1 margins 0.17,0.97,0.09,0.98 spacing 0,0.08
  set ylabel '|e / e_{ref} - 1|'
  unset xlabel
  set label 1 '(a) restitution' at graph 0.55, graph 0.1
  plot 'timestep.csv' skip 1 using (strcol(1) eq 'sphere pair' ? $2 : 1/0):6 with linespoints pt 7 lc rgb '#000000' title 'spheres (analytic e)', \
       '' skip 1 using (strcol(1) eq 'sphere on wall' ? $2 : 1/0):6 with linespoints pt 5 lc rgb '#666666' title 'sphere on wall (analytic)', \
       '' skip 1 using (strcol(1) eq 's6 face on' ? $2 : 1/0):6 with linespoints pt 13 lc rgb '#1b9e77' title 's = 6 face on (vs t_c/200)', \
       '' skip 1 using (strcol(1) eq 's6 edge on' ? $2 : 1/0):6 with linespoints pt 12 lc rgb '#1b9e77' dt 2 title 's = 6 edge on (vs t_c/200)'
  set xlabel 'dt / t_c   (the cost of a unit of time is ∝ t_c / dt)'
  set ylabel 'max |E - E_0| / E_0'
  set label 1 '(b) undamped packing, 100 t_c' at graph 0.35, graph 0.1
  plot '../stability/stability.csv' skip 1 using (strcol(1) eq 's3 dense packing' && strcol(2) eq 'no_squish' ? $3 : 1/0):5 with linespoints pt 9 lc rgb '#7570b3' title 's = 3 packing (no\_squish)'
  unset multiplot
}
)";
  std::ofstream(out + "/timestep.gp") << gp;
  return run_in_folder({"gnuplot", "timestep.gp"}, out) == 0 ? 0 : 1;
}
