#pragma once
/// Body-body contacts from sphere-sphere contacts (PHYSICS.md §6: "any number of sphere contacts
/// between two bodies is one contact").
///
/// Guarantees:
///  - every touching sphere pair of two different bodies (ContactRecord with body_j >= 0) belongs
///    to exactly one BodyContact, keyed by the unordered pair of body slots; wall contacts
///    (body_j < 0) are counted and otherwise skipped;
///  - a BodyContact is stated from the lower slot's side: body_i < body_j, `force` is the total
///    force on body_i (minus the force on body_j, Newton's third law pair by pair), `normal`
///    and `branch` point from j to i; records given from the other side are flipped;
///  - `pairs` is sorted by (body_i, body_j), so the result does not depend on record order.
///
/// The pair's contact normal is the force-weighted mean of its sphere normals,
/// n = Σ w_k n_k / |Σ w_k n_k| with w_k = max(F_n,k, 0), the compressive normal force of sphere
/// contact k (a slightly attractive sphere contact at the end of a collision, possible with
/// the dashpot, gets no weight). If every weight is zero (e.g. records built without forces)
/// the overlaps are the weights, and if those vanish too the normals are averaged unweighted.
/// The pair's normal force is the total force projected on that normal, F_n = F·n (> 0 when
/// the bodies push each other apart); it is the f of P(f).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "dynamics/force_pass.hpp"
#include "math/vec.hpp"

namespace superdem {

/// One pair of touching bodies.
struct BodyContact {
  int body_i = 0;              ///< body slot, the lower of the two
  int body_j = 0;              ///< body slot, > body_i
  int sphere_contacts = 0;     ///< touching sphere pairs between the two bodies
  Vec3 force = Vec3::Zero();   ///< total contact force on body_i, reduced units
  Vec3 normal = Vec3::Zero();  ///< unit mean contact normal, from j to i
  double normal_force = 0.0;   ///< force · normal, reduced units (> 0 compressive)
  Vec3 branch = Vec3::Zero();  ///< X_i - X_j (minimum image), in a
};

struct BodyContacts {
  std::vector<BodyContact> pairs;  ///< sorted by (body_i, body_j)
  /// [k] = number of body pairs with exactly k sphere contacts ([0] is always 0).
  std::vector<std::int64_t> sphere_contacts_per_pair;
  std::int64_t sphere_contacts = 0;       ///< body-body sphere contacts (sum over pairs)
  std::int64_t wall_sphere_contacts = 0;  ///< sphere-wall contacts, skipped
};

/// Groups sphere contacts into body contacts. Throws superdem::Error on a record whose two
/// sides are the same body.
BodyContacts group_body_contacts(const std::vector<ContactRecord>& contacts);

void to_json(nlohmann::json& j, const BodyContact& c);
/// The summary (counts and the sphere-contacts-per-pair distribution), not the pair list: the
/// list is `nlohmann::json(contacts.pairs)` when wanted.
void to_json(nlohmann::json& j, const BodyContacts& c);

}  // namespace superdem
