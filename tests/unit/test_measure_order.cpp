#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "measure/orientational_order.hpp"

using namespace superdem;

namespace {

Quat random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> gauss;
  return Quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized();  // uniform on SO(3)
}

SystemState with_orientations(const std::vector<Quat>& q) {
  SystemState s;
  s.shapes = {make_sphere_shape("ball", 1.0)};
  for (std::size_t b = 0; b < q.size(); ++b)
    s.bodies.add(static_cast<std::int64_t>(b), 0, Vec3::Zero(), q[b], Vec3::Zero(), Vec3::Zero());
  return s;
}

/// The 24 proper rotations of the cube, as matrices permuting the axes with signs.
std::vector<Quat> cube_rotations() {
  std::vector<Quat> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Mat3 m = Mat3::Zero();
      for (int r = 0; r < 3; ++r) m(r, p[r]) = (signs >> r & 1) ? -1.0 : 1.0;
      if (m.determinant() > 0) out.emplace_back(m);
    }
  return out;
}

/// Veerman & Frenkel's cubatic P4 with a given director n (no maximisation).
double veerman_frenkel_p4(const std::vector<Quat>& q, const Vec3& n) {
  double sum = 0.0;
  for (const Quat& r : q)
    for (int a = 0; a < 3; ++a) {
      const double c = (r * Vec3::Unit(a)).dot(n);
      sum += 35 * std::pow(c, 4) - 30 * c * c + 3;
    }
  return sum / (14.0 * q.size());
}

}  // namespace

TEST(MeasureOrder, AlignedBodiesHaveOrderOneInAnyCommonFrame) {
  std::mt19937_64 rng(1);
  const std::vector<Quat> cube = cube_rotations();
  ASSERT_EQ(cube.size(), 24u);
  for (int trial = 0; trial < 3; ++trial) {
    const Quat common = random_rotation(rng);
    std::vector<Quat> q;
    for (int b = 0; b < 100; ++b)
      q.push_back(common * cube[b % 24]);  // the same cube, relabelled axes
    const CubaticOrder c = cubatic_order(with_orientations(q));
    EXPECT_NEAR(c.s4, 1.0, 1e-12);
    EXPECT_NEAR(c.s4_squared_unbiased, 1.0, 1e-12);
  }
}

TEST(MeasureOrder, RandomOrientationsHaveNoOrder) {
  std::mt19937_64 rng(2);
  const int n = 1000;
  std::vector<Quat> q;
  for (int b = 0; b < n; ++b) q.push_back(random_rotation(rng));
  const CubaticOrder c = cubatic_order(with_orientations(q));
  EXPECT_LT(c.s4, 4.0 / std::sqrt(double(n)));
  EXPECT_GT(c.s4, 0.25 / std::sqrt(double(n)));  // the self terms alone give 1/sqrt(N) on average
  EXPECT_LT(std::abs(c.s4_squared_unbiased), 5.0 / n);
}

TEST(MeasureOrder, OrderDoesNotDependOnTheLabFrame) {
  std::mt19937_64 rng(3);
  std::vector<Quat> q;
  for (int b = 0; b < 50; ++b) q.push_back(random_rotation(rng));
  const double reference = cubatic_order(with_orientations(q)).s4;
  const Quat lab = random_rotation(rng);
  for (Quat& r : q) r = lab * r;
  EXPECT_NEAR(cubatic_order(with_orientations(q)).s4, reference, 1e-12);
}

TEST(MeasureOrder, ScatterAboutACommonFrameMatchesVeermanFrenkel) {
  // Bodies rotated away from a common frame by a fixed angle about uniformly random axes (an
  // isotropic scatter): S4 equals |P4| evaluated with the common frame's axis as director, up
  // to the 1/N noise of the tensor norm. (A fixed turn of 0.8 rad makes P4 negative: the axes
  // sit preferentially away from the common ones; S4, a norm, sees that as order too.)
  std::mt19937_64 rng(4);
  const Quat common = random_rotation(rng);
  for (double angle : {0.2, 0.5, 0.8}) {
    std::vector<Quat> q;
    std::normal_distribution<double> gauss;
    for (int b = 0; b < 4000; ++b) {
      const Vec3 axis = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized();
      q.push_back(common * Quat(Eigen::AngleAxisd(angle, axis)));
    }
    const double p4 = veerman_frenkel_p4(q, common * Vec3::UnitX());
    const CubaticOrder c = cubatic_order(with_orientations(q));
    EXPECT_NEAR(c.s4, std::abs(p4), 0.02) << "angle " << angle;
    EXPECT_GT(std::abs(p4), 0.1);
  }
  const nlohmann::json j = cubatic_order(with_orientations({Quat::Identity(), Quat::Identity()}));
  EXPECT_NEAR(j["s4"].get<double>(), 1.0, 1e-12);
}
