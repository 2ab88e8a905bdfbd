#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "../support.hpp"
#include "dynamics/simulation.hpp"
#include "geometry/superball.hpp"
#include "io/shape_file.hpp"
#include "measure/body_contacts.hpp"
#include "measure/contact_topology.hpp"

using namespace superdem;

namespace {

constexpr double degree = std::numbers::pi / 180.0;
using C = ContactTopologyClass;


Quat about(double angle_deg, const Vec3& axis) {
  return Quat(Eigen::AngleAxisd(angle_deg * degree, axis.normalized()));
}

/// The rotation turning the body diagonal (1, 1, 1)/√3 onto -x (about their common normal).
Quat corner_towards_minus_x() {
  const Vec3 d = Vec3(1, 1, 1).normalized();
  return Quat(Eigen::AngleAxisd(std::acos(-d.x()), d.cross(-Vec3::UnitX()).normalized()));
}

/// Two clumps: A at the origin with orientation qa, B on the +x side with orientation qb and
/// lateral offset (y, z), moved in along x until its spheres first touch A's (exactly: the
/// largest x at which some sphere pair is at distance r_a + r_b), then by `overlap` more.
/// Returns the state rotated as a whole by `lab`.
SystemState touching_pair(const Shape& shape, const Quat& qa, const Quat& qb, double y, double z,
                          double overlap = 1e-3, const Quat& lab = Quat::Identity()) {
  double touch = -1e9;
  for (int a : shape.contact_spheres)
    for (int b : shape.contact_spheres) {
      const Vec3 pa = qa * shape.spheres[a].centre, pb = qb * shape.spheres[b].centre;
      const double reach = shape.spheres[a].radius + shape.spheres[b].radius;
      const double dy = y + pb.y() - pa.y(), dz = z + pb.z() - pa.z();
      const double lateral2 = dy * dy + dz * dz;
      if (lateral2 < reach * reach)
        touch = std::max(touch, pa.x() - pb.x() + std::sqrt(reach * reach - lateral2));
    }
  SystemState s = scenes::open_state({shape});
  s.bodies.add(0, 0, Vec3::Zero(), lab * qa, Vec3::Zero(), Vec3::Zero());
  s.bodies.add(1, 0, lab * Vec3(touch - overlap, y, z), lab * qb, Vec3::Zero(), Vec3::Zero());
  return s;
}

ContactTopology topology_of(const SystemState& s) {
  const BodyContacts bc = group_body_contacts(Simulation(s, SimulationSettings{}).contacts());
  return contact_topology(s, bc);
}

C class_of(const SystemState& s) {
  const ContactTopology t = topology_of(s);
  EXPECT_EQ(t.contacts, 1);
  return t.pair_class.at(0);
}

}  // namespace

