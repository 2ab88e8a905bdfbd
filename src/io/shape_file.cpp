#include "io/shape_file.hpp"

#include <fstream>
#include <regex>
#include <sstream>

#include "io/error.hpp"

namespace superdem {

namespace {

std::optional<Vec3> three_numbers(const std::string& text) {
  std::istringstream in(text);
  double a, b, c;
  if (in >> a >> b >> c) return Vec3(a, b, c);
  return std::nullopt;
}

}  // namespace

ClumpFile read_clump_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw Error(file, "cannot open the clump file");
  ClumpFile clump;
  static const std::regex mass_line(R"(^#\s*mass\s*=\s*([-+0-9.eE]+))");
  static const std::regex lammps_mass(R"(body mass = sum m_i = ([-+0-9.eE]+))");
  static const std::regex inertia_line(R"(^#\s*inertia\s*=\s*(.*)$)");
  static const std::regex lammps_inertia(R"(Ixx Iyy Izz = ([-+0-9.eE]+) ([-+0-9.eE]+) ([-+0-9.eE]+))");
  static const std::regex s_line(R"(^#\s*s\s*=\s*([-+0-9.eE]+))");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    std::smatch m;
    if (line[first] == '#') {
      const auto eq = line.find('=');
      if (eq != std::string::npos) {
        auto trim = [](const std::string& x) {
          const auto b = x.find_first_not_of(" \t\r");
          return b == std::string::npos ? std::string() : x.substr(b, x.find_last_not_of(" \t\r") - b + 1);
        };
        const std::string key = trim(line.substr(first + 1, eq - first - 1));
        std::string value = trim(line.substr(eq + 1));
        const auto note = value.find("   (");
        if (note != std::string::npos) value = trim(value.substr(0, note));
        if (!key.empty() && key.find(' ') == std::string::npos) clump.metadata[key] = value;
      }
      if (std::regex_search(line, m, mass_line) || std::regex_search(line, m, lammps_mass)) {
        clump.mass = std::stod(m[1]);
      } else if (std::regex_search(line, m, lammps_inertia)) {
        clump.inertia = Vec3(std::stod(m[1]), std::stod(m[2]), std::stod(m[3]));
      } else if (std::regex_search(line, m, inertia_line)) {
        const std::string rest = m[1];
        if (auto v = three_numbers(rest)) {
          clump.inertia = *v;
        } else {
          std::istringstream one(rest);
          double x;
          if (one >> x) clump.inertia = Vec3::Constant(x);
        }
      } else if (std::regex_search(line, m, s_line)) {
        clump.superball_s = std::stod(m[1]);
      }
      continue;
    }
    std::istringstream fields(line);
    double x, y, z, r;
    std::string extra;
    if (!(fields >> x >> y >> z >> r) || (fields >> extra))
      throw Error(file + ":" + std::to_string(number), "expected four numbers `x y z r`, got \"" + line + "\"");
    if (!(r > 0.0)) throw Error(file + ":" + std::to_string(number), "the sphere radius must be positive");
    clump.spheres.push_back({Vec3(x, y, z), r});
  }
  if (clump.spheres.empty()) throw Error(file, "the clump file has no spheres");
  return clump;
}

}  // namespace superdem
