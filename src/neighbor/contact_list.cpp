#include "neighbor/contact_list.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "boundary/periodic.hpp"
#include "contact/contact_law.hpp"
#include "io/error.hpp"
#include "math/quaternion.hpp"

namespace superdem {

namespace {

Vec3 unwrapped_position(const Box& box, const Bodies& bodies, std::size_t b) {
  const Eigen::Vector3i& n = bodies.image[b];
  Vec3 x = bodies.position[b];
  x.x() += n.x() * box.length.x() + n.y() * box.tilt_xy;
  x.y() += n.y() * box.length.y();
  x.z() += n.z() * box.length.z();
  return x;
}

/// Key of a sphere pair by global identities, for carrying springs across rebuilds.
struct SpringKey {
  std::int64_t body_i, body_j;
  std::int32_t sphere_i, sphere_j;
  auto tie() const { return std::tie(body_i, body_j, sphere_i, sphere_j); }
  bool operator<(const SpringKey& o) const { return tie() < o.tie(); }
  bool operator==(const SpringKey& o) const { return tie() == o.tie(); }
};

}  // namespace

double ContactList::required_reach(const SystemState& state) const {
  double largest = 0.0;
  for (int s : state.bodies.shape) largest = std::max(largest, state.shapes[s].bounding_radius);
  return 2.0 * largest + skin_;
}

void ContactList::build_body_pairs(const SystemState& state) {
  const Bodies& bodies = state.bodies;
  const Box& box = state.box;
  const std::size_t n = bodies.size();
  double largest = 0.0;
  for (int s : bodies.shape) largest = std::max(largest, state.shapes[s].bounding_radius);
  const double reach = 2.0 * largest + skin_;
  body_pairs.clear();
  auto consider = [&](int i, int j) {
    const Shape& si = state.shapes[bodies.shape[i]];
    const Shape& sj = state.shapes[bodies.shape[j]];
    const double cut = si.bounding_radius + sj.bounding_radius + skin_;
    const Vec3 d = minimum_image(box, bodies.position[i] - bodies.position[j]);
    if (d.squaredNorm() < cut * cut) body_pairs.push_back({i, j, effective_mass(si.mass(), sj.mass())});
  };
  // Cells of at least `reach` per side along each axis; the tilt widens the x search.
  Eigen::Vector3i cells;
  for (int a = 0; a < 3; ++a) cells(a) = std::max(1, static_cast<int>(std::floor(box.length(a) / reach)));
  const int x_range = 1 + static_cast<int>(std::ceil(std::abs(box.tilt_xy) / (box.length.x() / cells.x())));
  const bool brute_force = n < 64 || cells.minCoeff() < 3 || 2 * x_range + 1 >= cells.x();
  if (brute_force) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) consider(static_cast<int>(i), static_cast<int>(j));
    return;
  }
  auto cell_of = [&](const Vec3& x) {
    Eigen::Vector3i c;
    for (int a = 0; a < 3; ++a) {
      const double f = (x(a) - box.lo(a)) / box.length(a);
      c(a) = std::clamp(static_cast<int>(std::floor(f * cells(a))), 0, cells(a) - 1);
    }
    return c;
  };
  const int cell_count = cells.prod();
  std::vector<int> head(cell_count, -1), next(n, -1);
  auto index = [&](const Eigen::Vector3i& c) { return (c.z() * cells.y() + c.y()) * cells.x() + c.x(); };
  for (int b = static_cast<int>(n) - 1; b >= 0; --b) {
    const int c = index(cell_of(bodies.position[b]));
    next[b] = head[c];
    head[c] = b;
  }
  std::vector<int> neighbour_cells;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3i ci = cell_of(bodies.position[i]);
    neighbour_cells.clear();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -x_range; dx <= x_range; ++dx) {
          Eigen::Vector3i c(ci.x() + dx, ci.y() + dy, ci.z() + dz);
          bool outside = false;
          for (int a = 0; a < 3; ++a) {
            if (c(a) < 0 || c(a) >= cells(a)) {
              if (!box.periodic[a]) outside = true;
              c(a) = (c(a) % cells(a) + cells(a)) % cells(a);
            }
          }
          if (!outside) neighbour_cells.push_back(index(c));
        }
    std::sort(neighbour_cells.begin(), neighbour_cells.end());
    neighbour_cells.erase(std::unique(neighbour_cells.begin(), neighbour_cells.end()), neighbour_cells.end());
    for (int c : neighbour_cells)
      for (int j = head[c]; j >= 0; j = next[j])
        if (j > static_cast<int>(i)) consider(static_cast<int>(i), j);
  }
  std::sort(body_pairs.begin(), body_pairs.end(),
            [](const BodyPair& a, const BodyPair& b) { return std::tie(a.i, a.j) < std::tie(b.i, b.j); });
}

