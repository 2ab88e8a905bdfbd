#pragma once
/// A runtime guard for the time loop: every `interval` steps the run loop asks it whether the
/// state is still sound, and it keeps the last state that was, so that a failing run can stop at
/// once with one clear message after writing a checkpoint of the last good state.
///
/// What it checks, in this order (the first failure is reported):
///  1. non-finite values: position, orientation, velocity, angular momentum, force or torque of
///     any body;
///  2. a sphere-sphere (different bodies) or sphere-wall overlap deeper than `overlap_fraction`
///     of the smaller radius, from the Simulation's sphere frames and candidate list (the list
///     holds every touching pair: ContactList's guarantee);
///  3. growth of the total mechanical energy (kinetic + elastic, Simulation::observe()) beyond
///     `energy_growth` of the lowest value seen at a passing check, when the caller says no
///     energy is put in (no gravity, no shear, no moving walls; drag only takes energy out).
///
/// Guarantees: check() changes nothing in the Simulation; last_good() is sim.snapshot() taken
/// at the last passing check (or at construction/rebase), bit for bit what an uninterrupted
/// run gives at that step, so a checkpoint of it resumes exactly.
///
/// The safe time step it reports is t_c/50 (`safe_fraction`, the case files' default, where the
/// measured restitution is within 0.1% of the analytic value) of the stiffest touching pair:
/// the body pair with the largest n kn / m_eff, n its touching sphere pairs (n springs in
/// parallel), or the lightest pair's binary contact time when nothing touches; a rotation limit
/// (`max_rotation_per_step` / largest |omega|) caps it for fast spinning bodies.
#include <cstdint>
#include <optional>
#include <string>

#include "dynamics/simulation.hpp"
#include "state/system_state.hpp"

namespace superdem {

struct GuardSettings {
  std::int64_t interval = 100;  ///< steps between checks (the run loop asks due(step))
  /// Largest overlap allowed, as a fraction of the smaller of the two radii. Sound overlaps are
  /// P a / kn: 1e-3 a in the flows, 1e-5 a in the packings, 1e-3 to 1e-2 of a clump sphere's
  /// radius. The clump surface model holds to the 1% burial margin (geometry/shape.hpp): deeper,
  /// a foreign sphere reaches buried spheres that are not in the list. 10% is ten times past
  /// that, and a hundred times past the flows' overlaps: not physics that is merely
  /// inaccurate, but a step that jumped into a body (dt far too large, or a blow-up).
  double overlap_fraction = 0.1;
  /// Largest relative growth of kinetic + elastic energy over its lowest checked value when no
  /// energy is put in. At t_c/50 the velocity-Verlet energy fluctuates by about
  /// (pi/50)^2/8 = 5e-4 of the elastic energy, at t_c/10 by about 1%: 10% stops only runs that
  /// are broken, not runs that are merely coarse (exponential blow-ups pass it within a few
  /// checks; slow, first-order drifts such as explicit_euler rotation pass it later).
  double energy_growth = 0.1;
  bool energy_may_grow = false;  ///< the caller's statement: gravity, shear or moving walls put energy in
  double safe_fraction = 0.02;   ///< safe dt = safe_fraction * t_c of the stiffest pair (t_c/50)
  /// Rotation per step beyond which the rotation schemes' splitting error is no longer small
  /// (explicit_euler's energy error per step grows as (omega dt)^2; figures/stability/).
  double max_rotation_per_step = 0.01;
};

enum class GuardCheck { non_finite, overlap, energy_growth };

struct GuardViolation {
  GuardCheck kind = GuardCheck::non_finite;
  std::int64_t step = 0;            ///< step of the failing check
  std::int64_t body_id = -1;        ///< global id of the body at fault (-1: none singled out)
  std::int64_t other_body_id = -1;  ///< the other body of an overlap (-1: none, or a wall)
  std::string seen;                 ///< what was seen, in words and numbers
  double dt = 0.0;                  ///< the time step in use
  double safe_dt = 0.0;             ///< the time step that would be safe
  std::string safe_dt_basis;        ///< where safe_dt comes from
  std::int64_t last_good_step = 0;  ///< step of last_good()
  std::string message;              ///< one line: step, body, what was seen, dt and safe dt
};

/// Contact time of n parallel Hooke springs on an effective mass: pi / sqrt(n kn / m_eff -
/// beta^2), beta = gamma_n / 2 (PHYSICS.md §3); beta is dropped when it would overdamp.
double parallel_contact_time(const ContactParameters& p, int springs, double m_eff);

class RuntimeGuard {
 public:
  /// Takes the Simulation's current state as the first good state and energy reference.
  RuntimeGuard(const Simulation& sim, GuardSettings settings);

  /// Whether the run loop should call check() after reaching `step`.
  bool due(std::int64_t step) const { return step % settings_.interval == 0; }

  /// Checks the current state; on success it becomes last_good(). Changes nothing in `sim`.
  std::optional<GuardViolation> check(const Simulation& sim);

  /// The state at the last passing check (a snapshot: canonical contact history, forces current).
  const SystemState& last_good() const;

  /// Takes the current state as good and restarts the energy reference (after the caller put
  /// energy in on purpose, e.g. a protocol stage ended or the box was scaled). While
  /// settings().energy_may_grow the energy is neither computed nor kept: the first check after
  /// the caller sets it false takes the reference.
  void rebase(const Simulation& sim);

  const GuardSettings& settings() const { return settings_; }
  GuardSettings& mutable_settings() { return settings_; }

  /// True when the simulation's own settings put energy in: gravity, a shear rate, moving walls.
  static bool puts_energy_in(const Simulation& sim);

 private:
  void take_last_good(const Simulation& sim);

  GuardSettings settings_;
  /// (Taken at every passing check, but read only when one fails: its contact history is put in
  /// canonical order when last_good() is first asked for, not at every check.)
  mutable SystemState last_good_;
  mutable bool last_good_canonical_ = false;
  bool has_energy_reference_ = false;  ///< whether lowest_energy_ holds a checked value (not while energy may grow)
  double lowest_energy_ = 0.0;
  std::int64_t lowest_energy_step_ = 0;
};

}  // namespace superdem
