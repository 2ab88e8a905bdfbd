#pragma once
/// Body start states in the anchors' format (`../shared/anchors/lammps/states/README.md`):
/// `#` header lines (one may give `box xlo xhi ylo yhi zlo zhi = ...`), then per body
/// `id x y z qw qx qy qz vx vy vz wx wy wz`: centre of mass, unit quaternion body -> space,
/// velocity, space-frame angular velocity.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "math/vec.hpp"

namespace superdem {

struct BodyStateRecord {
  std::int64_t id;
  Vec3 position;
  Quat orientation;
  Vec3 velocity;
  Vec3 angular_velocity;
};

struct BodyStatesFile {
  std::vector<BodyStateRecord> bodies;
  std::optional<std::pair<Vec3, Vec3>> box;  ///< lo, hi from the header
};

BodyStatesFile read_body_states(const std::string& file);

}  // namespace superdem
