#pragma once
/// A simulation case (`superdem run case.json`): JSON -> validated, typed configuration, and
/// the initial SystemState it describes. Every key is checked; errors name the JSON path.
/// The schema is documented in README.md ("Case files").
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/guard.hpp"
#include "dynamics/simulation.hpp"
#include "state/system_state.hpp"

namespace superdem {

struct BodyGroup {
  int shape = 0;           ///< index into CaseConfig::shapes
  std::int64_t count = 0;
};

struct CaseConfig {
  std::string name;
  std::vector<Shape> shapes;
  std::vector<BodyGroup> groups;          ///< random placement (when no start file)
  std::optional<std::string> start_file;  ///< body states file (anchors format), one shape
  Box box;
  bool box_from_start_file = false;       ///< the start file's header gives the box
  std::optional<double> packing_fraction; ///< sets a cubic box from the bodies' ideal volumes
  bool walls_x = false;                   ///< flat walls at both x faces (x not periodic)
  SimulationSettings settings;
  double dt_over_contact_time = 0.02;     ///< used when dt is not given: dt = t_c / 50
  std::int64_t steps = 0;                 ///< the run length; with a protocol, the most steps it may take
  bool steps_given = false;               ///< "steps" or "duration" was in the case
  /// The protocol that drives the run (resolved, every default filled in; null: a plain run of
  /// `steps` steps). {"type": "packing", ...}: protocols/packing.hpp.
  nlohmann::json protocol;
  std::uint64_t seed = 1;
  std::int64_t log_interval = 1000;
  double initial_speed = 0.0;             ///< rms speed per velocity component of the random start
  double initial_spin = 0.0;              ///< rms angular velocity per component of the random start
  std::int64_t checkpoint_every_steps = 0;   ///< 0: only on signals and at the end
  double checkpoint_every_minutes = 30.0;    ///< wall-clock interval (0: off)
  int checkpoint_keep = 2;                   ///< verified checkpoints kept
  std::int64_t snapshot_every_steps = 0;     ///< 0: no snapshots
  bool snapshot_contacts = false;
  /// The runtime guard (dynamics/guard.hpp): on by default in serial runs; "guard": {"every_steps",
  /// "overlap_fraction", "energy_growth", "enabled"}. Monitoring, not physics: not in the digest.
  bool guard_enabled = true;
  GuardSettings guard;
  nlohmann::json resolved;                ///< the case with every default filled in
};

/// Digest of what defines a case's physics and start: the resolved case without its run
/// length and output schedules, so a run may be extended but never resumed by another case.
std::string case_digest(const CaseConfig& config);

/// Reads and validates a case; relative file names are taken from `base_dir`.
CaseConfig read_case(const nlohmann::json& json, const std::string& base_dir);

/// The contact time of the lightest pair of bodies (PHYSICS.md §3), for the default dt.
double lightest_pair_contact_time(const CaseConfig& config);

/// The initial state: bodies from the start file, or placed at random without overlap (bounding
/// spheres apart) with uniformly random orientations and Gaussian velocities of zero mean.
SystemState initial_state(const CaseConfig& config);

/// Sum of the bodies' ideal volumes (rho = 1: their masses).
double total_body_volume(const SystemState& state);

}  // namespace superdem
