#include "neighbor/sphere_frames.hpp"

#include <algorithm>

namespace superdem {

void SphereFrames::layout(const SystemState& state) {
  const Bodies& bodies = state.bodies;
  first.assign(bodies.size() + 1, 0);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    first[b + 1] = first[b] + static_cast<int>(state.shapes[bodies.shape[b]].contact_spheres.size());
  }
  sphere_in_shape.resize(first.back());
  offset.resize(first.back());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Shape& shape = state.shapes[bodies.shape[b]];
    for (std::size_t k = 0; k < shape.contact_spheres.size(); ++k) {
      sphere_in_shape[first[b] + k] = shape.contact_spheres[k];
    }
  }
  angular_velocity.resize(bodies.size());
}

void SphereFrames::update(const SystemState& state, std::size_t begin_body, std::size_t end_body) {
  const Bodies& bodies = state.bodies;
  for (std::size_t b = begin_body; b < end_body; ++b) {
    const Shape& shape = state.shapes[bodies.shape[b]];
    const Mat3 rotation = bodies.orientation[b].toRotationMatrix();
    const int begin = first[b];
    const int count = first[b + 1] - begin;
    for (int k = 0; k < count; ++k) {
      const Sphere& s = shape.spheres[sphere_in_shape[begin + k]];
      const Vec3 d = rotation * s.centre;
      offset[begin + k] = {d.x(), d.y(), d.z(), s.radius};
    }
    angular_velocity[b] = angular_velocity_of(shape, bodies.orientation[b], bodies.angular_momentum[b]);
  }
}

void SphereFrames::update_listed(const SystemState& state, std::size_t begin_body, std::size_t end_body,
                                 const std::vector<int>& spheres) {
  const Bodies& bodies = state.bodies;
  auto it = std::lower_bound(spheres.begin(), spheres.end(), first[begin_body]);
  for (std::size_t b = begin_body; b < end_body; ++b) {
    const Shape& shape = state.shapes[bodies.shape[b]];
    angular_velocity[b] = angular_velocity_of(shape, bodies.orientation[b], bodies.angular_momentum[b]);
    if (it == spheres.end() || *it >= first[b + 1]) continue;
    const Mat3 rotation = bodies.orientation[b].toRotationMatrix();
    for (; it != spheres.end() && *it < first[b + 1]; ++it) {
      const Sphere& s = shape.spheres[sphere_in_shape[*it]];
      const Vec3 d = rotation * s.centre;
      offset[*it] = {d.x(), d.y(), d.z(), s.radius};
    }
  }
}

}  // namespace superdem
