#pragma once
/// A shape's contact spheres in spatial groups of at most `sphere_group_width`, each with its
/// bounds, for the neighbour list's culls (neighbor/contact_list.cpp): a cull tests a group's
/// bounds first and the spheres of a group only when they pass, so a body pair whose boxes meet
/// along one face tests the groups near that face, not every sphere of both bodies.
///
/// Layout: `slots` = groups x width, group g in slots [g * width, (g + 1) * width), as columns of
/// body-frame centres and radii; a group with fewer spheres is padded with slots whose centre is
/// far (1e150) and `contact` = the number of contact spheres (a slot past the last, for marking
/// without a branch), which pass no test. `contact[s]` is the slot's index into
/// Shape::contact_spheres (the order of SphereFrames and of the list's candidates). The group
/// columns are padded to a multiple of the width the same way (far, zero extents and radii).
///
/// Bounds of group g (body frame), for every sphere k of it:
///  - |c_k - centre_g| + r_k <= radius_g (a ball about the centre);
///  - |c_k - centre_g| <= extent_g per axis (a box of the centres), and r_k <= largest_g.
#include <vector>

#include "geometry/sphere.hpp"

namespace superdem {

inline constexpr int sphere_group_width = 8;
/// Where padding slots sit: squared, still finite, and no distance test passes.
inline constexpr double sphere_group_far = 1e150;

struct SphereGroups {
  int groups = 0;                      ///< groups with at least one sphere
  std::vector<double> x, y, z, r;      ///< per slot: body-frame centre and radius
  std::vector<int> contact;            ///< per slot: index into contact_spheres (padding: their count)
  std::vector<double> gx, gy, gz;      ///< per group (padded): the centre of its centres' box
  std::vector<double> ex, ey, ez;      ///< per group: the box's half extents
  std::vector<double> radius, largest; ///< per group: the ball about the centre; the largest r
};

/// Groups the listed spheres (`members`: indices into `spheres`, in contact-sphere order) by
/// recursive halving at the median of the widest axis of their centres, until a group has at
/// most sphere_group_width spheres.
SphereGroups make_sphere_groups(const SphereList& spheres, const std::vector<int>& members);

}  // namespace superdem
