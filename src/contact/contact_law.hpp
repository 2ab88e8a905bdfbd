#pragma once
/// The contact law of PHYSICS.md §3 as pure functions: linear spring-dashpot normal force,
/// Cundall-Strack tangential spring with a Coulomb cap, in the exact form of LAMMPS
/// `pair gran/hooke/history` (Silbert et al., PRE 64, 051302 (2001), Eqs. 1-4), so that the
/// restitution coefficient is e = exp(-pi beta / omega_d), beta = gamma_n / 2,
/// omega_d = sqrt(kn / m_eff - beta^2), with m_eff from the two *body* masses.
///
/// Conventions: n is the unit normal pointing from body j to body i; the relative velocity is
/// v_i - v_j at the contact; the force returned acts on i (j gets its opposite). Nothing here
/// knows about bodies, lists or boxes.
#include <cmath>

#include "math/vec.hpp"

namespace superdem {

/// Where the tangential force acts and where the relative velocity is taken.
enum class LeverArm {
  contact_point,  ///< the middle of the overlap: total angular momentum is conserved exactly
  sphere_radius,  ///< LAMMPS: at distance r from each sphere's centre, along the normal
};

struct ContactParameters {
  double kn = 2e5;            ///< normal stiffness, reduced units (PHYSICS.md §1)
  double kt = 1e5;            ///< tangential stiffness
  double gamma_n = 33.5;      ///< normal damping rate (force = -m_eff gamma_n v_n)
  double gamma_t = 16.75;     ///< tangential damping rate
  double mu = 0.5;            ///< Coulomb friction coefficient
  LeverArm lever_arm = LeverArm::contact_point;
};

/// Normal force on i, including damping: kn delta n - m_eff gamma_n (v . n) n. As in LAMMPS,
/// the damping may make it slightly attractive at the end of a collision (that is what the
/// analytic e assumes).
inline double normal_force_magnitude(const ContactParameters& p, double overlap, double m_eff,
                                     double normal_velocity) {
  return p.kn * overlap - m_eff * p.gamma_n * normal_velocity;
}

/// Result of the tangential update.
struct TangentialResult {
  Vec3 force;   ///< tangential force on i
  Vec3 spring;  ///< updated spring xi, in the tangent plane
  bool sliding; ///< the Coulomb cap was reached
};

/// One step of the tangential spring: xi += v_t dt, projected onto the current tangent plane
/// (so it rotates with the contact); F_t = -kt xi - m_eff gamma_t v_t; if |F_t| > mu |F_n|,
/// F_t is scaled to mu |F_n| and xi reset to the spring that produces it (LAMMPS'
/// gran/hooke/history, including its projection without magnitude rescaling). With
/// `update` false (LAMMPS' set-up evaluation) the spring is neither advanced nor projected.
[[gnu::always_inline]] inline TangentialResult tangential_force(
    const ContactParameters& p, const Vec3& spring_old, const Vec3& tangential_velocity, const Vec3& normal,
    double m_eff, double normal_force, double dt, bool update = true) {
  Vec3 spring = spring_old;
  if (update) spring += tangential_velocity * dt;
  // Only whether |xi| is zero matters below; squared norms avoid square roots on the common,
  // sticking path (the kernel is latency-bound on them).
  const bool spring_nonzero = spring.squaredNorm() != 0.0;
  if (update) spring -= spring.dot(normal) * normal;
  const Vec3 damping = m_eff * p.gamma_t * tangential_velocity;
  Vec3 force = -(p.kt * spring + damping);
  const double force_squared = force.squaredNorm();
  const double cap = p.mu * std::abs(normal_force);
  if (force_squared > cap * cap) {
    if (spring_nonzero) {
      const double ratio = cap / std::sqrt(force_squared);
      spring = ratio * (spring + damping / p.kt) - damping / p.kt;
      force *= ratio;
    } else {
      force.setZero();
    }
    return {force, spring, true};
  }
  return {force, spring, false};
}

/// Effective mass of a pair of bodies; a wall is infinitely heavy (m_eff = m).
inline double effective_mass(double m_i, double m_j) { return m_i * m_j / (m_i + m_j); }

/// The analytic restitution coefficient of this law for a given effective mass.
inline double restitution_coefficient(const ContactParameters& p, double m_eff) {
  const double beta = 0.5 * p.gamma_n;
  const double omega_d = std::sqrt(p.kn / m_eff - beta * beta);
  return std::exp(-M_PI * beta / omega_d);
}

/// Binary contact duration pi / omega_d.
inline double contact_time(const ContactParameters& p, double m_eff) {
  const double beta = 0.5 * p.gamma_n;
  return M_PI / std::sqrt(p.kn / m_eff - beta * beta);
}

}  // namespace superdem
