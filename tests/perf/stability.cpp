// Stability chart (issue 10): energy error against dt/t_c for each rotation scheme
// (RotationScheme: no_squish, richardson, explicit_euler), for
//  - a torque-free asymmetric clump (three touching spheres, principal moments all different),
//    spun mostly about its intermediate axis so that it flips (the hardest free rotor);
//  - the anchors' dense s = 3 packing (512 clumps of 69 spheres, 3,501 sphere contacts) made
//    frictionless and undamped (mu = 0, gamma_n = gamma_t = 0), so that kinetic + elastic
//    energy is a constant of the motion.
// dt/t_c runs from 1/200 up in steps of sqrt(2) until the scheme blows up (energy error above
// 1, a non-finite energy, or the engine refusing to go on). Writes stability.csv, stability.gp
// and runs gnuplot on it (PNG and SVG) in the output folder.
//
//   build-speed/stability [--out DIR] [--rotor-duration T] [--packing-duration T]
//
// t_c is the binary contact time of two of the scene's bodies, pi sqrt(m_eff / kn) (no damping):
// for the rotor, which touches nothing, it only puts both scenes on one axis; the rotor's spin
// is given as omega t_c.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <string>
#include <vector>

#include "io/process.hpp"
#include "contact/contact_law.hpp"
#include "dynamics/simulation.hpp"
#include "io/case_config.hpp"
#include "io/error.hpp"

using namespace superdem;

