#include "io/body_states.hpp"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "io/error.hpp"

namespace superdem {

BodyStatesFile read_body_states(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw Error(file, "cannot open the body states file");
  BodyStatesFile out;
  static const std::regex box_line(R"(box xlo xhi ylo yhi zlo zhi = (\S+) (\S+) (\S+) (\S+) (\S+) (\S+))");
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    if (line[first] == '#') {
      std::smatch m;
      if (std::regex_search(line, m, box_line)) {
        out.box = {{std::stod(m[1]), std::stod(m[3]), std::stod(m[5])}, {std::stod(m[2]), std::stod(m[4]), std::stod(m[6])}};
      }
      continue;
    }
    std::istringstream f(line);
    BodyStateRecord r;
    double qw, qx, qy, qz;
    std::string extra;
    if (!(f >> r.id >> r.position.x() >> r.position.y() >> r.position.z() >> qw >> qx >> qy >> qz >>
          r.velocity.x() >> r.velocity.y() >> r.velocity.z() >> r.angular_velocity.x() >> r.angular_velocity.y() >>
          r.angular_velocity.z()) ||
        (f >> extra))
      throw Error(file + ":" + std::to_string(number), "expected 14 numbers `id x y z qw qx qy qz vx vy vz wx wy wz`");
    r.orientation = Quat(qw, qx, qy, qz);
    const double norm = r.orientation.norm();
    if (std::abs(norm - 1.0) > 1e-6)
      throw Error(file + ":" + std::to_string(number), "the quaternion is not of unit length");
    r.orientation.normalize();
    out.bodies.push_back(r);
  }
  if (out.bodies.empty()) throw Error(file, "no bodies in the file");
  return out;
}

}  // namespace superdem
