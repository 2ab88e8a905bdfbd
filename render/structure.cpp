#include "structure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "io/error.hpp"
#include "measure/radial_distribution.hpp"

namespace superdem::render {
namespace {

constexpr double bin_width_a = 0.05;  ///< g(r) resolution: a tenth of the face-face to edge-face shift
constexpr double r_max_a = 5.0;       ///< beyond the face-face-face chain's outer distance (about 4 a)

struct Candidate {
  std::vector<int> bodies;
  std::vector<int> contacts;  ///< indices into BodyContacts::pairs
  double d = 0, w = 0;
};

/// The 24 proper rotations of the cube: signed permutation matrices of determinant +1.
const std::vector<Mat3>& cube_rotations() {
  static const std::vector<Mat3> rotations = [] {
    std::vector<Mat3> out;
    int perm[3] = {0, 1, 2};
    do {
      for (int signs = 0; signs < 8; ++signs) {
        Mat3 g = Mat3::Zero();
        for (int r = 0; r < 3; ++r) g(r, perm[r]) = (signs >> r) & 1 ? -1.0 : 1.0;
        if (g.determinant() > 0) out.push_back(g);
      }
    } while (std::next_permutation(perm, perm + 3));
    return out;
  }();
  return rotations;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double x = q * static_cast<double>(v.size() - 1);
  const std::size_t k = static_cast<std::size_t>(std::floor(x));
  if (k + 1 >= v.size()) return v.back();
  return v[k] + (x - static_cast<double>(k)) * (v[k + 1] - v[k]);
}

Vec3 minimum_image(Vec3 d, const Box& box) {
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a]) d[a] -= box.length[a] * std::round(d[a] / box.length[a]);
  return d;
}

}  // namespace

StructureKind structure_kind(const std::string& name) {
  if (name == "face-face") return StructureKind::face_face;
  if (name == "edge-face") return StructureKind::edge_face;
  if (name == "face-face-face") return StructureKind::face_face_face;
  throw Error("--kind", "`" + name + "` is not face-face, edge-face or face-face-face");
}

const char* to_string(StructureKind kind) {
  switch (kind) {
    case StructureKind::face_face:
      return "face-face";
    case StructureKind::edge_face:
      return "edge-face";
    case StructureKind::face_face_face:
      return "face-face-face";
  }
  return "?";
}

