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

void ContactList::build_body_pairs(const SystemState& state, const std::vector<char>* owned) {
  const Bodies& bodies = state.bodies;
  const Box& box = state.box;
  const std::size_t n = bodies.size();
  double largest = 0.0;
  for (int s : bodies.shape) largest = std::max(largest, state.shapes[s].bounding_radius);
  const double reach = 2.0 * largest + skin_;
  body_pairs.clear();
  const PeriodicImages images(box);
  auto consider = [&](int i, int j) {
    if (owned && !(*owned)[i] && !(*owned)[j]) return;  // a ghost pair: no owned body needs it
    if (bodies.id[i] > bodies.id[j]) std::swap(i, j);    // i: the smaller id (see the header)
    const Shape& si = state.shapes[bodies.shape[i]];
    const Shape& sj = state.shapes[bodies.shape[j]];
    const double cut = si.bounding_radius + sj.bounding_radius + skin_;
    const Vec3 d = images.minimum_image(bodies.position[i] - bodies.position[j]);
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
  } else {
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
    // Pairs are (i, j > i): past the last owned slot every pair is a ghost pair, out of scope.
    std::size_t end = n;
    if (owned) {
      end = 0;
      for (std::size_t b = 0; b < n; ++b)
        if ((*owned)[b]) end = b + 1;
    }
    std::vector<int> neighbour_cells;
    for (std::size_t i = 0; i < end; ++i) {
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
      // No cell comes twice: brute force is taken unless there are at least 3 cells per axis
      // and more than 2 x_range + 1 along x, so the wrapped offsets are distinct.
      for (int c : neighbour_cells)
        for (int j = head[c]; j >= 0; j = next[j])
          if (j > static_cast<int>(i)) consider(static_cast<int>(i), j);
    }
  }
  const std::vector<std::int64_t>& id = bodies.id;
  std::sort(body_pairs.begin(), body_pairs.end(), [&](const BodyPair& a, const BodyPair& b) {
    return std::tie(id[a.i], id[a.j]) < std::tie(id[b.i], id[b.j]);
  });
}

void ContactList::build(const SystemState& state, const SphereFrames& frames, std::int64_t previous_evaluation) {
  // Springs of the pairs touching now, by identity, to carry over.
  build(state, frames, touching_springs(state, frames, previous_evaluation), previous_evaluation, nullptr);
}

void ContactList::build(const SystemState& state, const SphereFrames& frames, std::vector<ContactSpring> springs,
                        std::int64_t carried_touch, const std::vector<char>* owned) {
  const Bodies& bodies = state.bodies;
  std::vector<std::pair<SpringKey, Vec3>> carried;
  carried.reserve(springs.size());
  for (const ContactSpring& c : springs) carried.push_back({{c.body_i, c.body_j, c.sphere_i, c.sphere_j}, c.spring});
  std::sort(carried.begin(), carried.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  carried.erase(std::unique(carried.begin(), carried.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
                carried.end());
  // The carried springs this list must take: those of pairs with a body in scope.
  std::size_t wanted = carried.size();
  if (owned) {
    std::vector<std::int64_t> owned_ids;
    for (std::size_t b = 0; b < bodies.size(); ++b)
      if ((*owned)[b]) owned_ids.push_back(bodies.id[b]);
    std::sort(owned_ids.begin(), owned_ids.end());
    auto is_owned = [&](std::int64_t id) { return std::binary_search(owned_ids.begin(), owned_ids.end(), id); };
    wanted = static_cast<std::size_t>(std::count_if(carried.begin(), carried.end(), [&](const auto& e) {
      return is_owned(e.first.body_i) || is_owned(e.first.body_j);
    }));
  }

  build_body_pairs(state, owned);
  sphere_a.clear();
  sphere_b.clear();
  pair_of.clear();
  std::vector<int> near_i, near_j;
  const PeriodicImages images(state.box);
  for (std::size_t p = 0; p < body_pairs.size(); ++p) {
    const BodyPair& bp = body_pairs[p];
    const Shape& si = state.shapes[bodies.shape[bp.i]];
    const Shape& sj = state.shapes[bodies.shape[bp.j]];
    const Vec3 d = images.minimum_image(bodies.position[bp.i] - bodies.position[bp.j]);
    const Quat& qi = bodies.orientation[bp.i];
    const Quat& qj = bodies.orientation[bp.j];
    // Cull: spheres of i that come within the skin of j's body-frame box, and vice versa.
    auto cull = [&](int body, const Quat& q_other, const Vec3& centre_to_other, const Shape& other,
                    std::vector<int>& kept) {
      kept.clear();
      if (frames.first[body + 1] - frames.first[body] == 1) {  // one sphere: the pair test below decides
        kept.push_back(frames.first[body]);
        return;
      }
      // Two necessary conditions for a sphere to have a candidate among the other's: within
      // the skin of the other's bounding sphere (no rotation needed: tried first), and of its
      // body-frame box. Neither changes the candidates, only how many spheres reach the pair test.
      const Mat3 to_other = q_other.conjugate().toRotationMatrix();
      for (int k = frames.first[body]; k < frames.first[body + 1]; ++k) {
        const SphereOffset& o = frames.offset[k];
        const Vec3 from_other = Vec3(o.x, o.y, o.z) - centre_to_other;
        const double ball = other.bounding_radius + o.radius + skin_;
        if (from_other.squaredNorm() >= ball * ball) continue;
        const Vec3 y = to_other * from_other;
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
  std::vector<char> named(frames.offset.size(), 0);  // a mark per sphere, then in order: no sort
  for (std::size_t c = 0; c < sphere_a.size(); ++c) named[sphere_a[c]] = named[sphere_b[c]] = 1;
  listed_spheres.clear();
  for (std::size_t k = 0; k < named.size(); ++k)
    if (named[k]) listed_spheres.push_back(static_cast<int>(k));
  // The new list is sorted by (pair, a, b) and pairs by id, which is the key order; a search
  // keeps this independent of it.
  std::size_t restored = 0;
  if (!carried.empty()) {
    for (std::size_t c = 0; c < sphere_a.size() && restored < carried.size(); ++c) {
      const BodyPair& bp = body_pairs[pair_of[c]];
      const SpringKey key{bodies.id[bp.i], bodies.id[bp.j], frames.sphere_in_shape[sphere_a[c]],
                          frames.sphere_in_shape[sphere_b[c]]};
      auto it = std::lower_bound(carried.begin(), carried.end(), key,
                                 [](const auto& e, const SpringKey& k) { return e.first < k; });
      if (it != carried.end() && it->first == key) {
        spring[c] = it->second;
        last_touch[c] = carried_touch;
        ++restored;
      }
    }
  }
  if (restored != wanted)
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