void ContactList::build(const SystemState& state, const SphereFrames& frames, std::int64_t previous_evaluation) {
  const Bodies& bodies = state.bodies;
  // Springs of the pairs touching now, by identity, to carry over.
  std::vector<std::pair<SpringKey, std::pair<Vec3, std::int64_t>>> carried;
  for (std::size_t c = 0; c < sphere_a.size(); ++c) {
    if (last_touch[c] != previous_evaluation) continue;
    const BodyPair& bp = body_pairs[pair_of[c]];
    carried.push_back({{bodies.id[bp.i], bodies.id[bp.j], frames.sphere_in_shape[sphere_a[c]],
                        frames.sphere_in_shape[sphere_b[c]]},
                       {spring[c], last_touch[c]}});
  }
  std::sort(carried.begin(), carried.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  build_body_pairs(state);
  sphere_a.clear();
  sphere_b.clear();
  pair_of.clear();
  std::vector<int> near_i, near_j;
  for (std::size_t p = 0; p < body_pairs.size(); ++p) {
    const BodyPair& bp = body_pairs[p];
    const Shape& si = state.shapes[bodies.shape[bp.i]];
    const Shape& sj = state.shapes[bodies.shape[bp.j]];
    const Vec3 d = minimum_image(state.box, bodies.position[bp.i] - bodies.position[bp.j]);
    const Quat& qi = bodies.orientation[bp.i];
    const Quat& qj = bodies.orientation[bp.j];
    // Cull: spheres of i that come within the skin of j's body-frame box, and vice versa.
    auto cull = [&](int body, const Quat& q_other, const Vec3& centre_to_other, const Shape& other,
                    std::vector<int>& kept) {
      kept.clear();
      const Mat3 to_other = q_other.conjugate().toRotationMatrix();
      for (int k = frames.first[body]; k < frames.first[body + 1]; ++k) {
        const SphereOffset& o = frames.offset[k];
        const Vec3 y = to_other * (Vec3(o.x, o.y, o.z) - centre_to_other);
        const Vec3 limit = other.half_extent + Vec3::Constant(o.radius + skin_);
        if ((y.cwiseAbs().array() < limit.array()).all()) kept.push_back(k);
      }
    };
    cull(bp.i, qj, -d, sj, near_i);  // j's centre seen from i is at -d
    cull(bp.j, qi, d, si, near_j);
    for (int a : near_i) {
      const SphereOffset& oa = frames.offset[a];
      for (int b : near_j) {
        const SphereOffset& ob = frames.offset[b];
        const Vec3 dx(d.x() + oa.x - ob.x, d.y() + oa.y - ob.y, d.z() + oa.z - ob.z);
        const double cut = oa.radius + ob.radius + skin_;
        if (dx.squaredNorm() < cut * cut) {
          sphere_a.push_back(a);
          sphere_b.push_back(b);
          pair_of.push_back(static_cast<std::int32_t>(p));
        }
      }
    }
  }
  spring.assign(sphere_a.size(), Vec3::Zero());
  last_touch.assign(sphere_a.size(), -1);
  // The new list is sorted by (pair, a, b) and pairs by slot; with slots in id order (serial)
  // that is the key order, but a search keeps this correct for any slot order.
  std::size_t restored = 0;
  if (!carried.empty()) {
    for (std::size_t c = 0; c < sphere_a.size() && restored < carried.size(); ++c) {
      const BodyPair& bp = body_pairs[pair_of[c]];
      const SpringKey key{bodies.id[bp.i], bodies.id[bp.j], frames.sphere_in_shape[sphere_a[c]],
                          frames.sphere_in_shape[sphere_b[c]]};
      auto it = std::lower_bound(carried.begin(), carried.end(), key,
                                 [](const auto& e, const SpringKey& k) { return e.first < k; });
      if (it != carried.end() && it->first == key) {
        spring[c] = it->second.first;
        last_touch[c] = it->second.second;
        ++restored;
      }
    }
  }
  if (restored != carried.size())
    throw Error("contact list", "a touching pair was lost in a rebuild: the skin criterion failed");

  built_unwrapped_.resize(bodies.size());
  built_orientation_ = bodies.orientation;
  for (std::size_t b = 0; b < bodies.size(); ++b) built_unwrapped_[b] = unwrapped_position(state.box, bodies, b);
  built_length_ = state.box.length;
  built_tilt_ = state.box.tilt_xy;
  ++builds_;
}

bool ContactList::needs_rebuild(const SystemState& state) const {
  const Bodies& bodies = state.bodies;
  if (built_unwrapped_.size() != bodies.size()) return true;
  double largest = 0.0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const double reach = state.shapes[bodies.shape[b]].bounding_radius;
    const double moved = (unwrapped_position(state.box, bodies, b) - built_unwrapped_[b]).norm() +
                         rotation_displacement_bound(bodies.orientation[b], built_orientation_[b], reach);
    largest = std::max(largest, moved);
  }
  const double box_change = (state.box.length - built_length_).cwiseAbs().maxCoeff() +
                            std::abs(state.box.tilt_xy - built_tilt_);
  return 2.0 * largest + box_change > skin_;
}

