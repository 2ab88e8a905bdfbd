#include "measure/contact_topology.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "io/error.hpp"

namespace superdem {

namespace {

double degrees_of_cos(double c) {
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

/// The signed body axis (±e_k) nearest to a body-frame direction.
Vec3 nearest_face_axis(const Vec3& u) {
  int k = 0;
  u.cwiseAbs().maxCoeff(&k);
  return u(k) >= 0.0 ? Vec3(Vec3::Unit(k)) : Vec3(-Vec3::Unit(k));
}

/// Fixed-width 5° bins of the face–face tilts, 0 to 45° (a face–face tilt cannot exceed
/// twice the face cone; the last bin takes anything beyond).
std::vector<std::int64_t> tilt_histogram(const std::vector<double>& tilts) {
  std::vector<std::int64_t> h(9, 0);
  for (double t : tilts)
    if (!std::isnan(t)) ++h[std::min<std::size_t>(8, static_cast<std::size_t>(t / 5.0))];
  return h;
}

}  // namespace

const char* to_string(SurfaceElement e) {
  switch (e) {
    case SurfaceElement::face:
      return "face";
    case SurfaceElement::edge:
      return "edge";
    case SurfaceElement::corner:
      return "corner";
  }
  return "?";
}

const char* to_string(ContactTopologyClass c) {
  switch (c) {
    case ContactTopologyClass::face_face:
      return "face_face";
    case ContactTopologyClass::edge_face:
      return "edge_face";
    case ContactTopologyClass::corner_face:
      return "corner_face";
    case ContactTopologyClass::edge_edge:
      return "edge_edge";
    case ContactTopologyClass::corner_edge:
      return "corner_edge";
    case ContactTopologyClass::corner_corner:
      return "corner_corner";
  }
  return "?";
}

CubeDirectionAngles cube_direction_angles(const Vec3& body_direction) {
  const double norm = body_direction.norm();
  if (!(norm > 0.0)) throw Error("contact_topology", "a zero contact normal");
  std::array<double, 3> a{std::abs(body_direction.x()) / norm, std::abs(body_direction.y()) / norm,
                          std::abs(body_direction.z()) / norm};
  std::sort(a.begin(), a.end(), std::greater<>());
  // The nearest member of each family maximises the dot product: the signed permutation that
  // lines the largest components up with its non-zero entries.
  return {degrees_of_cos(a[0]), degrees_of_cos((a[0] + a[1]) / std::numbers::sqrt2),
          degrees_of_cos((a[0] + a[1] + a[2]) / std::numbers::sqrt3)};
}

SurfaceElement classify_side(const Vec3& body_frame_outward_normal,
                             const TopologyThresholds& thresholds) {
  const CubeDirectionAngles angles = cube_direction_angles(body_frame_outward_normal);
  if (angles.to_face <= thresholds.face_angle_deg) return SurfaceElement::face;
  return angles.to_edge <= angles.to_corner ? SurfaceElement::edge : SurfaceElement::corner;
}

ContactTopologyClass classify_pair(SurfaceElement a, SurfaceElement b) {
  if (static_cast<int>(a) > static_cast<int>(b)) std::swap(a, b);
  using E = SurfaceElement;
  using C = ContactTopologyClass;
  if (a == E::face)
    return b == E::face ? C::face_face : b == E::edge ? C::edge_face : C::corner_face;
  if (a == E::edge) return b == E::edge ? C::edge_edge : C::corner_edge;
  return C::corner_corner;
}

ContactTopology contact_topology(const SystemState& state, const BodyContacts& contacts,
                                 TopologyThresholds thresholds) {
  const std::size_t n = state.bodies.size();
  ContactTopology t;
  t.thresholds = thresholds;
  t.bodies = static_cast<std::int64_t>(n);
  std::vector<char> touched(n, 0), face_face(n, 0);
  t.pair_class.reserve(contacts.pairs.size());
  t.face_axis_tilt_deg.reserve(contacts.pairs.size());
  for (const BodyContact& p : contacts.pairs) {
    if (p.body_i < 0 || p.body_j < 0 || static_cast<std::size_t>(p.body_i) >= n ||
        static_cast<std::size_t>(p.body_j) >= n)
      throw Error("contacts", "a body contact names a body slot outside the state");
    const Vec3 u_i = state.bodies.orientation[p.body_i].conjugate() * (-p.normal);
    const Vec3 u_j = state.bodies.orientation[p.body_j].conjugate() * p.normal;
    const ContactTopologyClass c =
        classify_pair(classify_side(u_i, thresholds), classify_side(u_j, thresholds));
    t.pair_class.push_back(c);
    double tilt = std::numeric_limits<double>::quiet_NaN();
    if (c == ContactTopologyClass::face_face) {
      const Vec3 axis_i = state.bodies.orientation[p.body_i] * nearest_face_axis(u_i);
      const Vec3 axis_j = state.bodies.orientation[p.body_j] * nearest_face_axis(u_j);
      tilt = degrees_of_cos(-axis_i.dot(axis_j));
    }
    t.face_axis_tilt_deg.push_back(tilt);
    ++t.counts[static_cast<int>(c)];
    touched[p.body_i] = touched[p.body_j] = 1;
    if (c == ContactTopologyClass::face_face) face_face[p.body_i] = face_face[p.body_j] = 1;
  }
  t.contacts = static_cast<std::int64_t>(contacts.pairs.size());
  for (std::size_t b = 0; b < n; ++b) {
    t.bodies_with_contacts += touched[b];
    t.bodies_with_face_face += face_face[b];
  }
  if (n > 0)
    t.face_face_body_fraction =
        static_cast<double>(t.bodies_with_face_face) / static_cast<double>(n);
  if (t.bodies_with_contacts > 0)
    t.face_face_fraction_of_contacting =
        static_cast<double>(t.bodies_with_face_face) / static_cast<double>(t.bodies_with_contacts);
  return t;
}

void to_json(nlohmann::json& j, const ContactTopology& t) {
  nlohmann::json counts = nlohmann::json::object();
  for (int c = 0; c < contact_topology_classes; ++c)
    counts[to_string(static_cast<ContactTopologyClass>(c))] = t.counts[c];
  counts["other"] =
      t.count(ContactTopologyClass::corner_edge) + t.count(ContactTopologyClass::corner_corner);
  double tilt_sum = 0.0;
  for (double a : t.face_axis_tilt_deg)
    if (!std::isnan(a)) tilt_sum += a;
  const std::int64_t face_face = t.count(ContactTopologyClass::face_face);
  j = {{"contacts", t.contacts},
       {"face_face_mean_tilt_deg", face_face > 0 ? tilt_sum / static_cast<double>(face_face) : 0.0},
       {"face_face_tilt_histogram_5deg", tilt_histogram(t.face_axis_tilt_deg)},
       {"counts", counts},
       {"bodies", t.bodies},
       {"bodies_with_contacts", t.bodies_with_contacts},
       {"bodies_with_face_face", t.bodies_with_face_face},
       {"face_face_body_fraction", t.face_face_body_fraction},
       {"face_face_fraction_of_contacting", t.face_face_fraction_of_contacting},
       {"thresholds",
        {{"face_angle_deg", t.thresholds.face_angle_deg},
         {"rule",
          "per side, body-frame outward normal (i: -n, j: +n): face if within "
          "face_angle_deg of <100>, else edge if at least as close to <110> as "
          "to <111>, else corner"}}}};
}

}  // namespace superdem