namespace {

const std::vector<std::pair<RotationScheme, std::string>> schemes = {
    {RotationScheme::no_squish, "no_squish"}, {RotationScheme::richardson, "richardson"},
    {RotationScheme::explicit_euler, "explicit_euler"}};

struct Point {
  std::string scene, scheme;
  double dt_over_tc = 0, dt = 0;
  std::int64_t steps = 0;
  double max_error = 0;    ///< max over samples of |E - E0| / E0
  double final_error = 0;  ///< (E(T) - E0) / E0: the drift
  bool blew_up = false;
  std::string note;
  double seconds = 0;
};

/// Three touching spheres (radii 1, 0.8, 0.5) at the corners of a right angle: an asymmetric
/// rigid body whose mass properties are exact (the spheres do not overlap).
Shape asymmetric_clump() {
  const SphereList spheres = {{Vec3(0, 0, 0), 1.0}, {Vec3(1.8, 0, 0), 0.8}, {Vec3(0, 1.5, 0), 0.5}};
  double mass = 0;
  Vec3 com = Vec3::Zero();
  for (const Sphere& s : spheres) {
    const double m = 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
    mass += m;
    com += m * s.centre;
  }
  com /= mass;
  Mat3 inertia = Mat3::Zero();
  for (const Sphere& s : spheres) {
    const double m = 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
    const Vec3 d = s.centre - com;
    inertia += (0.4 * m * s.radius * s.radius + m * d.squaredNorm()) * Mat3::Identity() - m * d * d.transpose();
  }
  return make_shape("asymmetric", spheres, mass, com, inertia, "stability rotor");
}

double undamped_contact_time(double m_eff, double kn = 2e5) { return M_PI * std::sqrt(m_eff / kn); }

Point run_rotor(RotationScheme scheme, const std::string& name, double ratio, double omega_tc, double duration_tc) {
  const Shape shape = asymmetric_clump();
  const double tc = undamped_contact_time(0.5 * shape.mass());
  const Vec3 I = shape.inertia();
  // Spin mostly about the intermediate axis, with a 10% perturbation about the others.
  const Vec3 body_omega = Vec3(0.1, 1.0, 0.1).normalized() * (omega_tc / tc);
  SystemState s;
  s.shapes = {shape};
  s.box.lo = Vec3::Constant(-50);
  s.box.length = Vec3::Constant(100);
  s.box.periodic = {false, false, false};
  const Quat q0 = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  s.bodies.add(1, 0, Vec3::Zero(), q0, Vec3::Zero(), q0 * body_omega.cwiseProduct(I));
  SimulationSettings settings;
  settings.dt = ratio * tc;
  settings.rotation = scheme;
  Point p;
  p.scene = "rotor", p.scheme = name, p.dt_over_tc = ratio, p.dt = settings.dt;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    Simulation sim(s, settings);
    const double e0 = kinetic_energy(sim.state().bodies, sim.state().shapes).total();
    const std::int64_t steps = std::llround(duration_tc / ratio);
    double e = e0;
    for (std::int64_t k = 0; k < steps; ++k) {
      sim.step();
      e = kinetic_energy(sim.state().bodies, sim.state().shapes).total();
      const double err = std::abs(e / e0 - 1);
      p.max_error = std::max(p.max_error, err);
      p.steps = k + 1;
      if (!std::isfinite(e) || err > 1.0) {
        p.blew_up = true;
        p.note = std::isfinite(e) ? "energy error above 1" : "non-finite energy";
        break;
      }
    }
    p.final_error = e / e0 - 1;
  } catch (const Error& err) {
    p.blew_up = true;
    p.note = err.what();
  }
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

CaseConfig packing_case() {
  const std::string anchors = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps";
  const nlohmann::json j = {
      {"shapes", {{{"name", "s3"}, {"file", anchors + "/clumps/superball_s3.txt"}, {"mass", "file"}}}},
      {"start", {{"file", anchors + "/states/bodies_s3.dense.txt"}, {"shape", "s3"}}},
      {"contact", {{"mu", 0.0}, {"gamma_n", 0.0}, {"gamma_t", 0.0}}},
      {"dt", 1e-4},
      {"steps", 1}};
  return read_case(j, ".");
}

Point run_packing(const CaseConfig& c, const SystemState& start, RotationScheme scheme, const std::string& name,
                  double ratio, double duration_tc) {
  const double tc = undamped_contact_time(0.5 * start.shapes[0].mass(), c.settings.contact.kn);
  SimulationSettings settings = c.settings;
  settings.dt = ratio * tc;
  settings.rotation = scheme;
  Point p;
  p.scene = "s3 dense packing", p.scheme = name, p.dt_over_tc = ratio, p.dt = settings.dt;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    Simulation sim(start, settings);
    auto energy = [&] {
      const Observation o = sim.observe();
      return o.kinetic.total() + o.elastic_energy;
    };
    const double e0 = energy();
    const std::int64_t steps = std::llround(duration_tc / ratio);
    const std::int64_t every = std::max<std::int64_t>(1, std::llround(0.1 / ratio));  // ten samples per t_c
    double e = e0;
    for (std::int64_t k = 1; k <= steps; ++k) {
      sim.step();
      p.steps = k;
      if (k % every != 0 && k != steps) continue;
      e = energy();
      const double err = std::abs(e / e0 - 1);
      p.max_error = std::max(p.max_error, err);
      if (!std::isfinite(e) || err > 1.0) {
        p.blew_up = true;
        p.note = std::isfinite(e) ? "energy error above 1" : "non-finite energy";
        break;
      }
    }
    p.final_error = e / e0 - 1;
  } catch (const Error& err) {
    p.blew_up = true;
    p.note = err.what();
  }
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}


