#include <gtest/gtest.h>

#include <numbers>

#include "geometry/shape.hpp"
#include "io/error.hpp"
#include "../support.hpp"

using namespace superdem;

TEST(Shape, OneSphereMassPropertiesAreExact) {
  const Shape s = make_sphere_shape("ball", 1.5);
  const double m = 4.0 / 3.0 * std::numbers::pi * 1.5 * 1.5 * 1.5;
  EXPECT_DOUBLE_EQ(s.mass(), m);
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(s.inertia()(k), 0.4 * m * 1.5 * 1.5);
  EXPECT_TRUE(s.isotropic);
  EXPECT_DOUBLE_EQ(s.bounding_radius, 1.5);
  ASSERT_EQ(s.contact_spheres.size(), 1u);
}

TEST(Shape, NonDiagonalInertiaIsRotatedToPrincipalFrame) {
  // Two spheres along the (1,1,0) diagonal; inertia tensor of point masses (not diagonal).
  const Vec3 d = Vec3(1, 1, 0).normalized();
  SphereList spheres{{d, 0.5}, {-d, 0.5}};
  Mat3 inertia = Mat3::Zero();
  for (const Sphere& s : spheres) inertia += (s.centre.squaredNorm() * Mat3::Identity() - s.centre * s.centre.transpose());
  inertia += 0.01 * Mat3::Identity();
  const Shape shape = make_shape("dumbbell", spheres, 2.0, Vec3::Zero(), inertia, "test");
  // In the principal frame the spheres lie on one body axis, and the inertia is diagonal.
  const Vec3 c = shape.spheres[0].centre;
  const int nonzero = (c.cwiseAbs().array() > 1e-12).count();
  EXPECT_EQ(nonzero, 1);
  EXPECT_NEAR(shape.inertia().minCoeff(), 0.01, 1e-12);
  // The recorded rotation maps the file frame to the principal frame.
  EXPECT_LT((shape.body_from_file * spheres[0].centre - shape.spheres[0].centre).norm(), 1e-12);
}

TEST(Shape, SphereInsideAnotherIsBuried) {
  SphereList spheres{{Vec3::Zero(), 1.0}, {Vec3(0.2, 0, 0), 0.5}, {Vec3(0.9, 0, 0), 0.4}};
  const std::vector<int> exposed = exposed_spheres(spheres, burial_margin);
  // The middle sphere lies inside the big one; the third pokes out.
  EXPECT_EQ(exposed, (std::vector<int>{0, 2}));
}

TEST(Shape, AnchorClumpsHaveNoBuriedSpheres) {
  // The anchors' README states each grid sphere keeps at least 1.2% of its surface exposed.
  const Shape s3 = scenes::anchor_clump("superball_s3");
  EXPECT_EQ(s3.spheres.size(), 69u);
  EXPECT_EQ(s3.contact_spheres.size(), 69u);
  EXPECT_TRUE(s3.isotropic);
  EXPECT_NEAR(s3.mass(), 5.69658354, 1e-12);
}

TEST(Shape, RejectsUnphysicalInput) {
  EXPECT_THROW(make_shape("x", {}, 1.0, Vec3::Zero(), Mat3::Identity(), "t"), Error);
  EXPECT_THROW(make_shape("x", {{Vec3::Zero(), -1.0}}, 1.0, Vec3::Zero(), Mat3::Identity(), "t"), Error);
  EXPECT_THROW(make_shape("x", {{Vec3::Zero(), 1.0}}, 0.0, Vec3::Zero(), Mat3::Identity(), "t"), Error);
  const Mat3 bad = Vec3(1.0, 1.0, 5.0).asDiagonal();  // violates I1 + I2 >= I3
  EXPECT_THROW(make_shape("x", {{Vec3::Zero(), 1.0}}, 1.0, Vec3::Zero(), bad, "t"), Error);
}
