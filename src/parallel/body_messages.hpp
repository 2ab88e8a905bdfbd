#pragma once
// The distributed engine's bodies and springs as they travel in its messages, shared by its
// files (distributed_simulation.cpp: migration; ghosts.cpp: ghost selection; global_views.cpp:
// the gathered snapshot).
// Internal to src/parallel/.
#include "parallel/neighbour_exchange.hpp"
#include "state/system_state.hpp"

namespace superdem {

/// Everything of a state that is the same on every rank (its shapes, box, walls, step, time
/// and random stream), not its bodies, springs or `forces_current`.
inline void copy_global_fields(const SystemState& from, SystemState& to) {
  to.shapes = from.shapes;
  to.box = from.box;
  to.walls = from.walls;
  to.step = from.step;
  to.time = from.time;
  to.rng = from.rng;
}

inline void copy_body(const Bodies& from, std::size_t k, Bodies& to) {
  to.add(from.id[k], from.shape[k], from.position[k], from.orientation[k], from.velocity[k],
         from.angular_momentum[k]);
  to.image.back() = from.image[k];
  to.force.back() = from.force[k];
  to.torque.back() = from.torque[k];
}

/// A body's state without its force and torque: what a ghost is sent (its forces are summed
/// where it is owned).
inline void pack_body_state(Packer& p, const Bodies& b, std::size_t k) {
  p.put(b.id[k]);
  p.put(b.shape[k]);
  p.put(b.position[k]);
  p.put(b.image[k]);
  p.put(b.orientation[k]);
  p.put(b.velocity[k]);
  p.put(b.angular_momentum[k]);
}

/// Appends a body sent by pack_body_state (force and torque zero).
inline void unpack_body_state(Unpacker& u, Bodies& b) {
  const auto id = u.get<std::int64_t>();
  const int shape = u.get<int>();
  const Vec3 x = u.get_vec();
  const Eigen::Vector3i image = u.get_image();
  const Quat q = u.get_quat();
  const Vec3 v = u.get_vec(), l = u.get_vec();
  b.add(id, shape, x, q, v, l);
  b.image.back() = image;
}

/// A whole body, its force and torque too (a migrating body, a snapshot's).
inline void pack_body(Packer& p, const Bodies& b, std::size_t k) {
  pack_body_state(p, b, k);
  p.put(b.force[k]);
  p.put(b.torque[k]);
}

inline void unpack_body(Unpacker& u, Bodies& b) {
  unpack_body_state(u, b);
  b.force.back() = u.get_vec();
  b.torque.back() = u.get_vec();
}

inline void pack_spring(Packer& p, const ContactSpring& s) {
  p.put(s.body_i);
  p.put(s.body_j);
  p.put(s.sphere_i);
  p.put(s.sphere_j);
  p.put(s.spring);
}

inline ContactSpring unpack_spring(Unpacker& u) {
  ContactSpring s;
  s.body_i = u.get<std::int64_t>();
  s.body_j = u.get<std::int64_t>();
  s.sphere_i = u.get<std::int32_t>();
  s.sphere_j = u.get<std::int32_t>();
  s.spring = u.get_vec();
  return s;
}

}  // namespace superdem
