#pragma once
/// Contact topology of cube-like bodies (PHYSICS.md §6; the study's Fig. 3 inset): each body
/// contact is face–face, edge–face, corner–face, edge–edge, corner–edge or corner–corner,
/// from its contact normal seen in each body's frame.
///
/// Guarantees:
///  - every body contact gets exactly one class (the rule below partitions all directions);
///  - the classification is invariant under the 48 symmetries of the cube in either body frame
///    and under a common rotation of the lab frame;
///  - the class does not depend on which body is called i (classes are unordered pairs).
///
/// Rule. The pair's mean normal n points from j to i (body_contacts.hpp), so body i's outward
/// normal at the contact is -n and body j's is +n; each is taken to its body frame,
/// u = R(q)^T (±n). With a1 >= a2 >= a3 the sorted |u_k|, the angles to the nearest
/// ⟨100⟩, ⟨110⟩, ⟨111⟩ directions are acos(a1), acos((a1 + a2)/√2), acos((a1 + a2 + a3)/√3).
/// A side is a face if its angle to ⟨100⟩ is at most `face_angle_deg` (20°); otherwise an
/// edge if it is at least as close to ⟨110⟩ as to ⟨111⟩, else a corner.
///
/// Why 20°. A superball's outward normal at (x, y, z) is ∝ (|x|^{s-1}, ...) with signs, so in
/// a section through a face the normal leans θ off the face axis where the lateral position is
/// t = |y/x| = (tan θ)^{1/(s-1)}: a 20° cone reaches t = 0.82 for s = 6 and 0.75 for s = 4.5,
/// i.e. the central, flat part of the face up to where it starts to round into the edge. On the
/// ideal surface (area-weighted, Monte Carlo) the face class covers 74% (s = 6), 65% (s = 4.5),
/// 46% (s = 3) and 18% (s = 2) of the area, edges 24/31/44/53% and corners 2/4/10/29%: the
/// classes mean something for s >= 4.5 (the cube-like shapes), little for s <= 3.
/// The cone stays inside the ⟨100⟩ Voronoi cell (22.5° to the face–edge midpoint, 27.4° to the
/// face–corner one), so the remaining, rounded strips go to edges and corners by proximity.
/// The cone must also absorb the clump's bumps: a clump's face is a few spheres (surface error
/// up to 0.05 a), and two *aligned* clumps touching face to face at random lateral offsets
/// (|Δy|, |Δz| < a) have mean normals up to 10° (s6_f0.95, s6_f0.9633) and 13° (s4.5_f0.95,
/// s4.5_f0.9674) off the face axis (300 placements each; 99th percentiles 9–13°). 20° keeps
/// all of them face–face with a margin; as a consequence, faces tilted against each other by
/// up to about 20° also count as face–face (a tilt of α moves the normal by about α on the
/// tilted body). The cone cannot tell those apart, so for every face–face contact the exact
/// relative tilt of the two faces is reported too (`face_axis_tilt_deg`: the angle between
/// body i's face axis nearest -n and minus body j's face axis nearest +n, from the
/// orientations alone), and the analysis may tighten the definition with it.
/// Valid for shapes whose body frame is the cube frame (true of every cube-symmetric clump:
/// make_shape keeps the file frame when the inertia is isotropic).
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "measure/body_contacts.hpp"
#include "state/system_state.hpp"

namespace superdem {

enum class SurfaceElement { face, edge, corner };

/// Unordered pairs of surface elements.
enum class ContactTopologyClass {
  face_face,
  edge_face,
  corner_face,
  edge_edge,
  corner_edge,
  corner_corner
};
inline constexpr int contact_topology_classes = 6;

const char* to_string(SurfaceElement e);
const char* to_string(ContactTopologyClass c);

struct TopologyThresholds {
  double face_angle_deg = 20.0;  ///< a side within this angle of a ⟨100⟩ axis is a face
};

/// Angles, in degrees, between a body-frame direction (need not be unit) and the nearest
/// ⟨100⟩, ⟨110⟩ and ⟨111⟩ directions.
struct CubeDirectionAngles {
  double to_face = 0.0;
  double to_edge = 0.0;
  double to_corner = 0.0;
};
CubeDirectionAngles cube_direction_angles(const Vec3& body_direction);

SurfaceElement classify_side(const Vec3& body_frame_outward_normal,
                             const TopologyThresholds& thresholds = {});
ContactTopologyClass classify_pair(SurfaceElement a, SurfaceElement b);

struct ContactTopology {
  TopologyThresholds thresholds;
  std::int64_t contacts = 0;                                    ///< body contacts classified
  std::array<std::int64_t, contact_topology_classes> counts{};  ///< indexed by ContactTopologyClass
  std::vector<ContactTopologyClass> pair_class;                 ///< per BodyContacts::pairs entry
  /// Per BodyContacts::pairs entry: for face–face contacts the angle, in degrees, between the two
  /// facing face axes (0 for parallel faces); NaN for the other classes.
  std::vector<double> face_axis_tilt_deg;
  std::int64_t bodies = 0;                        ///< N
  std::int64_t bodies_with_contacts = 0;          ///< bodies with >= 1 body contact
  std::int64_t bodies_with_face_face = 0;         ///< bodies with >= 1 face–face contact
  double face_face_body_fraction = 0.0;           ///< bodies_with_face_face / N (Fig. 3 inset)
  double face_face_fraction_of_contacting = 0.0;  ///< bodies_with_face_face / bodies_with_contacts

  std::int64_t count(ContactTopologyClass c) const { return counts[static_cast<int>(c)]; }
};

ContactTopology contact_topology(const SystemState& state, const BodyContacts& contacts,
                                 TopologyThresholds thresholds = {});

void to_json(nlohmann::json& j, const ContactTopology& t);

}  // namespace superdem
