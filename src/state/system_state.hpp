#pragma once
/// Plain data: everything that defines the simulation at one instant, and nothing derived.
/// SystemState is exactly what a checkpoint holds. Bodies are a structure of arrays indexed by
/// local slot; `id` is the global identity that survives reordering and migration.
///
/// Invariants (kept by the integrator and the boundary code):
///  - orientation is a unit quaternion (body frame -> space frame);
///  - position is the centre of mass wrapped into [lo, lo + length) along periodic axes, and
///    `image` counts the wraps, so position + image * length is the unwrapped trajectory;
///  - angular_momentum and torque are in the space frame.
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "geometry/shape.hpp"
#include "math/vec.hpp"

namespace superdem {

struct Bodies {
  std::vector<std::int64_t> id;
  std::vector<int> shape;                ///< index into SystemState::shapes
  std::vector<Vec3> position;            ///< centre of mass, in a
  std::vector<Eigen::Vector3i> image;    ///< periodic wraps per axis
  std::vector<Quat> orientation;         ///< body -> space
  std::vector<Vec3> velocity;            ///< reduced units
  std::vector<Vec3> angular_momentum;    ///< space frame, reduced units
  std::vector<Vec3> force;               ///< reduced units (PHYSICS.md §1)
  std::vector<Vec3> torque;              ///< space frame, reduced units

  std::size_t size() const { return id.size(); }
  void add(std::int64_t body_id, int shape_index, const Vec3& x, const Quat& q, const Vec3& v,
           const Vec3& angular_momentum_space) {
    id.push_back(body_id);
    shape.push_back(shape_index);
    position.push_back(x);
    image.push_back(Eigen::Vector3i::Zero());
    orientation.push_back(q);
    velocity.push_back(v);
    angular_momentum.push_back(angular_momentum_space);
    force.push_back(Vec3::Zero());
    torque.push_back(Vec3::Zero());
  }
};

/// The simulation box: an axis-aligned (optionally xy-tilted) cell. Non-periodic axes are
/// bounded by walls or open.
struct Box {
  Vec3 lo = Vec3::Zero();       ///< in a
  Vec3 length = Vec3::Ones();   ///< in a
  double tilt_xy = 0.0;         ///< x shift of the +y image, in a (Lees-Edwards / LAMMPS xy)
  double tilt_xy_rate = 0.0;    ///< d tilt_xy / dt, in a / tau (sets the image velocity jump)
  std::array<bool, 3> periodic = {true, true, true};

  double volume() const { return length.x() * length.y() * length.z(); }
};

/// A flat wall: the plane {x : (x - point) . normal = 0}; bodies live on the +normal side.
struct Wall {
  Vec3 normal = Vec3::UnitX();  ///< unit, pointing into the granular side
  Vec3 point = Vec3::Zero();    ///< in a
  Vec3 velocity = Vec3::Zero(); ///< prescribed, reduced units
};

/// Tangential spring of one sphere-sphere contact, keyed by the two spheres' identities.
struct ContactSpring {
  std::int64_t body_i, body_j;  ///< global body ids, body_i < body_j
  std::int32_t sphere_i, sphere_j;
  Vec3 spring;                  ///< tangential displacement xi, in a
};

/// Tangential spring of one sphere-wall contact.
struct WallSpring {
  std::int64_t body;
  std::int32_t sphere;
  std::int32_t wall;
  Vec3 spring;  ///< in a
};

struct SystemState {
  std::vector<Shape> shapes;
  Bodies bodies;
  Box box;
  std::vector<Wall> walls;
  std::vector<ContactSpring> contact_history;  ///< sorted by (body_i, body_j, sphere_i, sphere_j)
  std::vector<WallSpring> wall_history;        ///< sorted by (body, sphere, wall)
  bool forces_current = false;  ///< bodies' force/torque belong to this state (a checkpoint has them)
  std::int64_t step = 0;
  double time = 0.0;  ///< in the clock unit of PHYSICS.md §1 (rho = a = 1, kn = 2e5)
  std::mt19937_64 rng{0};
};

}  // namespace superdem