std::vector<ContactSpring> ContactList::touching_springs(const SystemState& state, const SphereFrames& frames,
                                                         std::int64_t step) const {
  std::vector<ContactSpring> out;
  for (std::size_t c = 0; c < sphere_a.size(); ++c) {
    if (last_touch[c] != step) continue;
    const BodyPair& bp = body_pairs[pair_of[c]];
    std::int64_t bi = state.bodies.id[bp.i], bj = state.bodies.id[bp.j];
    std::int32_t si = frames.sphere_in_shape[sphere_a[c]], sj = frames.sphere_in_shape[sphere_b[c]];
    out.push_back({bi, bj, si, sj, spring[c]});
  }
  std::sort(out.begin(), out.end(), [](const ContactSpring& a, const ContactSpring& b) {
    return std::tie(a.body_i, a.body_j, a.sphere_i, a.sphere_j) <
           std::tie(b.body_i, b.body_j, b.sphere_i, b.sphere_j);
  });
  return out;
}

void ContactList::restore_springs(const SystemState& state, const SphereFrames& frames,
                                  const std::vector<ContactSpring>& springs, std::int64_t step) {
  std::vector<std::pair<SpringKey, Vec3>> wanted;
  for (const ContactSpring& s : springs) wanted.push_back({{s.body_i, s.body_j, s.sphere_i, s.sphere_j}, s.spring});
  std::sort(wanted.begin(), wanted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::size_t found = 0;
  for (std::size_t c = 0; c < sphere_a.size(); ++c) {
    const BodyPair& bp = body_pairs[pair_of[c]];
    const SpringKey key{state.bodies.id[bp.i], state.bodies.id[bp.j], frames.sphere_in_shape[sphere_a[c]],
                        frames.sphere_in_shape[sphere_b[c]]};
    auto it = std::lower_bound(wanted.begin(), wanted.end(), key,
                               [](const auto& e, const SpringKey& k) { return e.first < k; });
    if (it != wanted.end() && it->first == key) {
      spring[c] = it->second;
      last_touch[c] = step;
      ++found;
    }
  }
  if (found != wanted.size())
    throw Error("contact history", std::to_string(wanted.size() - found) +
                                       " stored springs belong to sphere pairs that are not in reach");
}

}  // namespace superdem
