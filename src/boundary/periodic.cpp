#include "boundary/periodic.hpp"

#include <limits>

namespace superdem {

namespace {

/// Wraps the bodies [begin, end) that are outside, body by body; returns whether one crossed y.
bool wrap_bodies(const Box& box, Bodies& bodies, std::size_t begin, std::size_t end) {
  bool crossed_y = false;
  // The box in locals: a body's writes cannot alias them, so they stay in registers.
  const Vec3 lo = box.lo, length = box.length;
  const Vec3 hi(lo.x() + length.x(), lo.y() + length.y(), lo.z() + length.z());
  const double tilt = box.tilt_xy, tilt_rate = box.tilt_xy_rate;
  const bool periodic_x = box.periodic[0], periodic_y = box.periodic[1], periodic_z = box.periodic[2];
  for (std::size_t b = begin; b < end; ++b) {
    Vec3& x = bodies.position[b];
    // Almost every body is inside: one test of all axes before the loops below.
    const bool out_x = periodic_x && (x.x() < lo.x() || x.x() >= hi.x());
    const bool out_y = periodic_y && (x.y() < lo.y() || x.y() >= hi.y());
    const bool out_z = periodic_z && (x.z() < lo.z() || x.z() >= hi.z());
    if (!(out_x || out_y || out_z)) continue;
    crossed_y |= out_y;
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
  return crossed_y;
}

}  // namespace

bool wrap_into_box(const Box& box, Bodies& bodies, std::size_t count) {
  const std::size_t n = count < bodies.size() ? count : bodies.size();
  // Almost every body is inside: blocks of 64 bodies (192 doubles of the flat array) are
  // first tested at once against the box's bounds repeated 64 times (minus and plus infinity
  // along an axis that is not periodic), by whole vectors, and only a block with a body outside
  // is visited body by body. (Blocks of eight spent most of their time in each block's
  // reduction of its verdicts to one branch: 1.1 us for 2048 bodies.)
  constexpr std::size_t group = 64, width = 3 * group;
  alignas(64) double lower[width], upper[width];
  for (std::size_t k = 0; k < width; ++k) {
    const int a = static_cast<int>(k % 3);
    lower[k] = box.periodic[a] ? box.lo(a) : -std::numeric_limits<double>::infinity();
    upper[k] = box.periodic[a] ? box.lo(a) + box.length(a) : std::numeric_limits<double>::infinity();
  }
  const double* x = bodies.position.data()->data();
  bool crossed_y = false;
  std::size_t begin = 0;
  for (; begin + group <= n; begin += group) {
    const double* block = x + 3 * begin;
    int outside = 0;
    for (std::size_t k = 0; k < width; ++k) outside |= (block[k] < lower[k]) | (block[k] >= upper[k]);
    if (outside) crossed_y |= wrap_bodies(box, bodies, begin, begin + group);
  }
  crossed_y |= wrap_bodies(box, bodies, begin, n);
  return crossed_y;
}

}  // namespace superdem
