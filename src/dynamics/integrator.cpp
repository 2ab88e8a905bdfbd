#include "dynamics/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "math/quaternion.hpp"

namespace superdem {

void kick(Bodies& bodies, const std::vector<Shape>& shapes, double h, std::size_t count,
          const std::vector<std::int32_t>* only) {
  const std::size_t n = std::min(count, bodies.size());
  if (only) {
    for (const std::int32_t b : *only) {
      if (static_cast<std::size_t>(b) >= n) continue;
      bodies.velocity[b] += (h * (1.0 / shapes[bodies.shape[b]].mass())) * bodies.force[b];
      bodies.angular_momentum[b] += h * bodies.torque[b];
    }
    return;
  }
  if (shapes.size() == 1) {
    // One shape: every body has the same h/m, and the arrays are flat arrays of 3n doubles
    // updated by whole vectors (the same arithmetic per component, so the same bits). The
    // per-body loop below is bound by its stores of three doubles at a time.
    const double s = h * (1.0 / shapes[0].mass());
    double* __restrict v = bodies.velocity.data()->data();
    double* __restrict l = bodies.angular_momentum.data()->data();
    const double* __restrict f = bodies.force.data()->data();
    const double* __restrict t = bodies.torque.data()->data();
    for (std::size_t k = 0; k < 3 * n; ++k) v[k] += s * f[k];
    for (std::size_t k = 0; k < 3 * n; ++k) l[k] += h * t[k];
    return;
  }
  // h/m per shape, computed as a body would (h * (1/m)): a body then costs one load, not a
  // shape's lookup and a division.
  constexpr std::size_t few = 16;
  double few_scales[few];
  std::vector<double> many_scales;
  double* scale = few_scales;
  if (shapes.size() > few) {
    many_scales.resize(shapes.size());
    scale = many_scales.data();
  }
  for (std::size_t s = 0; s < shapes.size(); ++s) scale[s] = h * (1.0 / shapes[s].mass());
  const int* shape = bodies.shape.data();
  Vec3* velocity = bodies.velocity.data();
  Vec3* angular_momentum = bodies.angular_momentum.data();
  const Vec3* force = bodies.force.data();
  const Vec3* torque = bodies.torque.data();
  for (std::size_t b = 0; b < n; ++b) {
    velocity[b] += scale[shape[b]] * force[b];
    angular_momentum[b] += h * torque[b];
  }
}

namespace {

/// Free rotation about body axis k for a time h: pi_k is conserved, the orientation turns by
/// phi = h pi_k / I_k about e_k (body frame) and the body-frame momentum by -phi.
inline void rotate_about_axis(int k, double h, const Vec3& inertia, Quat& q, Vec3& pi) {
  const double phi = h * pi(k) / inertia(k);
  Vec3 axis = Vec3::Zero();
  axis(k) = phi;
  q = q * rotation_quaternion(axis);
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const double c = std::cos(phi), s = std::sin(phi);
  const double pi_i = pi(i), pi_j = pi(j);
  pi(i) = c * pi_i + s * pi_j;
  pi(j) = -s * pi_i + c * pi_j;
}

}  // namespace

Quat rotate_free(const Shape& shape, const Quat& q, const Vec3& angular_momentum, double dt,
                 RotationScheme scheme) {
  Quat out;
  auto omega_at = [&](const Quat& at) { return angular_velocity_of(shape, at, angular_momentum); };
  auto advance = [](const Quat& base, const Vec3& omega, const Quat& at, double h) {
    const Quat dq = Quat(0.0, omega.x(), omega.y(), omega.z()) * at;  // dq/dt = (0, w) q / 2
    Quat q1(base.w() + h * dq.w(), base.x() + h * dq.x(), base.y() + h * dq.y(), base.z() + h * dq.z());
    q1.normalize();
    return q1;
  };
  if (scheme == RotationScheme::richardson) {
    // LAMMPS FixRigid::richardson with dtq = dt/2: a full step and two half steps, extrapolated.
    const double dtq = 0.5 * dt;
    const Vec3 omega = omega_at(q);
    const Quat full = advance(q, omega, q, dtq);
    Quat half = advance(q, omega, q, 0.5 * dtq);
    half = advance(half, omega_at(half), half, 0.5 * dtq);
    out = Quat(2.0 * half.w() - full.w(), 2.0 * half.x() - full.x(), 2.0 * half.y() - full.y(),
               2.0 * half.z() - full.z());
  } else if (scheme == RotationScheme::explicit_euler) {
    const Vec3 omega = omega_at(q);
    const Quat w(0.0, omega.x(), omega.y(), omega.z());
    const Quat dq = w * q;
    out = Quat(q.w() + 0.5 * dt * dq.w(), q.x() + 0.5 * dt * dq.x(), q.y() + 0.5 * dt * dq.y(),
               q.z() + 0.5 * dt * dq.z());
  } else if (shape.isotropic) {
    out = rotation_quaternion(angular_momentum * (dt / shape.inertia().x())) * q;
  } else {
    Vec3 pi = q.conjugate() * angular_momentum;
    out = q;
    const Vec3& inertia = shape.inertia();
    rotate_about_axis(2, 0.5 * dt, inertia, out, pi);
    rotate_about_axis(1, 0.5 * dt, inertia, out, pi);
    rotate_about_axis(0, dt, inertia, out, pi);
    rotate_about_axis(1, 0.5 * dt, inertia, out, pi);
    rotate_about_axis(2, 0.5 * dt, inertia, out, pi);
  }
  out.normalize();
  if (out.w() < 0.0) out.coeffs() = -out.coeffs();  // one sign per orientation: qw >= 0
  return out;
}

double drift(Bodies& bodies, const std::vector<Shape>& shapes, double dt, RotationScheme scheme, std::size_t count) {
  const std::size_t n = std::min(count, bodies.size());
  // The centres as one flat array of 3n doubles (whole vectors; the same bits as per body),
  // then the turns, unless no shape turns. Then the largest |v_k| over the same array, in 32
  // lanes: four independent vectors of maxima (one is a chain of dependent maxima, 1 us for
  // 2048 bodies), in a loop of its own (folded into the update, it kept that from vectorising).
  double* __restrict x = bodies.position.data()->data();
  const double* __restrict v = bodies.velocity.data()->data();
  for (std::size_t k = 0; k < 3 * n; ++k) x[k] += dt * v[k];
  constexpr std::size_t width = 32;
  double fastest[width] = {};
  std::size_t k = 0;
  for (; k + width <= 3 * n; k += width)
    for (std::size_t l = 0; l < width; ++l) fastest[l] = std::max(fastest[l], std::abs(v[k + l]));
  for (; k < 3 * n; ++k) fastest[0] = std::max(fastest[0], std::abs(v[k]));
  const double largest_move = std::abs(dt) * *std::max_element(fastest, fastest + width);
  if (all_orientation_free(shapes)) return largest_move;
  for (std::size_t b = 0; b < n; ++b) {
    const Shape& shape = shapes[bodies.shape[b]];
    if (shape.orientation_free) continue;
    bodies.orientation[b] = rotate_free(shape, bodies.orientation[b], bodies.angular_momentum[b], dt, scheme);
  }
  return largest_move;
}

KineticEnergy kinetic_energy(const Bodies& bodies, const std::vector<Shape>& shapes, std::size_t count) {
  KineticEnergy e;
  const std::size_t n = std::min(count, bodies.size());
  for (std::size_t b = 0; b < n; ++b) {
    const Shape& shape = shapes[bodies.shape[b]];
    e.translational += 0.5 * shape.mass() * bodies.velocity[b].squaredNorm();
    const Vec3 pi = bodies.orientation[b].conjugate() * bodies.angular_momentum[b];
    e.rotational += 0.5 * pi.cwiseProduct(pi).cwiseQuotient(shape.inertia()).sum();
  }
  return e;
}

}  // namespace superdem
