#pragma once
/// Which spheres of a clump can ever be seen. Guarantees: a sphere is reported buried only if
/// its whole surface lies inside the other spheres of the same clump (then it lies inside their
/// union and no view of the body shows it); the test is conservative, so a sphere whose surface
/// is covered with less than a small margin (about 5% of its radius) is kept. Of two identical
/// spheres the first is kept. Computed once per shape.
#include <vector>

#include "geometry/sphere.hpp"

namespace superdem::render {

/// Indices (ascending) of the spheres that are not buried in the others.
std::vector<int> exposed_spheres(const SphereList& spheres);

}  // namespace superdem::render
