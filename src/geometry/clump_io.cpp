#include "geometry/clump_io.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/error.hpp"

namespace superdem {

namespace {

std::string g17(double x) {
  return fmt::format("{:.17g}", x == 0.0 ? 0.0 : x);
}

nlohmann::json report_json(const ClumpReport& r) {
  const UnionMoments& u = r.union_props;
  nlohmann::json outside = nlohmann::json::array();
  for (const Protrusion& p : r.outside)
    outside.push_back({{"index", p.index}, {"excess", p.excess}});
  return {
      {"s", r.s},
      {"a", r.a},
      {"n_spheres", r.n_spheres},
      {"cube_symmetric", r.symmetric},
      {"fill", r.fill},
      {"fill_error", r.fill_error},
      {"surface_error",
       {{"rms", r.surface_rms},
        {"max", r.surface_max},
        {"samples", r.surface_samples},
        {"definition",
         "distance from superball-surface samples to the union of the "
         "spheres, area-weighted"}}},
      {"exposed_spheres", r.exposed.size()},
      {"buried_spheres", r.n_buried},
      {"buried_rule",
       "every one of 2000 Fibonacci points on the sphere's surface lies deeper than "
       "1% of its radius inside another sphere of the clump"},
      {"radius_range", {r.r_min, r.r_max}},
      {"ideal",
       {{"mass", r.ideal_volume},
        {"centre_of_mass", {0.0, 0.0, 0.0}},
        {"principal_moments", {r.ideal_moment, r.ideal_moment, r.ideal_moment}}}},
      {"union",
       {{"volume", u.volume},
        {"volume_error", u.volume_error},
        {"centre_of_mass", {u.centroid.x(), u.centroid.y(), u.centroid.z()}},
        {"inertia",
         {{u.inertia(0, 0), u.inertia(0, 1), u.inertia(0, 2)},
          {u.inertia(1, 0), u.inertia(1, 1), u.inertia(1, 2)},
          {u.inertia(2, 0), u.inertia(2, 1), u.inertia(2, 2)}}}}},
      {"outside_spheres", outside},
  };
}

}  // namespace

std::string clump_text(const SphereList& spheres, const ClumpReport& r,
                       const std::string& command) {
  std::string out;
  out += fmt::format("# superdem clump of the superball |x|^s + |y|^s + |z|^s <= a^s\n");
  out += "# columns: x y z r (body frame, centre of mass at the origin, units of a)\n";
  if (!command.empty()) out += "# command = " + command + "\n";
  out += "# s = " + g17(r.s) + "\n";
  out += "# a = " + g17(r.a) + "\n";
  out += fmt::format("# n_spheres = {}\n", spheres.size());
  out += "# fill = " + g17(r.fill) + "   (union volume / V(s))\n";
  out += "# fill_error = " + fmt::format("{:.3g}", r.fill_error) + "\n";
  out += "# mass = " + g17(r.ideal_volume) + "   (V(s), ideal superball, density 1)\n";
  out += "# inertia = " + g17(r.ideal_moment) + " " + g17(r.ideal_moment) + " " +
         g17(r.ideal_moment) + "   (ideal principal moments, density 1)\n";
  out +=
      fmt::format("# surface_rms = {:.6g}\n# surface_max = {:.6g}\n", r.surface_rms, r.surface_max);
  out += fmt::format("# buried = {}   (spheres that can never touch another body)\n", r.n_buried);
  out += fmt::format("# cube_symmetric = {}\n", r.symmetric ? "true" : "false");
  for (const Sphere& sp : spheres) {
    out += g17(sp.centre.x()) + " " + g17(sp.centre.y()) + " " + g17(sp.centre.z()) + " " +
           g17(sp.radius) + "\n";
  }
  return out;
}

std::string clump_json(const SphereList& spheres, const ClumpReport& r,
                       const std::string& command) {
  nlohmann::json list = nlohmann::json::array();
  for (const Sphere& sp : spheres)
    list.push_back({sp.centre.x(), sp.centre.y(), sp.centre.z(), sp.radius});
  nlohmann::json j = {{"format", "superdem clump 1"},
                      {"command", command},
                      {"report", report_json(r)},
                      {"spheres", list},
                      {"sphere_columns", {"x", "y", "z", "r"}}};
  return j.dump(1) + "\n";
}

std::string clump_lammps(const SphereList& spheres, const ClumpReport& r,
                         const std::string& command) {
  // Per-sphere masses ∝ sphere volume, summing to V(s); the header's mass, com and inertia
  // (the ideal superball's) are what fix rigid/small uses for the body.
  double sphere_sum = 0.0;
  for (const Sphere& sp : spheres) sphere_sum += sp.radius * sp.radius * sp.radius;
  std::string out = "# superdem clump, s = " + g17(r.s) + ", a = " + g17(r.a) +
                    "; ideal-superball mass properties (density 1)" +
                    (command.empty() ? "" : "; " + command) + "\n\n";
  out += fmt::format("{} atoms\n", spheres.size());
  out += g17(r.ideal_volume) + " mass\n";
  out += "0 0 0 com\n";
  out += g17(r.ideal_moment) + " " + g17(r.ideal_moment) + " " + g17(r.ideal_moment) +
         " 0 0 0 inertia\n";
  out += "\nCoords\n\n";
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const Vec3& c = spheres[i].centre;
    out += fmt::format("{} ", i + 1) + g17(c.x()) + " " + g17(c.y()) + " " + g17(c.z()) + "\n";
  }
  out += "\nTypes\n\n";
  for (std::size_t i = 0; i < spheres.size(); ++i) out += fmt::format("{} 1\n", i + 1);
  out += "\nDiameters\n\n";
  for (std::size_t i = 0; i < spheres.size(); ++i)
    out += fmt::format("{} ", i + 1) + g17(2.0 * spheres[i].radius) + "\n";
  out += "\nMasses\n\n";
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const double r3 = spheres[i].radius * spheres[i].radius * spheres[i].radius;
    out += fmt::format("{} ", i + 1) + g17(r.ideal_volume * r3 / sphere_sum) + "\n";
  }
  return out;
}


void write_file(const std::string& file, const std::string& contents) {
  std::ofstream out(file, std::ios::binary);
  if (!out) throw Error(file, "cannot open for writing");
  out << contents;
  if (!out) throw Error(file, "write failed");
}

}  // namespace superdem
