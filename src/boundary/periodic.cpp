#include "boundary/periodic.hpp"

namespace superdem {

void wrap_into_box(const Box& box, Bodies& bodies, std::size_t count) {
  const std::size_t n = count < bodies.size() ? count : bodies.size();
  // The box in locals: a body's writes cannot alias them, so they stay in registers.
  const Vec3 lo = box.lo, length = box.length;
  const Vec3 hi(lo.x() + length.x(), lo.y() + length.y(), lo.z() + length.z());
  const double tilt = box.tilt_xy, tilt_rate = box.tilt_xy_rate;
  const bool periodic_x = box.periodic[0], periodic_y = box.periodic[1], periodic_z = box.periodic[2];
  for (std::size_t b = 0; b < n; ++b) {
    Vec3& x = bodies.position[b];
    // Almost every body is inside: one test of all axes before the loops below.
    const bool out_x = periodic_x && (x.x() < lo.x() || x.x() >= hi.x());
    const bool out_y = periodic_y && (x.y() < lo.y() || x.y() >= hi.y());
    const bool out_z = periodic_z && (x.z() < lo.z() || x.z() >= hi.z());
    if (!(out_x || out_y || out_z)) continue;
    if (periodic_y) {
      while (x.y() >= hi.y()) {
        x.y() -= length.y();
        x.x() -= tilt;
        bodies.velocity[b].x() -= tilt_rate;
        bodies.image[b].y() += 1;
      }
      while (x.y() < lo.y()) {
        x.y() += length.y();
        x.x() += tilt;
        bodies.velocity[b].x() += tilt_rate;
        bodies.image[b].y() -= 1;
      }
    }
    for (int axis : {0, 2}) {
      if (!box.periodic[axis]) continue;
      while (x(axis) >= hi(axis)) {
        x(axis) -= length(axis);
        bodies.image[b](axis) += 1;
      }
      while (x(axis) < lo(axis)) {
        x(axis) += length(axis);
        bodies.image[b](axis) -= 1;
      }
    }
  }
}

}  // namespace superdem
