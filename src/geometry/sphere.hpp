#pragma once
/// One sphere of a clump, in the body frame (lengths in a, the superball half-width).
#include <vector>

#include "math/vec.hpp"

namespace superdem {

struct Sphere {
  Vec3 centre;    ///< body-frame centre, in a
  double radius;  ///< in a
};

using SphereList = std::vector<Sphere>;

}  // namespace superdem
