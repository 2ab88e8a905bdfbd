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

/// `command` (how the clump was made) is written as a `# command = ...` line when not empty.
std::string clump_text(const SphereList& spheres, const ClumpReport& report,
                       const std::string& command);
std::string clump_json(const SphereList& spheres, const ClumpReport& report,
                       const std::string& command);
std::string clump_lammps(const SphereList& spheres, const ClumpReport& report,
                         const std::string& command);

/// The text format is read by read_clump_file (io/shape_file.hpp), the one reader of it.

/// Writes `contents` to `file`, throwing Error(file, ...) on failure.
void write_file(const std::string& file, const std::string& contents);

}  // namespace superdem
