#pragma once
// Small scene builders shared by the tests.
#include <string>

#include "dynamics/simulation.hpp"
#include "geometry/shape.hpp"
#include "io/shape_file.hpp"
#include "state/system_state.hpp"

namespace superdem::scenes {

/// The anchors' grid-filled clump with LAMMPS' header mass and inertia.
inline Shape anchor_clump(const std::string& stem) {
  const std::string file = std::string(SUPERDEM_SOURCE_DIR) + "/../shared/anchors/lammps/clumps/" + stem + ".txt";
  ClumpFile c = read_clump_file(file);
  return make_shape(stem, c.spheres, *c.mass, Vec3::Zero(), Mat3(c.inertia->asDiagonal()), file);
}

/// An open (non-periodic) box large enough for a few bodies near the origin.
inline SystemState open_state(std::vector<Shape> shapes, double half = 50.0) {
  SystemState s;
  s.shapes = std::move(shapes);
  s.box.lo = Vec3::Constant(-half);
  s.box.length = Vec3::Constant(2 * half);
  s.box.periodic = {false, false, false};
  return s;
}

}  // namespace superdem::scenes