TEST(MeasureTopology, AnglesToTheCubeDirections) {
  const CubeDirectionAngles face = cube_direction_angles(Vec3(0, 0, -2));
  EXPECT_NEAR(face.to_face, 0.0, 1e-6);
  EXPECT_NEAR(face.to_edge, 45.0, 1e-12);
  EXPECT_NEAR(face.to_corner, std::acos(1 / std::sqrt(3.0)) / degree, 1e-12);  // 54.74°
  const CubeDirectionAngles edge = cube_direction_angles(Vec3(0, -1, 1));
  EXPECT_NEAR(edge.to_face, 45.0, 1e-12);
  EXPECT_NEAR(edge.to_edge, 0.0, 1e-6);
  EXPECT_NEAR(edge.to_corner, std::acos(std::sqrt(2.0 / 3.0)) / degree, 1e-12);  // 35.26°
  EXPECT_NEAR(cube_direction_angles(Vec3(-1, 1, -1)).to_corner, 0.0, 1e-6);
  // 19° and 21° off a face axis, towards an edge and towards a corner.
  EXPECT_EQ(classify_side(about(19, Vec3::UnitZ()) * Vec3::UnitX()), SurfaceElement::face);
  EXPECT_EQ(classify_side(about(21, Vec3::UnitZ()) * Vec3::UnitX()), SurfaceElement::edge);
  EXPECT_EQ(classify_side(about(19, Vec3(0, 1, -1)) * Vec3::UnitX()), SurfaceElement::face);
  // The ⟨110⟩–⟨111⟩ midpoint is 17.63° from each.
  const Vec3 e110 = Vec3(1, 1, 0).normalized(), e111 = Vec3(1, 1, 1).normalized();
  const Vec3 towards = e110.cross(e111).normalized();
  EXPECT_EQ(classify_side(Eigen::AngleAxisd(17.0 * degree, towards) * e110), SurfaceElement::edge);
  EXPECT_EQ(classify_side(Eigen::AngleAxisd(18.5 * degree, towards) * e110),
            SurfaceElement::corner);
  EXPECT_EQ(classify_pair(SurfaceElement::face, SurfaceElement::edge), C::edge_face);
  EXPECT_EQ(classify_pair(SurfaceElement::edge, SurfaceElement::face), C::edge_face);
  EXPECT_EQ(classify_pair(SurfaceElement::corner, SurfaceElement::edge), C::corner_edge);
}

