#pragma once
/// The local structures of the study's Fig. 3, taken from a real packing: the most typical
/// face-face pair, edge-face pair and face-face-face triple, found with the library's contact
/// detection (Simulation::contacts), body contacts (measure/body_contacts), contact topology
/// (measure/contact_topology) and g(r) (measure/radial_distribution).
///
/// The selection rule ("most typical"), for a class C of candidates:
///  - candidates: face-face and edge-face are body contacts of that topology class; a
///    face-face-face triple is a chain i - j - k of two face-face contacts sharing body j
///    (i < k). Each candidate has a separation d (pair: |X_i - X_j|; triple: the outer distance
///    |X_i - X_k|, both minimum image) and a relative orientation w (the disorientation of the two
///    bodies, the smallest rotation angle taking one to the other modulo the 24 proper rotations
///    of the cube; a triple takes the mean over its two contacts);
///  - the class's g(r) peak r_C: the maximum of the class's partial g(r) (its candidates'
///    separations histogrammed on the g(r) bins and normalised as g is, so the class's partial
///    g functions of the contacts add up to the contact part of g), smoothed by a [1 2 1]/4
///    running mean; ties to the smaller r;
///  - score = |d - r_C| / s_d + |w - median w| / s_w, with s_d and s_w the interquartile ranges
///    of d and w over the class (at least one bin width and 1 degree); the candidate with the
///    lowest score is the most typical, ties to the lowest body ids.
/// Why: "typical" must mean the separation at which the class shows up in g(r) (the study puts
/// each image at its r on the g(r) axis) and an ordinary relative orientation for that class,
/// not an outlier; the interquartile ranges make the two terms commensurate without a tuning
/// constant.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "measure/body_contacts.hpp"
#include "measure/contact_topology.hpp"
#include "state/system_state.hpp"

namespace superdem::render {

enum class StructureKind { face_face, edge_face, face_face_face };

/// `face-face`, `edge-face`, `face-face-face`; throws superdem::Error naming `--kind` otherwise.
StructureKind structure_kind(const std::string& name);
const char* to_string(StructureKind kind);

struct StructureChoice {
  StructureKind kind = StructureKind::face_face;
  std::vector<int> bodies;         ///< body slots: a pair (i, j), or a chain (i, j, k) with j in the middle
  std::vector<Vec3> positions;     ///< their centres, unwrapped around the first body (minimum image)
  std::vector<Vec3> normals;       ///< unit contact normal of each contact (pair: j to i; chain: j to i, k to j)
  double separation = 0.0;         ///< d of the chosen candidate, in a
  double disorientation_deg = 0.0; ///< w of the chosen candidate
  double peak_r = 0.0;             ///< r_C, in a
  double median_disorientation_deg = 0.0;
  double separation_iqr = 0.0, disorientation_iqr_deg = 0.0;
  double score = 0.0;
  std::int64_t candidates = 0;     ///< size of the class
  double g_peak_r = 0.0;           ///< the first maximum of the total g(r), for reference
  std::vector<double> r, partial_g;  ///< the class's smoothed partial g(r) on the g(r) bins
};

/// The smallest rotation angle, in degrees, between two cube-symmetric bodies' orientations.
double cube_disorientation_deg(const Quat& a, const Quat& b);

/// Throws superdem::Error if the class has no candidate (naming the counts found) or the box is
/// too small for the g(r) range (r_max = min(5 a, half the shortest periodic length)).
StructureChoice find_structure(const SystemState& state, const BodyContacts& contacts,
                               const ContactTopology& topology, StructureKind kind);

void to_json(nlohmann::json& j, const StructureChoice& c);

}  // namespace superdem::render
