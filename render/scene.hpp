#pragma once
/// What the renderer draws, as plain data, and the text readers that fill it. Guarantees: a
/// `Packing` holds body poses exactly as read (quaternions normalised after a unit-length check);
/// every reader either returns a complete, valid value or throws superdem::Error whose `where()`
/// is `file` or `file:line`, so the command can print one line and exit 2. A later HDF5 snapshot
/// reader fills the same `Packing`; nothing downstream knows which reader made it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/sphere.hpp"
#include "math/vec.hpp"

namespace superdem::render {

/// One body shape: its clump spheres (body frame, lengths in a) and, when known, the ideal
/// superball the clump approximates (|x|^s + |y|^s + |z|^s <= half_width^s).
struct ShapeGeometry {
  SphereList spheres;
  std::optional<double> superball_s;
  double half_width = 1.0;  ///< a of the ideal superball, in a
  std::string source;       ///< where it was read from, for messages
};

struct BodyPose {
  std::int64_t id = 0;
  int shape = 0;                 ///< index into Packing::shapes
  int species = 0;               ///< colouring class; readers set it to the shape index unless told
  Vec3 position;                 ///< centre of mass, in a
  Quat orientation;              ///< unit, body -> space (w, x, y, z)
  std::optional<double> scalar;  ///< per-body value for colouring (contact count, ...)
};

struct Packing {
  /// The periodic box, when the input states one: lower corner and edge lengths, in a.
  std::optional<Vec3> box_lo;
  std::optional<Vec3> box_length;
  std::vector<ShapeGeometry> shapes;
  std::vector<BodyPose> bodies;  ///< in input order (the order is part of determinism)
  std::string scalar_name;       ///< what BodyPose::scalar means, for the legend
};

/// A clump text file: `#` comment lines, then `x y z r` per line. The superball exponent and
/// half-width are taken from header comments of either form `# s = 6` / `# a = 1` or the anchors'
/// `# superball ... , s = 6, a = 1`.
ShapeGeometry read_clump_file(const std::string& file);

/// A body states file (`anchors/lammps/states/README.md`): `#` header lines, one of which may be
/// `# box xlo xhi ylo yhi zlo zhi = ...`, then `id x y z qw qx qy qz vx vy vz wx wy wz` per body
/// (the 8-column pose-only form `id x y z qw qx qy qz` is accepted too). Every body uses `shape`.
Packing read_body_states_file(const std::string& file, const ShapeGeometry& shape);

/// `id value` per line (`#` comments allowed); sets BodyPose::scalar of the bodies named. Every
/// id must be a body of the packing; bodies not named keep no scalar.
void read_body_scalars(const std::string& file, Packing& packing, const std::string& name);

/// `id species` per line, integer species >= 0; sets BodyPose::species.
void read_body_species(const std::string& file, Packing& packing);

}  // namespace superdem::render
