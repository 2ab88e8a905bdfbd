#pragma once
/// Clump files. Guarantees: the text format is `#` comment lines, then one sphere per line
/// `x y z r` printed with 17 significant digits (round-trips exactly); metadata sits in
/// `# key = value` comment lines (s, a, fill, n_spheres, mass = V(s), inertia = the ideal
/// principal moments), so the engine's loader reads mass and inertia from the ideal shape.
/// JSON carries the spheres and the full report; the LAMMPS molecule file (Coords, Types,
/// Diameters, Masses, with the ideal mass, centre of mass and inertia in its header) lets the
/// same body run in LAMMPS (fix rigid/small). Writers are deterministic: same input, same bytes.
#include <map>
#include <string>

#include "geometry/clump_report.hpp"
#include "geometry/sphere.hpp"

namespace superdem {

struct ClumpText {
  SphereList spheres;
  std::map<std::string, std::string> metadata;  ///< from `# key = value` lines
};

/// `command` (how the clump was made) is written as a `# command = ...` line when not empty.
std::string clump_text(const SphereList& spheres, const ClumpReport& report,
                       const std::string& command);
std::string clump_json(const SphereList& spheres, const ClumpReport& report,
                       const std::string& command);
std::string clump_lammps(const SphereList& spheres, const ClumpReport& report,
                         const std::string& command);

/// Reads the text format; throws Error(file[:line], ...) on anything else.
ClumpText read_clump_text(const std::string& file);
ClumpText parse_clump_text(const std::string& text, const std::string& where);

/// Writes `contents` to `file`, throwing Error(file, ...) on failure.
void write_file(const std::string& file, const std::string& contents);

}  // namespace superdem
