#include "boundary/periodic.hpp"

namespace superdem {

void wrap_into_box(const Box& box, Bodies& bodies, std::size_t count) {
  const std::size_t n = count < bodies.size() ? count : bodies.size();
  for (std::size_t b = 0; b < n; ++b) {
    Vec3& x = bodies.position[b];
    if (box.periodic[1]) {
      const double hi = box.lo.y() + box.length.y();
      while (x.y() >= hi) {
        x.y() -= box.length.y();
        x.x() -= box.tilt_xy;
        bodies.velocity[b].x() -= box.tilt_xy_rate;
        bodies.image[b].y() += 1;
      }
      while (x.y() < box.lo.y()) {
        x.y() += box.length.y();
        x.x() += box.tilt_xy;
        bodies.velocity[b].x() += box.tilt_xy_rate;
        bodies.image[b].y() -= 1;
      }
    }
    for (int axis : {0, 2}) {
      if (!box.periodic[axis]) continue;
      const double hi = box.lo(axis) + box.length(axis);
      while (x(axis) >= hi) {
        x(axis) -= box.length(axis);
        bodies.image[b](axis) += 1;
      }
      while (x(axis) < box.lo(axis)) {
        x(axis) += box.length(axis);
        bodies.image[b](axis) -= 1;
      }
    }
  }
}

}  // namespace superdem
