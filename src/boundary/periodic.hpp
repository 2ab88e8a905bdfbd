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

/// The box's periodic images, with its inverse lengths computed once: the image count is
/// nearbyint(d / L), taken as d * (1 / L), so a loop over many pairs needs no division. (The two
/// can differ only where d / L is within a rounding of a half-integer, i.e. at half the box,
/// beyond every contact reach.)
class PeriodicImages {
 public:
  explicit PeriodicImages(const Box& box)
      : length_(box.length), inverse_(1.0 / box.length.x(), 1.0 / box.length.y(), 1.0 / box.length.z()),
        tilt_(box.tilt_xy), tilt_rate_(box.tilt_xy_rate), periodic_(box.periodic) {}

  Vec3 minimum_image(const Vec3& d) const { return one_lane<false>(d); }
  /// The same on N vectors at once, lane l being (x[l], y[l], z[l]); each axis's test is
  /// outside its loop over the lanes.
  template <int N>
  void minimum_image(double (&x)[N], double (&y)[N], double (&z)[N]) const {
    if (periodic_[1]) {
#pragma GCC ivdep
      for (int l = 0; l < N; ++l) {
        const double ny = std::nearbyint(y[l] * inverse_.y());
        y[l] -= ny * length_.y();
        x[l] -= ny * tilt_;
      }
    }
    if (periodic_[0]) {
#pragma GCC ivdep
      for (int l = 0; l < N; ++l) x[l] -= std::nearbyint(x[l] * inverse_.x()) * length_.x();
    }
    if (periodic_[2]) {
#pragma GCC ivdep
      for (int l = 0; l < N; ++l) z[l] -= std::nearbyint(z[l] * inverse_.z()) * length_.z();
    }
  }

  /// Whether every axis is periodic; then minimum_image_periodic(d) is minimum_image(d), bit for
  /// bit, without its three tests (a loop over pairs runs branch-free).
  bool all_periodic() const { return periodic_[0] && periodic_[1] && periodic_[2]; }
  Vec3 minimum_image_periodic(const Vec3& d) const { return one_lane<true>(d); }
  /// The same on N vectors at once: the arithmetic of minimum_image in one loop without tests,
  /// which the compiler evaluates as vectors. (Kept apart from minimum_image's: written as one
  /// template with it, with the tests in one loop or per axis, the row scan of find_touching
  /// ran about a fifth slower in interleaved runs.)
  template <int N>
  void minimum_image_periodic(double (&x)[N], double (&y)[N], double (&z)[N]) const {
#pragma GCC ivdep
    for (int l = 0; l < N; ++l) {
      const double ny = std::nearbyint(y[l] * inverse_.y());
      y[l] -= ny * length_.y();
      x[l] -= ny * tilt_;
      x[l] -= std::nearbyint(x[l] * inverse_.x()) * length_.x();
      z[l] -= std::nearbyint(z[l] * inverse_.z()) * length_.z();
    }
  }

  /// Number of +y images between the raw difference and its minimum image (for the velocity
  /// jump across a sheared boundary: the +y image moves at tilt_xy_rate in x).
  double y_image_shift(const Vec3& d) const { return y_shift(d.y()); }

  /// The x velocity jump of the minimum image of the raw difference d (Lees-Edwards).
  double image_velocity_jump(const Vec3& d) const { return y_shift(d.y()) * tilt_rate_; }
  /// The same for N raw differences at once, given their y components.
  template <int N>
  void image_velocity_jump(const double (&y)[N], double (&jump)[N]) const {
#pragma GCC ivdep
    for (int l = 0; l < N; ++l) jump[l] = y_shift(y[l]) * tilt_rate_;
  }

 private:
  /// One vector through the lane form (minimum_image_periodic's when AllPeriodic).
  template <bool AllPeriodic>
  Vec3 one_lane(const Vec3& d) const {
    double x[1] = {d.x()}, y[1] = {d.y()}, z[1] = {d.z()};
    if constexpr (AllPeriodic) {
      minimum_image_periodic(x, y, z);
    } else {
      minimum_image(x, y, z);
    }
    return {x[0], y[0], z[0]};
  }
  double y_shift(double y) const { return periodic_[1] ? -std::nearbyint(y * inverse_.y()) : 0.0; }

  Vec3 length_, inverse_;
  double tilt_, tilt_rate_;
  decltype(Box::periodic) periodic_;
};

inline Vec3 minimum_image(const Box& box, const Vec3& d) { return PeriodicImages(box).minimum_image(d); }

inline double y_image_shift(const Box& box, const Vec3& d) { return PeriodicImages(box).y_image_shift(d); }

/// The xy tilt brought within half the box's x length: the same images (a +y image shifted by
/// tilt + k Lx is the one shifted by tilt, k x images along), so what searches them may take it.
/// A shear run's tilt grows without bound (tilt_xy_rate); the list's cell search follows the
/// tilt, and the tilt as it is would widen it until every pair is compared.
inline double tilt_within_half_box(const Box& box) {
  return box.tilt_xy - std::nearbyint(box.tilt_xy / box.length.x()) * box.length.x();
}

/// A body's centre with its periodic wraps undone (image counters times the box, the tilt with
/// each +y image): what moved since an earlier unwrapped position.
inline Vec3 unwrapped_position(const Box& box, const Bodies& bodies, std::size_t b) {
  const Eigen::Vector3i& n = bodies.image[b];
  Vec3 x = bodies.position[b];
  x.x() += n.x() * box.length.x() + n.y() * box.tilt_xy;
  x.y() += n.y() * box.length.y();
  x.z() += n.z() * box.length.z();
  return x;
}

/// The box with the xy tilt a list was built at, for the rebuild test's unwrapped positions.
/// A pair's separation (i to an image of j) changes by the two bodies' moves unwrapped at a
/// fixed tilt, plus k (tilt - built_tilt) along x with |k| <= 1 for a pair within reach (the
/// pair's y wraps): so the test adds |tilt - built_tilt| once. Unwrapped at the current tilt,
/// each body's move would carry image.y (tilt - built_tilt) instead, which a pair's images
/// cancel only in part: the bound was then loose where image.y is nonzero, and could fall short
/// where two neighbours' image.y differ by 2 or more.
inline Box box_at_built_tilt(const Box& box, double built_tilt) {
  Box b = box;
  b.tilt_xy = built_tilt;
  return b;
}

/// Wraps body centres back into the box; updates the image counters. With a tilt, a body that
/// crosses y also gets the velocity jump of its new image (Lees-Edwards). Every body, or the
/// first `count` slots (the parallel engine's owned bodies). Returns whether a body crossed y
/// (its move unwrapped at another tilt than the current one then jumps: MoveBound).
bool wrap_into_box(const Box& box, Bodies& bodies, std::size_t count = static_cast<std::size_t>(-1));

}  // namespace superdem
