#pragma once
/// Periodic geometry of the box: minimum image and wrapping, for an orthogonal box with an
/// optional xy tilt (LAMMPS convention: the +y image is shifted by tilt_xy in x).
///
/// Guarantee: minimum_image(d) returns d + n_x Lx + n_y (tilt, Ly) + n_z Lz for integers n, with
/// each periodic component reduced to [-L/2, L/2] (x after the y reduction). It is the true
/// nearest image whenever the contact reach is below half of every periodic length, which the
/// simulation asserts at start-up.
#include <cmath>

#include "math/vec.hpp"
#include "state/system_state.hpp"

namespace superdem {

inline Vec3 minimum_image(const Box& box, Vec3 d) {
  if (box.periodic[1]) {
    const double ny = std::nearbyint(d.y() / box.length.y());
    d.y() -= ny * box.length.y();
    d.x() -= ny * box.tilt_xy;
  }
  if (box.periodic[0]) d.x() -= std::nearbyint(d.x() / box.length.x()) * box.length.x();
  if (box.periodic[2]) d.z() -= std::nearbyint(d.z() / box.length.z()) * box.length.z();
  return d;
}

/// Number of +y images between the raw difference and its minimum image (for the velocity
/// jump across a sheared boundary: the +y image moves at tilt_xy_rate in x).
inline double y_image_shift(const Box& box, const Vec3& d) {
  return box.periodic[1] ? -std::nearbyint(d.y() / box.length.y()) : 0.0;
}

/// Wraps body centres back into the box; updates the image counters. With a tilt, a body that
/// crosses y also gets the velocity jump of its new image (Lees-Edwards). Every body, or the
/// first `count` slots (the parallel engine's owned bodies).
void wrap_into_box(const Box& box, Bodies& bodies, std::size_t count = static_cast<std::size_t>(-1));

}  // namespace superdem
