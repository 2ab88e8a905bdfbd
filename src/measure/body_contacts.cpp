#include "measure/body_contacts.hpp"

#include <algorithm>
#include <map>
#include <utility>

#include "io/error.hpp"

namespace superdem {

namespace {

nlohmann::json vec_json(const Vec3& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

/// Accumulators of one body pair, in the lower slot's frame of reference.
struct PairSums {
  int sphere_contacts = 0;
  Vec3 force = Vec3::Zero();
  Vec3 by_force = Vec3::Zero();    // Σ max(F_n, 0) n
  Vec3 by_overlap = Vec3::Zero();  // Σ max(δ, 0) n
  Vec3 unweighted = Vec3::Zero();  // Σ n
  Vec3 branch = Vec3::Zero();
};

Vec3 mean_normal(const PairSums& s) {
  // The first non-zero sum of the cascade of the header; the branch only if every normal cancels.
  for (const Vec3* sum : {&s.by_force, &s.by_overlap, &s.unweighted}) {
    const double norm = sum->norm();
    if (norm > 0.0) return *sum / norm;
  }
  const double b = s.branch.norm();
  return b > 0.0 ? Vec3(s.branch / b) : Vec3::UnitX();
}

}  // namespace

BodyContacts group_body_contacts(const std::vector<ContactRecord>& contacts) {
  std::map<std::pair<int, int>, PairSums> sums;
  BodyContacts out;
  for (const ContactRecord& r : contacts) {
    if (r.body_j < 0) {
      ++out.wall_sphere_contacts;
      continue;
    }
    if (r.body_i == r.body_j)
      throw Error("contacts", "a sphere contact between two spheres of the same body " +
                                  std::to_string(r.body_i));
    const bool flip = r.body_i > r.body_j;
    const double sign = flip ? -1.0 : 1.0;
    PairSums& s = sums[flip ? std::pair{r.body_j, r.body_i} : std::pair{r.body_i, r.body_j}];
    const Vec3 n = sign * r.normal;
    ++s.sphere_contacts;
    s.force += sign * r.force;
    s.by_force += std::max(r.normal_force, 0.0) * n;
    s.by_overlap += std::max(r.overlap, 0.0) * n;
    s.unweighted += n;
    s.branch = sign * r.branch;
  }
  out.pairs.reserve(sums.size());
  for (const auto& [key, s] : sums) {
    BodyContact c;
    c.body_i = key.first;
    c.body_j = key.second;
    c.sphere_contacts = s.sphere_contacts;
    c.force = s.force;
    c.normal = mean_normal(s);
    c.normal_force = c.force.dot(c.normal);
    c.branch = s.branch;
    out.pairs.push_back(c);
    out.sphere_contacts += s.sphere_contacts;
    if (static_cast<std::size_t>(s.sphere_contacts) >= out.sphere_contacts_per_pair.size())
      out.sphere_contacts_per_pair.resize(s.sphere_contacts + 1, 0);
    ++out.sphere_contacts_per_pair[s.sphere_contacts];
  }
  return out;
}

void to_json(nlohmann::json& j, const BodyContact& c) {
  j = {{"body_i", c.body_i},
       {"body_j", c.body_j},
       {"sphere_contacts", c.sphere_contacts},
       {"force", vec_json(c.force)},
       {"normal", vec_json(c.normal)},
       {"normal_force", c.normal_force},
       {"branch", vec_json(c.branch)}};
}

void to_json(nlohmann::json& j, const BodyContacts& c) {
  const double pairs = static_cast<double>(c.pairs.size());
  j = {
      {"body_contacts", c.pairs.size()},
      {"sphere_contacts", c.sphere_contacts},
      {"wall_sphere_contacts", c.wall_sphere_contacts},
      {"mean_sphere_contacts_per_pair",
       pairs > 0 ? static_cast<double>(c.sphere_contacts) / pairs : 0.0},
      {"sphere_contacts_per_pair_histogram", c.sphere_contacts_per_pair},
      {"rule",
       "one contact per touching body pair; normal = compressive-force-weighted mean of the sphere "
       "normals (j to i); normal force = total force on i projected on it"}};
}

}  // namespace superdem