void write_plot(const std::string& dir, double omega_tc, double rotor_duration, double packing_duration) {
  const Vec3 I = asymmetric_clump().inertia() / asymmetric_clump().inertia().minCoeff();
  std::ofstream gp(dir + "/stability.gp");
  gp << "# Made by tests/perf/stability.cpp: gnuplot stability.gp (in this folder)\n"
        "set datafile separator ','\n"
        "set logscale xy\n"
        "set format y '10^{%L}'\n"
        "set xlabel 'dt / t_c'\n"
        "set ylabel 'max |E(t) - E_0| / E_0'\n"
        "set grid\n"
        "set key top left\n"
        "set yrange [1e-12:30]\n"
        "set xrange [0.004:*]\n"
        "sel(scene, scheme, blown) = (strcol(1) eq scene && strcol(2) eq scheme && $8 == blown) ? $3 : 1/0\n"
        "cap(y) = y > 1 ? 3 : y\n"
        "do for [t in 'png svg'] {\n"
        "  if (t eq 'png') { set terminal pngcairo size 1400,560 font ',11'; set output 'stability.png' }\n"
        "  else { set terminal svg size 1400,560 font ',11'; set output 'stability.svg' }\n"
        "  set multiplot layout 1,2\n";
  const char* scenes[] = {"rotor", "s3 dense packing"};
  const std::string titles[] = {
      fmt::format("torque-free asymmetric clump (I = {:.2f} : {:.2f} : {:.2f}, |omega| t_c = {:.2g}, {:g} t_c)", I.x(),
                  I.y(), I.z(), omega_tc, rotor_duration),
      fmt::format("dense s = 3 packing, 512 x 69 spheres, mu = 0, no damping ({:g} t_c)", packing_duration)};
  for (int s = 0; s < 2; ++s) {
    gp << "  set title '" << titles[s] << "' noenhanced\n  plot ";
    const char* colours[] = {"#1b9e77", "#d95f02", "#7570b3"};
    for (std::size_t k = 0; k < schemes.size(); ++k) {
      const std::string& name = schemes[k].second;
      gp << fmt::format("'stability.csv' every ::1 using (sel('{0}','{1}',0)):5 with linespoints lw 2 pt 7 lc rgb '{2}' "
                        "title '{3}' noenhanced, 'stability.csv' every ::1 using (sel('{0}','{1}',1)):(cap($5)) with points pt 2 "
                        "ps 2.5 lw 2 lc rgb '{2}' notitle{4}",
                        scenes[s], name, colours[k], name, k + 1 < schemes.size() ? ", \\\n       " : "\n");
    }
  }
  gp << "  unset multiplot\n}\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = std::string(SUPERDEM_SOURCE_DIR) + "/figures/stability";
  double rotor_duration = 2000, packing_duration = 100, omega_tc = 0.05;
  for (int k = 1; k + 1 < argc; k += 2) {
    const std::string a = argv[k];
    if (a == "--out") out = argv[k + 1];
    else if (a == "--rotor-duration") rotor_duration = std::stod(argv[k + 1]);
    else if (a == "--packing-duration") packing_duration = std::stod(argv[k + 1]);
    else if (a == "--omega-tc") omega_tc = std::stod(argv[k + 1]);
    else {
      std::fprintf(stderr, "stability: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  std::filesystem::create_directories(out);
  std::vector<Point> points;
  auto report = [&](const Point& p) {
    std::printf("%-17s %-15s dt/t_c %8.4f  steps %7lld  max|dE/E| %10.3e  drift %+10.3e  %s %s (%.1f s)\n",
                p.scene.c_str(), p.scheme.c_str(), p.dt_over_tc, static_cast<long long>(p.steps), p.max_error,
                p.final_error, p.blew_up ? "BLEW UP:" : "", p.note.c_str(), p.seconds);
    std::fflush(stdout);
    points.push_back(p);
  };
  for (const auto& [scheme, name] : schemes) {
    for (int k = 0;; ++k) {
      const double ratio = std::pow(2.0, 0.5 * k) / 200.0;
      const Point p = run_rotor(scheme, name, ratio, omega_tc, rotor_duration);
      report(p);
      if (p.blew_up || ratio > 64) break;
    }
  }
  const CaseConfig c = packing_case();
  const SystemState start = initial_state(c);
  for (const auto& [scheme, name] : schemes) {
    for (int k = 0;; ++k) {
      const double ratio = std::pow(2.0, 0.5 * k) / 200.0;
      const Point p = run_packing(c, start, scheme, name, ratio, packing_duration);
      report(p);
      if (p.blew_up || ratio > 4) break;
    }
  }
  {
    std::ofstream csv(out + "/stability.csv");
    csv << "scene,scheme,dt_over_tc,dt,max_rel_energy_error,final_rel_energy_error,steps,blew_up,note\n";
    for (const Point& p : points) {
      std::string note = p.note;
      std::replace(note.begin(), note.end(), ',', ';');
      csv << fmt::format("{},{},{:.6g},{:.6g},{:.6e},{:.6e},{},{},{}\n", p.scene, p.scheme, p.dt_over_tc, p.dt,
                         p.max_error, p.final_error, p.steps, p.blew_up ? 1 : 0, note);
    }
  }
  write_plot(out, omega_tc, rotor_duration, packing_duration);
  const int rc = run_in_folder({"gnuplot", "stability.gp"}, out);
  if (rc != 0) std::fprintf(stderr, "stability: gnuplot failed (%d)\n", rc);
  std::printf("wrote %s/stability.{csv,gp,png,svg}\n", out.c_str());
  return rc == 0 ? 0 : 1;
}
