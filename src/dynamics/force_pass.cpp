#include "dynamics/force_pass.hpp"

#include <cmath>

#include "boundary/periodic.hpp"

namespace superdem {

namespace {

/// The contact law applied to one touching pair; returns the force on i. The levers are the
/// vectors from each body's centre to where the force acts.
struct PairGeometry {
  Vec3 normal;     // from j to i
  double overlap;  // > 0
  Vec3 lever_i, lever_j;
};

[[gnu::always_inline]] inline Vec3 contact_force(const ContactParameters& p, const PairGeometry& g,
                                                 const Vec3& v_i, const Vec3& w_i, const Vec3& v_j,
                                                 const Vec3& image_velocity, const Vec3& w_j, double m_eff,
                                                 Vec3& spring, double dt, bool update, double& normal_force) {
  const Vec3 v_rel = v_i + w_i.cross(g.lever_i) - (v_j + image_velocity) - w_j.cross(g.lever_j);
  const double v_n = v_rel.dot(g.normal);
  const Vec3 v_t = v_rel - v_n * g.normal;
  normal_force = normal_force_magnitude(p, g.overlap, m_eff, v_n);
  const TangentialResult t = tangential_force(p, spring, v_t, g.normal, m_eff, normal_force, dt, update);
  spring = t.spring;
  return normal_force * g.normal + t.force;
}

}  // namespace

ContactTotals compute_forces(SystemState& state, const SphereFrames& frames, ContactList& list,
                             WallContacts& wall_contacts, const ContactParameters& params, double dt,
                             std::int64_t evaluation, ForcePassOptions options, ForceScratch& scratch) {
  const bool observe = options.observe;
  const bool update = options.update_springs;
  const std::vector<char>* owned = options.owned;
  Bodies& bodies = state.bodies;
  const Box& box = state.box;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    bodies.force[b].setZero();
    bodies.torque[b].setZero();
  }
  ContactTotals totals;
  totals.wall_force.assign(state.walls.size(), Vec3::Zero());
  const bool contact_point = params.lever_arm == LeverArm::contact_point;

  // Per body pair: the minimum-image branch vector and the image's velocity jump (shear).
  const std::size_t n_pairs = list.body_pairs.size();
  std::vector<Vec3>& branch = scratch.branch;
  // (The image velocity is a whole vector read from memory: a scalar put into a vector here
  // costs a failed store-to-load forward per contact, about a tenth of the kernel.)
  std::vector<Vec3>& image_velocity = scratch.image_velocity;
  branch.resize(n_pairs);
  image_velocity.resize(n_pairs);
  const PeriodicImages images(box);
  for (std::size_t p = 0; p < n_pairs; ++p) {
    const BodyPair& bp = list.body_pairs[p];
    const Vec3 raw = bodies.position[bp.i] - bodies.position[bp.j];
    branch[p] = images.minimum_image(raw);
    image_velocity[p] = Vec3(images.image_velocity_jump(raw), 0.0, 0.0);
  }

  // Pass 1: which candidates touch (a tight loop over the whole list).
  const std::size_t n_candidates = list.sphere_a.size();
  std::vector<std::int32_t>& touching = scratch.touching;
  touching.clear();
  const SphereOffset* offset = frames.offset.data();
  for (std::size_t c = 0; c < n_candidates; ++c) {
    const SphereOffset& a = offset[list.sphere_a[c]];
    const SphereOffset& b = offset[list.sphere_b[c]];
    const Vec3& d = branch[list.pair_of[c]];
    const double dx = d.x() + a.x - b.x, dy = d.y() + a.y - b.y, dz = d.z() + a.z - b.z;
    const double reach = a.radius + b.radius;
    if (dx * dx + dy * dy + dz * dz < reach * reach) touching.push_back(static_cast<std::int32_t>(c));
  }

