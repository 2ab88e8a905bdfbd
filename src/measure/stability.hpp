#pragma once
/// Mechanical-stability audit of a packing, for the packing protocol's stopping rule
/// (PHYSICS.md §5: kinetic energy per body and net force/torque per body below thresholds).
///
/// Guarantees:
///  - kinetic energy per body is E_k = M v²/2 + L·ω/2 with ω = R diag(1/I) R^T L (L in the
///    space frame, I the principal moments of the body's shape), exactly the integrator's
///    kinetic energy split by body; reported as the mean (total / N) and the maximum;
///  - net force and torque are |Bodies::force| and |Bodies::torque|, i.e. of the last force
///    evaluation (contacts, walls and gravity); `forces_current` says whether they belong to
///    this state (SystemState::forces_current) — the audit is meaningless when it is false;
///  - the force scale is <F_n>, the mean normal force over body–body contacts
///    (body_contacts.hpp), and the torque scale is <F_n> ℓ with ℓ the mean bounding radius of
///    the bodies (about 1.4 a for s = 6): a body whose contacts all carry the mean force
///    but do not balance has a ratio of order one, a balanced body a ratio near zero.
/// With no body contact (or <F_n> <= 0) the ratios are NaN (null in JSON).
#include <cstdint>
#include <nlohmann/json.hpp>

#include "measure/body_contacts.hpp"
#include "state/system_state.hpp"

namespace superdem {

struct StabilityAudit {
  std::int64_t bodies = 0;
  bool forces_current = false;           ///< Bodies::force/torque belong to this state
  double kinetic_energy_per_body = 0.0;  ///< total kinetic energy / N, reduced units
  double max_kinetic_energy = 0.0;       ///< largest kinetic energy of one body
  double translational_per_body = 0.0;   ///< translational part of the mean
  double rotational_per_body = 0.0;      ///< rotational part of the mean
  double mean_contact_force = 0.0;       ///< <F_n> over body-body contacts, reduced units
  double torque_length = 0.0;            ///< ℓ: mean bounding radius, in a
  double max_net_force = 0.0, mean_net_force = 0.0;        ///< |F_i|, reduced units
  double max_net_torque = 0.0, mean_net_torque = 0.0;      ///< |T_i|, reduced units
  double max_force_ratio = 0.0, mean_force_ratio = 0.0;    ///< |F_i| / <F_n>
  double max_torque_ratio = 0.0, mean_torque_ratio = 0.0;  ///< |T_i| / (<F_n> ℓ)
};

StabilityAudit stability_audit(const SystemState& state, const BodyContacts& contacts);

void to_json(nlohmann::json& j, const StabilityAudit& a);

}  // namespace superdem
