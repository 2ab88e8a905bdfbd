#include "measure/stability.hpp"

#include <algorithm>
#include <limits>

namespace superdem {

StabilityAudit stability_audit(const SystemState& state, const BodyContacts& contacts) {
  const Bodies& b = state.bodies;
  const std::size_t n = b.size();
  StabilityAudit a;
  a.bodies = static_cast<std::int64_t>(n);
  a.forces_current = state.forces_current;
  double translational = 0.0, rotational = 0.0, force_sum = 0.0, torque_sum = 0.0, reach = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Shape& shape = state.shapes[b.shape[k]];
    const Mat3 r = b.orientation[k].toRotationMatrix();
    const Vec3 l_body = r.transpose() * b.angular_momentum[k];
    const double e_t = 0.5 * shape.mass() * b.velocity[k].squaredNorm();
    const double e_r = 0.5 * l_body.dot(l_body.cwiseQuotient(shape.inertia()));
    translational += e_t;
    rotational += e_r;
    a.max_kinetic_energy = std::max(a.max_kinetic_energy, e_t + e_r);
    const double f = b.force[k].norm(), t = b.torque[k].norm();
    force_sum += f;
    torque_sum += t;
    a.max_net_force = std::max(a.max_net_force, f);
    a.max_net_torque = std::max(a.max_net_torque, t);
    reach += shape.bounding_radius;
  }
  if (n > 0) {
    const double nn = static_cast<double>(n);
    a.translational_per_body = translational / nn;
    a.rotational_per_body = rotational / nn;
    a.kinetic_energy_per_body = (translational + rotational) / nn;
    a.mean_net_force = force_sum / nn;
    a.mean_net_torque = torque_sum / nn;
    a.torque_length = reach / nn;
  }
  double normal_sum = 0.0;
  for (const BodyContact& c : contacts.pairs) normal_sum += c.normal_force;
  if (!contacts.pairs.empty())
    a.mean_contact_force = normal_sum / static_cast<double>(contacts.pairs.size());
  if (a.mean_contact_force > 0.0) {
    const double torque_scale = a.mean_contact_force * a.torque_length;
    a.max_force_ratio = a.max_net_force / a.mean_contact_force;
    a.mean_force_ratio = a.mean_net_force / a.mean_contact_force;
    a.max_torque_ratio = a.max_net_torque / torque_scale;
    a.mean_torque_ratio = a.mean_net_torque / torque_scale;
  } else {
    a.max_force_ratio = a.mean_force_ratio = a.max_torque_ratio = a.mean_torque_ratio =
        std::numeric_limits<double>::quiet_NaN();
  }
  return a;
}

void to_json(nlohmann::json& j, const StabilityAudit& a) {
  j = {{"bodies", a.bodies},
       {"forces_current", a.forces_current},
       {"kinetic_energy_per_body", a.kinetic_energy_per_body},
       {"max_kinetic_energy", a.max_kinetic_energy},
       {"translational_per_body", a.translational_per_body},
       {"rotational_per_body", a.rotational_per_body},
       {"mean_contact_force", a.mean_contact_force},
       {"torque_length", a.torque_length},
       {"max_net_force", a.max_net_force},
       {"mean_net_force", a.mean_net_force},
       {"max_net_torque", a.max_net_torque},
       {"mean_net_torque", a.mean_net_torque},
       {"max_force_ratio", a.max_force_ratio},
       {"mean_force_ratio", a.mean_force_ratio},
       {"max_torque_ratio", a.max_torque_ratio},
       {"mean_torque_ratio", a.mean_torque_ratio},
       {"rule",
        "ratios: |net force| / <F_n>, |net torque| / (<F_n> * mean bounding radius); "
        "<F_n> the mean body-pair normal force"}};
}

}  // namespace superdem