  // Pass 2: the contact law on the touching pairs, in list order.
  std::int32_t last_pair = -1;
  for (std::int32_t c : touching) {
    const std::int32_t p = list.pair_of[c];
    const BodyPair& bp = list.body_pairs[p];
    const SphereOffset& a = offset[list.sphere_a[c]];
    const SphereOffset& b = offset[list.sphere_b[c]];
    const Vec3 oa(a.x, a.y, a.z), ob(b.x, b.y, b.z);
    const Vec3 dx = branch[p] + oa - ob;
    const double r = dx.norm();
    PairGeometry g;
    g.normal = dx / r;
    g.overlap = a.radius + b.radius - r;
    if (contact_point) {
      g.lever_i = oa - (a.radius - 0.5 * g.overlap) * g.normal;
      g.lever_j = g.lever_i + branch[p];
    } else {
      g.lever_i = oa - a.radius * g.normal;
      g.lever_j = ob + b.radius * g.normal;
    }
    Vec3& spring = list.spring[c];
    if (list.last_touch[c] != evaluation - 1) spring.setZero();
    list.last_touch[c] = evaluation;
    double normal_force;
    const Vec3 f = contact_force(params, g, bodies.velocity[bp.i], frames.angular_velocity[bp.i],
                                 bodies.velocity[bp.j], image_velocity[p], frames.angular_velocity[bp.j],
                                 bp.m_eff, spring, dt, update, normal_force);
    bodies.force[bp.i] += f;
    bodies.force[bp.j] -= f;
    bodies.torque[bp.i] += g.lever_i.cross(f);
    bodies.torque[bp.j] -= g.lever_j.cross(f);
    const bool counted = !owned || (*owned)[bp.i];
    if (observe && counted) {
      ++totals.sphere_contacts;
      if (p != last_pair) ++totals.body_contacts;
      totals.elastic_energy += 0.5 * params.kn * g.overlap * g.overlap + 0.5 * params.kt * spring.squaredNorm();
      totals.virial += branch[p] * f.transpose();
    }
    if (options.records && counted)
      options.records->push_back({bp.i, bp.j, frames.sphere_in_shape[list.sphere_a[c]], frames.sphere_in_shape[list.sphere_b[c]],
                                  g.normal, g.overlap, normal_force, f, branch[p], g.lever_i});
    last_pair = p;
  }

  // Walls: every contact sphere of a body whose bounding sphere reaches the plane.
  for (std::size_t w = 0; w < state.walls.size(); ++w) {
    const Wall& wall = state.walls[w];
    for (std::size_t body = 0; body < bodies.size(); ++body) {
      if (owned && !(*owned)[body]) continue;
      const Shape& shape = state.shapes[bodies.shape[body]];
      const double height = (bodies.position[body] - wall.point).dot(wall.normal);
      if (height > shape.bounding_radius) continue;
      for (int k = frames.first[body]; k < frames.first[body + 1]; ++k) {
        const SphereOffset& s = offset[k];
        const Vec3 os(s.x, s.y, s.z);
        const double h = height + os.dot(wall.normal);
        const double overlap = s.radius - h;
        if (overlap <= 0.0) continue;
        PairGeometry g;
        g.normal = wall.normal;
        g.overlap = overlap;
        g.lever_i = contact_point ? os - (h + 0.5 * overlap) * wall.normal : os - s.radius * wall.normal;
        g.lever_j = Vec3::Zero();
        auto& entry = wall_contacts.entries[{bodies.id[body], frames.sphere_in_shape[k], static_cast<std::int32_t>(w)}];
        if (entry.last_touch != evaluation - 1) entry.spring.setZero();
        entry.last_touch = evaluation;
        double normal_force;
        const Vec3 f = contact_force(params, g, bodies.velocity[body], frames.angular_velocity[body],
                                     wall.velocity, Vec3::Zero(), Vec3::Zero(), shape.mass(), entry.spring, dt,
                                     update, normal_force);
        bodies.force[body] += f;
        bodies.torque[body] += g.lever_i.cross(f);
        totals.wall_force[w] -= f;
        if (options.records)
          options.records->push_back({static_cast<int>(body), -1 - static_cast<int>(w), frames.sphere_in_shape[k], -1,
                                      g.normal, overlap, normal_force, f, Vec3::Zero(), g.lever_i});
        if (observe) {
          ++totals.wall_contacts;
          totals.elastic_energy += 0.5 * params.kn * overlap * overlap + 0.5 * params.kt * entry.spring.squaredNorm();
        }
      }
    }
  }
  // Forget wall springs that did not touch now (they would restart from zero anyway).
  if (!state.walls.empty()) {
    std::erase_if(wall_contacts.entries, [&](const auto& e) { return e.second.last_touch != evaluation; });
  }
  return totals;
}

}  // namespace superdem
