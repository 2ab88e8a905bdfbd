#pragma once
/// Packing fraction and coordination of a packing (PHYSICS.md §2, §6).
///
/// Guarantees:
///  - φ = Σ_bodies V_body / V_box with V_body = Shape::mass() (density 1, so the mass is the
///    shape's ideal volume when its mass mode is `ideal`: the study's φ = N V(s) / V_box, not
///    the clump's union volume);
///  - z counts body pairs, however many sphere contacts each has: z = 2 N_c / N;
///  - the rattler rule is applied to the body-contact graph only (wall contacts never count),
///    iteratively until no remaining body has fewer than `min_contacts` contacts with other
///    remaining bodies, so the result does not depend on the removal order.
///
/// Rattler rule. A body is a rattler if it has fewer than `min_contacts` body contacts; it is
/// removed with its contacts, and the rule is applied again to the rest until it removes no one
/// (the "force-carrying backbone" of Agnolin & Roux, Phys. Rev. E 76, 061302 (2007), whose z*
/// is PHYSICS.md §8's reference). z_no_rattlers = 2 N_c(backbone) / N(backbone).
///  - Frictionless: min_contacts = d + 1 = 4. Positive normal forces can balance only if their
///    directions positively span 3-space, which needs at least d + 1 = 4 of them (3 only if
///    coplanar, 2 only if collinear: both non-generic). Kept at 4 for the non-spherical shapes
///    too, although a generic frictionless body needs d_f + 1 = 7 to block its rotations:
///    here a face-face body contact is several sphere contacts and transmits a torque, so the
///    number of body contacts does not count constraints (Jiao, Stillinger & Torquato,
///    Phys. Rev. E 81, 041304 (2010) find frictionless superballs hypostatic, Z < 12).
///  - Frictional: min_contacts = 2. One contact can never be balanced; with friction two can
///    (the chord between the two contact points inside both Coulomb cones). This is the usual
///    choice for frictional packings (e.g. Silbert, Soft Matter 6, 2918 (2010)); the
///    mechanical argument is what fixes it here.
///    RattlerRule::for_friction(mu) picks 4 for mu = 0 and 2 otherwise.
/// A contact here is a touching body pair (some sphere overlap > 0), as in ContactTotals; in a
/// packing at rest every touching pair is compressive, so no force threshold is applied.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "measure/body_contacts.hpp"
#include "state/system_state.hpp"

namespace superdem {

struct PackingFraction {
  double phi = 0.0;          ///< Σ V_body / V_box
  double body_volume = 0.0;  ///< Σ V_body, in a^3
  double box_volume = 0.0;   ///< in a^3
  std::int64_t bodies = 0;
};

PackingFraction packing_fraction(const SystemState& state);

struct RattlerRule {
  int min_contacts = 4;  ///< bodies with fewer body contacts than this are rattlers (iteratively)

  static RattlerRule frictionless() { return {4}; }
  static RattlerRule frictional() { return {2}; }
  static RattlerRule for_friction(double mu) { return mu > 0.0 ? frictional() : frictionless(); }
};

struct Coordination {
  int min_contacts = 4;       ///< the rattler rule used
  std::int64_t bodies = 0;    ///< N
  std::int64_t contacts = 0;  ///< touching body pairs N_c
  double z_all = 0.0;         ///< 2 N_c / N
  std::int64_t rattlers = 0;
  double rattler_fraction = 0.0;       ///< rattlers / N
  std::int64_t backbone_contacts = 0;  ///< body pairs between non-rattlers
  double z_no_rattlers = 0.0;          ///< 2 backbone_contacts / (N - rattlers); 0 if all rattle
  std::vector<int> contacts_per_body;  ///< body contacts of each slot (all contacts)
  std::vector<char> is_rattler;        ///< per slot
  /// [k] = bodies with exactly k body contacts (all bodies, before removing rattlers).
  std::vector<std::int64_t> contact_number_histogram;
};

/// Coordination of the bodies of `state` from their body contacts. Throws superdem::Error if a
/// contact names a slot outside the state or min_contacts < 0.
Coordination coordination(const SystemState& state, const BodyContacts& contacts,
                          RattlerRule rule = {});

void to_json(nlohmann::json& j, const PackingFraction& p);
/// Everything but the per-body vectors.
void to_json(nlohmann::json& j, const Coordination& c);

}  // namespace superdem
