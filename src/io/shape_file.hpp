#pragma once
/// Plain-text clump files: `#` comment lines, then one sphere per line, `x y z r` in the body
/// frame (lengths in a). Header lines may state mass properties:
///  - superdem's builder: `# mass = M` and `# inertia = I` (or `# inertia = Ixx Iyy Izz`), `# s = S`;
///  - the LAMMPS anchor clumps: `... body mass = sum m_i = M` and `... Ixx Iyy Izz = A B C, ...`.
#include <map>
#include <optional>
#include <string>

#include "geometry/sphere.hpp"

namespace superdem {

struct ClumpFile {
  SphereList spheres;
  std::optional<double> mass;           ///< stated in the header
  std::optional<Vec3> inertia;          ///< principal moments stated in the header (diagonal tensor)
  std::optional<double> superball_s;    ///< stated in the header
  std::map<std::string, std::string> metadata;  ///< every `# key = value` line (a trailing `   (note)` dropped)
};

/// Reads a clump file (the one reader of the format: the engine, the builder's --check and the
/// tests use it); throws superdem::Error naming the file and line on any malformed line.
ClumpFile read_clump_file(const std::string& file);

}  // namespace superdem
