#pragma once
/// Isotropic compression of a periodic packing to a mechanically stable state at a target
/// pressure (PHYSICS.md §5). The protocol drives the box and owns the stopping rule; it has no
/// physics of its own. It searches the box size by secant steps, each probe judged at rest:
///  1. compress: the box shrinks at `compression_rate` (strain rate of L) with a viscous drag,
///     by `stage_strain` in ln L per stage: fast, so that cube-like bodies have no time to
///     order (slow servo compression orders them: ../shared/anchors/lammps/README.md); while
///     P_c stays below a tenth of the target (a gas) the stages follow each other directly;
///  2. relax: box fixed, drag on, until the kinetic energy is below `quiet_fraction` of the
///     elastic energy (or `relax_time` has passed). The contact pressure P_c (the virial: the
///     collisions of a gas also make pressure, which is not jamming) of two probes gives the
///     next box size by a secant step toward the target, at most one stage;
///  3. hold: within `tolerance` of the target, the box stays fixed with the drag *off* for
///     `hold_time` (drag can make an unjammed packing look static); the state is done when P_c
///     is still within the tolerance, the kinetic energy is below `kinetic_fraction` of the
///     elastic energy and the largest net force on a body below `force_fraction` of the mean
///     contact force; otherwise the search goes on from the pressure it found.
/// Pressures are in kn/a (dimensionless, as the study quotes them).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>
#include <string>

#include "dynamics/simulation.hpp"

namespace superdem {

struct PackingSettings {
  double target_pressure = 1e-5;   ///< P a / kn
  double tolerance = 0.05;         ///< relative, on the contact pressure
  double compression_rate = 0.05;  ///< |d ln L / dt| while the box moves, per unit time
  double stage_strain = 0.005;     ///< ln L per compression stage before the upper bracket is found
  double drag_time = 0.1;          ///< viscous drag time while compressing and relaxing
  double relax_time = 2.0;         ///< longest relaxation of one probe, in time units
  double quiet_fraction = 1e-3;    ///< a probe is at rest when KE <= this x elastic energy
  double hold_time = 2.0;          ///< the drag-off test, in time units
  double kinetic_fraction = 1e-3;  ///< KE / elastic energy at the end, at most
  double force_fraction = 1e-2;    ///< max |net force| / mean |contact normal force| at the end, at most
  std::int64_t measure_every = 20; ///< steps between measurements
  double max_time = 1e4;           ///< give up (an error) after this simulated time
};

enum class PackingPhase { compress, relax, hold, done };

class PackingProtocol {
 public:
  explicit PackingProtocol(PackingSettings settings) : settings_(settings) {}

  /// Advances the simulation by `measure_every` steps under the protocol; true when done.
  bool advance(Simulation& sim);

  PackingPhase phase() const { return phase_; }
  std::string phase_name() const;
  double contact_pressure() const { return pressure_; }  ///< last measured, in kn/a
  std::int64_t probes() const { return probes_; }
  const PackingSettings& settings() const { return settings_; }

  /// Protocol state for checkpoints, and its inverse.
  nlohmann::json state_json() const;
  void restore(const nlohmann::json& state);
  /// The stopping audit of the final state (every criterion with its measured value).
  const nlohmann::json& audit_json() const { return audit_; }

 private:
  void start(PackingPhase phase, const Simulation& sim);
  void choose_next_box(const Simulation& sim);
  bool judge(const Simulation& sim);
  PackingSettings settings_;
  PackingPhase phase_ = PackingPhase::compress;
  double pressure_ = 0.0;
  double phase_started_ = 0.0;             ///< simulated time
  double target_log_length_ = 0.0;         ///< ln L the box moves to in `compress`
  bool target_set_ = false;
  std::optional<std::pair<double, double>> previous_;  ///< (ln L, P_c) of the previous probe at rest
  std::int64_t probes_ = 0;
  nlohmann::json audit_ = nlohmann::json::object();
};

/// Reads the "protocol" object of a case ({"type": "packing", ...}); errors name the path.
PackingSettings read_packing_settings(const nlohmann::json& object, const std::string& path);

}  // namespace superdem
