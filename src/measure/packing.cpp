#include "measure/packing.hpp"

#include "io/error.hpp"

namespace superdem {

PackingFraction packing_fraction(const SystemState& state) {
  PackingFraction p;
  p.bodies = static_cast<std::int64_t>(state.bodies.size());
  for (int shape : state.bodies.shape) p.body_volume += state.shapes[shape].mass();
  p.box_volume = state.box.volume();
  p.phi = p.body_volume / p.box_volume;
  return p;
}

Coordination coordination(const SystemState& state, const BodyContacts& contacts,
                          RattlerRule rule) {
  if (rule.min_contacts < 0) throw Error("rattler_rule/min_contacts", "must be non-negative");
  const std::size_t n = state.bodies.size();
  Coordination c;
  c.min_contacts = rule.min_contacts;
  c.bodies = static_cast<std::int64_t>(n);
  c.contacts = static_cast<std::int64_t>(contacts.pairs.size());
  c.contacts_per_body.assign(n, 0);
  std::vector<std::vector<int>> neighbours(n);
  for (const BodyContact& p : contacts.pairs) {
    if (p.body_i < 0 || p.body_j < 0 || static_cast<std::size_t>(p.body_i) >= n ||
        static_cast<std::size_t>(p.body_j) >= n)
      throw Error("contacts", "a body contact names a body slot outside the state");
    ++c.contacts_per_body[p.body_i];
    ++c.contacts_per_body[p.body_j];
    neighbours[p.body_i].push_back(p.body_j);
    neighbours[p.body_j].push_back(p.body_i);
  }
  for (int k : c.contacts_per_body) {
    if (static_cast<std::size_t>(k) >= c.contact_number_histogram.size())
      c.contact_number_histogram.resize(k + 1, 0);
    ++c.contact_number_histogram[k];
  }

  // Peel the graph: removing a body lowers its neighbours' counts, which may make them rattlers
  // in turn. The fixed point (the (min_contacts)-core of the graph) is unique.
  std::vector<int> remaining = c.contacts_per_body;
  c.is_rattler.assign(n, 0);
  std::vector<int> queue;
  for (std::size_t b = 0; b < n; ++b)
    if (remaining[b] < rule.min_contacts) {
      c.is_rattler[b] = 1;
      queue.push_back(static_cast<int>(b));
    }
  while (!queue.empty()) {
    const int b = queue.back();
    queue.pop_back();
    for (int other : neighbours[b]) {
      if (c.is_rattler[other]) continue;
      if (--remaining[other] < rule.min_contacts) {
        c.is_rattler[other] = 1;
        queue.push_back(other);
      }
    }
  }
  for (std::size_t b = 0; b < n; ++b) c.rattlers += c.is_rattler[b];
  for (const BodyContact& p : contacts.pairs)
    if (!c.is_rattler[p.body_i] && !c.is_rattler[p.body_j]) ++c.backbone_contacts;

  if (n > 0) {
    c.z_all = 2.0 * static_cast<double>(c.contacts) / static_cast<double>(n);
    c.rattler_fraction = static_cast<double>(c.rattlers) / static_cast<double>(n);
  }
  const std::int64_t backbone = c.bodies - c.rattlers;
  if (backbone > 0)
    c.z_no_rattlers =
        2.0 * static_cast<double>(c.backbone_contacts) / static_cast<double>(backbone);
  return c;
}

void to_json(nlohmann::json& j, const PackingFraction& p) {
  j = {{"phi", p.phi},
       {"body_volume", p.body_volume},
       {"box_volume", p.box_volume},
       {"bodies", p.bodies},
       {"rule", "phi = sum of the shapes' masses (density 1: ideal volumes) / box volume"}};
}

void to_json(nlohmann::json& j, const Coordination& c) {
  j = {{"z_all", c.z_all},
       {"z_no_rattlers", c.z_no_rattlers},
       {"rattler_fraction", c.rattler_fraction},
       {"rattlers", c.rattlers},
       {"bodies", c.bodies},
       {"contacts", c.contacts},
       {"backbone_contacts", c.backbone_contacts},
       {"contact_number_histogram", c.contact_number_histogram},
       {"rattler_rule",
        {{"min_contacts", c.min_contacts},
         {"rule",
          "iteratively remove bodies with fewer than min_contacts body contacts "
          "(and their contacts) until none remain below"}}}};
}

}  // namespace superdem
