#include "geometry/sphere_groups.hpp"

#include <algorithm>
#include <numeric>

namespace superdem {

namespace {

constexpr double far_away = sphere_group_far;

}  // namespace

SphereGroups make_sphere_groups(const SphereList& spheres, const std::vector<int>& members) {
  SphereGroups g;
  std::vector<int> order(members.size());  // positions in `members` (contact indices)
  std::iota(order.begin(), order.end(), 0);
  auto centre = [&](int c) { return spheres[members[c]].centre; };
  // Halve at the median of the widest axis until a part fits in one group.
  std::vector<std::pair<int, int>> leaves, todo = {{0, static_cast<int>(order.size())}};
  while (!todo.empty()) {
    const auto [b, e] = todo.back();
    todo.pop_back();
    if (e - b <= sphere_group_width) {
      if (e > b) leaves.push_back({b, e});
      continue;
    }
    Vec3 lo = Vec3::Constant(far_away), hi = -lo;
    for (int k = b; k < e; ++k) lo = lo.cwiseMin(centre(order[k])), hi = hi.cwiseMax(centre(order[k]));
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int mid = b + (e - b) / 2;
    std::nth_element(order.begin() + b, order.begin() + mid, order.begin() + e, [&](int p, int q) {
      return centre(p)(axis) < centre(q)(axis) || (centre(p)(axis) == centre(q)(axis) && p < q);
    });
    todo.push_back({mid, e});
    todo.push_back({b, mid});
  }
  std::sort(leaves.begin(), leaves.end());
  g.groups = static_cast<int>(leaves.size());
  const std::size_t slots = static_cast<std::size_t>(g.groups) * sphere_group_width;
  g.x.assign(slots, far_away), g.y.assign(slots, far_away), g.z.assign(slots, far_away), g.r.assign(slots, 0.0);
  g.contact.assign(slots, static_cast<int>(members.size()));
  for (int l = 0; l < g.groups; ++l) {
    const auto [b, e] = leaves[l];
    Vec3 lo = Vec3::Constant(far_away), hi = -lo;
    for (int k = b; k < e; ++k) lo = lo.cwiseMin(centre(order[k])), hi = hi.cwiseMax(centre(order[k]));
    const Vec3 mid = 0.5 * (lo + hi), extent = 0.5 * (hi - lo);
    double radius = 0.0, largest = 0.0;
    for (int k = b; k < e; ++k) {
      const Sphere& s = spheres[members[order[k]]];
      const std::size_t slot = static_cast<std::size_t>(l) * sphere_group_width + (k - b);
      g.x[slot] = s.centre.x(), g.y[slot] = s.centre.y(), g.z[slot] = s.centre.z(), g.r[slot] = s.radius;
      g.contact[slot] = order[k];
      radius = std::max(radius, (s.centre - mid).norm() + s.radius);
      largest = std::max(largest, s.radius);
    }
    // Rounding of the midpoint, the extents and the norm: the bounds are widened by 1e-12 a
    // relative, so that they stay bounds.
    const double slack = 1e-12 * (1.0 + hi.cwiseAbs().maxCoeff() + lo.cwiseAbs().maxCoeff());
    g.gx.push_back(mid.x()), g.gy.push_back(mid.y()), g.gz.push_back(mid.z());
    g.ex.push_back(extent.x() + slack), g.ey.push_back(extent.y() + slack), g.ez.push_back(extent.z() + slack);
    g.radius.push_back(radius * (1.0 + 1e-12) + slack);
    g.largest.push_back(largest);
  }
  const std::size_t padded = (g.gx.size() + sphere_group_width - 1) / sphere_group_width * sphere_group_width;
  g.gx.resize(padded, far_away), g.gy.resize(padded, far_away), g.gz.resize(padded, far_away);
  g.ex.resize(padded, 0.0), g.ey.resize(padded, 0.0), g.ez.resize(padded, 0.0);
  g.radius.resize(padded, 0.0), g.largest.resize(padded, 0.0);
  return g;
}

}  // namespace superdem
