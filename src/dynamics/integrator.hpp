#pragma once
/// Steps 1, 2 and 7 of the loop: velocity Verlet for the centres of mass and a symplectic,
/// time-reversible splitting for the rotation (NO_SQUISH: Miller, Eleftheriou, Pattnaik,
/// Ndirango, Newns and Martyna, J. Chem. Phys. 116, 8649 (2002), Eq. 23 with the free-rotor
/// sequence R3(h/2) R2(h/2) R1(h) R2(h/2) R3(h/2) in the body frame).
///
/// Guarantees: the space-frame angular momentum is untouched by the drift (a free rotor
/// conserves it exactly); each sub-rotation is exact, so q stays a unit quaternion to
/// rounding (renormalised once per drift); bodies with equal principal moments rotate by the
/// exact exponential map, exp(omega dt), with no splitting error.
#include <cstdint>
#include <vector>

#include "state/system_state.hpp"

namespace superdem {

/// How the orientation advances.
enum class RotationScheme {
  no_squish,        ///< symplectic splitting (default)
  explicit_euler,   ///< q += dt/2 (0, omega) q, renormalised: first order, not symplectic (for the stability chart)
  richardson,       ///< LAMMPS fix rigid's Richardson iteration (Kamberaj et al. 2005), for one-to-one comparisons
};

/// Every body, or the first `count` slots (the parallel engine keeps its owned bodies first).
inline constexpr std::size_t all_bodies = static_cast<std::size_t>(-1);

/// v += h F / M and L += h T for every body (or the first `count`); or, given `only`, for
/// those slots (the only bodies with a nonzero force or torque: ForcedBodies), by the same
/// arithmetic.
void kick(Bodies& bodies, const std::vector<Shape>& shapes, double h, std::size_t count = all_bodies,
          const std::vector<std::int32_t>* only = nullptr);

/// x += dt v and the orientation by the rotation scheme (every body, or the first `count`).
/// Returns the largest coordinate move, max |dt v_k| over the bodies' velocity components (for
/// MoveBound; NaN components are skipped, as the rebuild test's own maxima skip them).
double drift(Bodies& bodies, const std::vector<Shape>& shapes, double dt, RotationScheme scheme,
           std::size_t count = all_bodies);

/// One free-rotor step of a single body (exposed for tests).
Quat rotate_free(const Shape& shape, const Quat& q, const Vec3& angular_momentum, double dt,
                 RotationScheme scheme);

/// Translational and rotational kinetic energy of all bodies.
struct KineticEnergy {
  double translational = 0.0;
  double rotational = 0.0;
  double total() const { return translational + rotational; }
};
KineticEnergy kinetic_energy(const Bodies& bodies, const std::vector<Shape>& shapes, std::size_t count = all_bodies);

}  // namespace superdem