TEST(MeasureTopology, AlignedClumpsTouchFaceToFaceAtAnyOffset) {
  const Shape s6 = scenes::builder_clump("s6_f0.95", 6.0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> lateral(-0.9, 0.9);
  for (int k = 0; k < 6; ++k) {
    const ContactTopology t = topology_of(
        touching_pair(s6, Quat::Identity(), Quat::Identity(), lateral(rng), lateral(rng)));
    ASSERT_EQ(t.contacts, 1);
    EXPECT_EQ(t.pair_class[0], C::face_face);
    EXPECT_NEAR(t.face_axis_tilt_deg[0], 0.0, 1e-6);
    EXPECT_EQ(t.bodies_with_face_face, 2);
    EXPECT_DOUBLE_EQ(t.face_face_body_fraction, 1.0);
  }
}

TEST(MeasureTopology, EdgeAndCornerOnAFace) {
  const Shape s6 = scenes::builder_clump("s6_f0.95", 6.0);
  // B turned 45° about z shows A its edge; turned so a body diagonal points at A, its corner.
  const Quat edge = about(45, Vec3::UnitZ());
  const Quat corner = corner_towards_minus_x();
  EXPECT_EQ(class_of(touching_pair(s6, Quat::Identity(), edge, 0.0, 0.0)), C::edge_face);
  EXPECT_EQ(class_of(touching_pair(s6, Quat::Identity(), edge, 0.3, -0.4)), C::edge_face);
  EXPECT_EQ(class_of(touching_pair(s6, Quat::Identity(), corner, 0.0, 0.0)), C::corner_face);
  EXPECT_EQ(
      class_of(touching_pair(s6, Quat::Identity(), about(50, Vec3::UnitX()) * corner, 0.2, 0.1)),
      C::corner_face);
  // The face body may be either slot: B's face on A's edge.
  EXPECT_EQ(class_of(touching_pair(s6, about(45, Vec3::UnitY()), Quat::Identity(), 0.0, 0.0)),
            C::edge_face);
  // Edge on edge (parallel and crossed), corner on corner.
  EXPECT_EQ(class_of(touching_pair(s6, edge, edge, 0.0, 0.0)), C::edge_edge);
  EXPECT_EQ(class_of(touching_pair(s6, edge, about(90, Vec3::UnitX()) * edge, 0.0, 0.0)),
            C::edge_edge);
  EXPECT_EQ(class_of(touching_pair(s6, corner.conjugate(), corner, 0.0, 0.0)), C::corner_corner);
  EXPECT_EQ(class_of(touching_pair(s6, edge, corner, 0.0, 0.0)), C::corner_edge);
}

TEST(MeasureTopology, TiltedFacesAreFaceFaceUntilTheCone) {
  const Shape s6 = scenes::builder_clump("s6_f0.95", 6.0);
  for (double tilt : {3.0, 8.0, 12.0}) {
    const ContactTopology t =
        topology_of(touching_pair(s6, Quat::Identity(), about(tilt, Vec3::UnitZ()), 0.0, 0.0));
    ASSERT_EQ(t.contacts, 1);
    EXPECT_EQ(t.pair_class[0], C::face_face) << tilt;
    EXPECT_NEAR(t.face_axis_tilt_deg[0], tilt, 1e-9);
  }
  for (double tilt : {28.0, 35.0})
    EXPECT_EQ(class_of(touching_pair(s6, Quat::Identity(), about(tilt, Vec3::UnitZ()), 0.0, 0.0)),
              C::edge_face)
        << tilt;
}

TEST(MeasureTopology, ClassesDoNotDependOnTheLabFrame) {
  const Shape s6 = scenes::builder_clump("s6_f0.95", 6.0);
  const Quat lab = Quat(0.3, -0.5, 0.7, 0.2).normalized();
  const Quat edge = about(45, Vec3::UnitZ());
  const Quat corner = corner_towards_minus_x();
  for (const Quat& qb : {Quat::Identity(), edge, corner}) {
    EXPECT_EQ(class_of(touching_pair(s6, Quat::Identity(), qb, 0.1, 0.2, 1e-3, lab)),
              class_of(touching_pair(s6, Quat::Identity(), qb, 0.1, 0.2)));
  }
}

TEST(MeasureTopology, FractionOfBodiesWithAFaceFaceContact) {
  // Hand-built: bodies 0-1 face to face along x, 1-2 with 2's edge on 1's face, body 3 alone
  // (no contact), body 4 face to face with 2 through a face of 2 (2 turned 45° about z
  // shows faces along ±(1, ±1, 0)/√2).
  SystemState s;
  s.shapes = {make_sphere_shape("stand-in", 1.0)};
  const Quat turned = about(45, Vec3::UnitZ());
  const std::vector<Quat> q{Quat::Identity(), Quat::Identity(), turned, Quat::Identity(), turned};
  for (int b = 0; b < 5; ++b)
    s.bodies.add(b, 0, Vec3::Constant(3.0 * b), q[b], Vec3::Zero(), Vec3::Zero());
  auto pair = [](int i, int j, const Vec3& normal) {
    BodyContact c;
    c.body_i = i;
    c.body_j = j;
    c.sphere_contacts = 1;
    c.normal = normal.normalized();
    c.normal_force = 1.0;
    return c;
  };
  BodyContacts bc;
  bc.pairs = {pair(0, 1, -Vec3::UnitX()), pair(1, 2, -Vec3::UnitX()), pair(2, 4, Vec3(-1, -1, 0))};
  const ContactTopology t = contact_topology(s, bc);
  EXPECT_EQ(t.pair_class, (std::vector<C>{C::face_face, C::edge_face, C::face_face}));
  EXPECT_EQ(t.count(C::face_face), 2);
  EXPECT_EQ(t.count(C::edge_face), 1);
  EXPECT_EQ(t.bodies_with_contacts, 4);
  EXPECT_EQ(t.bodies_with_face_face, 4);  // 0, 1, 2, 4
  EXPECT_DOUBLE_EQ(t.face_face_body_fraction, 4.0 / 5.0);
  EXPECT_DOUBLE_EQ(t.face_face_fraction_of_contacting, 1.0);
  EXPECT_TRUE(std::isnan(t.face_axis_tilt_deg[1]));
  const nlohmann::json j = t;
  EXPECT_EQ(j["counts"]["face_face"].get<int>(), 2);
  EXPECT_EQ(j["counts"]["other"].get<int>(), 0);
  EXPECT_EQ(j["thresholds"]["face_angle_deg"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(j["face_face_body_fraction"].get<double>(), 0.8);
}
