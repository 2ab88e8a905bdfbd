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

// The culls' groups (geometry/sphere_groups.hpp): every contact sphere in exactly one slot, with
// its body-frame centre and radius, inside its group's bounds; groups of at most the width, no
// more than twice as many as the width needs, and spatially split.
TEST(SphereGroups, HoldEveryContactSphereOnceInsideItsGroupsBall) {
  std::vector<Shape> shapes = {scenes::builder_clump("ladder/s6_n125", 6.0), scenes::builder_clump("ladder/s3_n9", 3.0),
                               scenes::anchor_clump("superball_s3"), make_sphere_shape("ball", 0.5)};
  for (const Shape& shape : shapes) {
    SCOPED_TRACE(shape.name);
    const SphereGroups& g = shape.groups;
    const int n = static_cast<int>(shape.contact_spheres.size());
    EXPECT_GE(g.groups * sphere_group_width, n);
    EXPECT_LE(g.groups, 2 * ((n + sphere_group_width - 1) / sphere_group_width));  // halving wastes at most half
    ASSERT_EQ(g.x.size(), static_cast<std::size_t>(g.groups * sphere_group_width));
    ASSERT_EQ(g.gx.size() % sphere_group_width, 0u);
    std::vector<int> seen(n, 0);
    for (int l = 0; l < g.groups; ++l) {
      int members = 0;
      for (int k = 0; k < sphere_group_width; ++k) {
        const std::size_t slot = static_cast<std::size_t>(l) * sphere_group_width + k;
        if (g.contact[slot] == n) {
          EXPECT_GT(g.x[slot] * g.x[slot], 1e200);  // padding: far away, passes no test
          continue;
        }
        ++members;
        ASSERT_GE(g.contact[slot], 0);
        ASSERT_LT(g.contact[slot], n);
        ++seen[g.contact[slot]];
        const Sphere& s = shape.spheres[shape.contact_spheres[g.contact[slot]]];
        EXPECT_EQ(g.x[slot], s.centre.x());
        EXPECT_EQ(g.y[slot], s.centre.y());
        EXPECT_EQ(g.z[slot], s.centre.z());
        EXPECT_EQ(g.r[slot], s.radius);
        const Vec3 centre(g.gx[l], g.gy[l], g.gz[l]);
        EXPECT_LE((s.centre - centre).norm() + s.radius, g.radius[l]);
        EXPECT_LE(std::abs(s.centre.x() - centre.x()), g.ex[l]);
        EXPECT_LE(std::abs(s.centre.y() - centre.y()), g.ey[l]);
        EXPECT_LE(std::abs(s.centre.z() - centre.z()), g.ez[l]);
        EXPECT_LE(s.radius, g.largest[l]);
      }
      EXPECT_GE(members, 1);
    }
    for (int c = 0; c < n; ++c) EXPECT_EQ(seen[c], 1) << "contact sphere " << c;
    for (std::size_t l = g.groups; l < g.gx.size(); ++l) EXPECT_GT(g.gx[l] * g.gx[l], 1e200);
  }
  // Spatial: the near-cube's groups' boxes of centres are much smaller than the body's box.
  const Shape& cube = shapes[0];
  for (int l = 0; l < cube.groups.groups; ++l)
    EXPECT_LT(cube.groups.ex[l] * cube.groups.ey[l] * cube.groups.ez[l], 0.1 * cube.half_extent.prod()) << l;
}