double cube_disorientation_deg(const Quat& a, const Quat& b) {
  const Mat3 r = a.toRotationMatrix().transpose() * b.toRotationMatrix();
  double best = -1.0;  // the largest trace, i.e. the smallest angle
  for (const Mat3& g : cube_rotations()) best = std::max(best, (g * r).trace());
  return std::acos(std::clamp((best - 1.0) / 2.0, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

StructureChoice find_structure(const SystemState& state, const BodyContacts& contacts,
                               const ContactTopology& topology, StructureKind kind) {
  if (topology.pair_class.size() != contacts.pairs.size())
    throw Error("structure", "the topology does not belong to these contacts");
  const Bodies& b = state.bodies;
  auto separation = [&](int i, int j) { return minimum_image(b.position[i] - b.position[j], state.box).norm(); };
  auto disorientation = [&](int i, int j) { return cube_disorientation_deg(b.orientation[i], b.orientation[j]); };
  const ContactTopologyClass wanted =
      kind == StructureKind::edge_face ? ContactTopologyClass::edge_face : ContactTopologyClass::face_face;

  std::vector<Candidate> candidates;
  if (kind != StructureKind::face_face_face) {
    for (std::size_t p = 0; p < contacts.pairs.size(); ++p) {
      if (topology.pair_class[p] != wanted) continue;
      const BodyContact& c = contacts.pairs[p];
      candidates.push_back({{c.body_i, c.body_j}, {static_cast<int>(p)}, separation(c.body_i, c.body_j),
                            disorientation(c.body_i, c.body_j)});
    }
  } else {
    std::vector<std::vector<int>> incident(b.size());
    for (std::size_t p = 0; p < contacts.pairs.size(); ++p)
      if (topology.pair_class[p] == ContactTopologyClass::face_face) {
        incident[contacts.pairs[p].body_i].push_back(static_cast<int>(p));
        incident[contacts.pairs[p].body_j].push_back(static_cast<int>(p));
      }
    for (std::size_t m = 0; m < b.size(); ++m)
      for (std::size_t x = 0; x < incident[m].size(); ++x)
        for (std::size_t y = x + 1; y < incident[m].size(); ++y) {
          int p = incident[m][x], q = incident[m][y];
          auto other = [&](int pair) {
            const BodyContact& c = contacts.pairs[pair];
            return c.body_i == static_cast<int>(m) ? c.body_j : c.body_i;
          };
          int i = other(p), k = other(q);
          if (i > k) std::swap(i, k), std::swap(p, q);
          const int mid = static_cast<int>(m);
          const Vec3 outer = minimum_image(b.position[i] - b.position[mid], state.box) -
                             minimum_image(b.position[k] - b.position[mid], state.box);
          candidates.push_back({{i, mid, k}, {p, q}, outer.norm(), 0.5 * (disorientation(i, mid) + disorientation(mid, k))});
        }
  }
  if (candidates.empty()) {
    std::string found;
    for (int c = 0; c < contact_topology_classes; ++c)
      found += fmt::format("{}{} {}", c ? ", " : "", topology.counts[c], to_string(static_cast<ContactTopologyClass>(c)));
    throw Error("structure", fmt::format("no {} {} in this packing ({} body contacts: {})", to_string(kind),
                                         kind == StructureKind::face_face_face ? "chain" : "contact",
                                         contacts.pairs.size(), found));
  }

  double shortest = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a)
    if (state.box.periodic[a]) shortest = std::min(shortest, state.box.length[a]);
  const double r_max = std::min(r_max_a, 0.5 * shortest);
  RadialDistributionOptions options;
  options.r_max = r_max;
  options.bins = std::max(1, static_cast<int>(std::lround(r_max / bin_width_a)));
  const RadialDistribution g = radial_distribution(state, options);

  // The class's partial g(r), normalised as g is: n_k / [N (N - 1) / 2 * dV_k / V].
  const double n = static_cast<double>(g.bodies);
  const double volume = n / g.number_density;
  std::vector<double> partial(g.r.size(), 0.0);
  for (const Candidate& c : candidates) {
    const auto k = static_cast<std::size_t>(c.d / g.bin_width);
    if (k < partial.size()) partial[k] += 1.0;
  }
  for (std::size_t k = 0; k < partial.size(); ++k) {
    const double r0 = k * g.bin_width, r1 = (k + 1) * g.bin_width;
    const double shell = 4.0 * std::numbers::pi * (r1 * r1 * r1 - r0 * r0 * r0) / 3.0;
    partial[k] /= 0.5 * n * (n - 1.0) * shell / volume;
  }
  std::vector<double> smooth(partial.size(), 0.0);
  for (std::size_t k = 0; k < partial.size(); ++k) {
    const double left = k > 0 ? partial[k - 1] : 0.0, right = k + 1 < partial.size() ? partial[k + 1] : 0.0;
    smooth[k] = 0.25 * left + 0.5 * partial[k] + 0.25 * right;
  }
  StructureChoice out;
  out.kind = kind;
  out.candidates = static_cast<std::int64_t>(candidates.size());
  out.r = g.r;
  out.partial_g = smooth;
  const std::size_t peak = static_cast<std::size_t>(std::max_element(smooth.begin(), smooth.end()) - smooth.begin());
  // All candidates beyond r_max (never in a packing): the median separation stands in.
  std::vector<double> ds, ws;
  for (const Candidate& c : candidates) ds.push_back(c.d), ws.push_back(c.w);
  out.peak_r = smooth[peak] > 0 ? g.r[peak] : quantile(ds, 0.5);
  out.g_peak_r = g.r[static_cast<std::size_t>(std::max_element(g.g.begin(), g.g.end()) - g.g.begin())];
  out.median_disorientation_deg = quantile(ws, 0.5);
  out.separation_iqr = quantile(ds, 0.75) - quantile(ds, 0.25);
  out.disorientation_iqr_deg = quantile(ws, 0.75) - quantile(ws, 0.25);
  const double s_d = std::max(out.separation_iqr, g.bin_width);
  const double s_w = std::max(out.disorientation_iqr_deg, 1.0);
  const Candidate* best = nullptr;
  double best_score = std::numeric_limits<double>::infinity();
  std::vector<std::int64_t> best_ids;
  for (const Candidate& c : candidates) {
    const double score = std::abs(c.d - out.peak_r) / s_d + std::abs(c.w - out.median_disorientation_deg) / s_w;
    std::vector<std::int64_t> ids;
    for (int body : c.bodies) ids.push_back(b.id[body]);
    if (score < best_score || (score == best_score && ids < best_ids)) best = &c, best_score = score, best_ids = ids;
  }
  out.bodies = best->bodies;
  out.separation = best->d;
  out.disorientation_deg = best->w;
  out.score = best_score;
  const Vec3 origin = b.position[out.bodies[0]];
  for (int body : out.bodies) out.positions.push_back(origin + minimum_image(b.position[body] - origin, state.box));
  for (int p : best->contacts) out.normals.push_back(contacts.pairs[p].normal);
  return out;
}

void to_json(nlohmann::json& j, const StructureChoice& c) {
  std::vector<std::vector<double>> positions, normals;
  for (const Vec3& p : c.positions) positions.push_back({p.x(), p.y(), p.z()});
  for (const Vec3& n : c.normals) normals.push_back({n.x(), n.y(), n.z()});
  j = {{"kind", to_string(c.kind)},
       {"body_slots", c.bodies},
       {"positions", positions},
       {"contact_normals", normals},
       {"separation", c.separation},
       {"disorientation_deg", c.disorientation_deg},
       {"class_peak_r", c.peak_r},
       {"class_median_disorientation_deg", c.median_disorientation_deg},
       {"class_separation_iqr", c.separation_iqr},
       {"class_disorientation_iqr_deg", c.disorientation_iqr_deg},
       {"score", c.score},
       {"candidates", c.candidates},
       {"g_peak_r", c.g_peak_r},
       {"rule",
        "min |d - r_C|/IQR(d) + |w - median w|/IQR(w); r_C: maximum of the class's partial g(r) "
        "([1 2 1]/4 smoothed, 0.05 a bins); w: cube disorientation (triple: mean of its two contacts)"}};
}

}  // namespace superdem::render
