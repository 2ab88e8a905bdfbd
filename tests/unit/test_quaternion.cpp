#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "math/quaternion.hpp"

using namespace superdem;

TEST(Quaternion, QuarterTurnAboutZTakesXToY) {
  const Quat q = rotation_quaternion(Vec3(0, 0, std::numbers::pi / 2));
  const Vec3 v = q * Vec3::UnitX();
  EXPECT_NEAR(v.x(), 0.0, 1e-15);
  EXPECT_NEAR(v.y(), 1.0, 1e-15);
  EXPECT_NEAR(v.z(), 0.0, 1e-15);
}

TEST(Quaternion, HalfTurnAboutBodyDiagonalPermutesAxes) {
  // A 120-degree turn about (1,1,1) maps x -> y -> z -> x.
  const Quat q = rotation_quaternion(Vec3::Ones().normalized() * (2 * std::numbers::pi / 3));
  EXPECT_LT((q * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);
  EXPECT_LT((q * Vec3::UnitY() - Vec3::UnitZ()).norm(), 1e-15);
  EXPECT_LT((q * Vec3::UnitZ() - Vec3::UnitX()).norm(), 1e-15);
}

TEST(Quaternion, CompositionAddsAnglesAboutOneAxis) {
  const Vec3 axis = Vec3(1, -2, 0.5).normalized();
  const Quat a = rotation_quaternion(0.3 * axis), b = rotation_quaternion(0.9 * axis);
  const Quat c = rotation_quaternion(1.2 * axis);
  EXPECT_LT(((a * b).coeffs() - c.coeffs()).norm(), 1e-15);
  // Inverse is the conjugate; q q* = 1.
  EXPECT_LT(((a * a.conjugate()).coeffs() - Quat::Identity().coeffs()).norm(), 1e-15);
}

TEST(Quaternion, SmallAngleSeriesMatchesExactFormula) {
  for (double angle : {1e-9, 1e-6, 9.9e-5, 1.01e-4, 1e-2}) {
    const Vec3 theta = angle * Vec3(0.6, 0.0, 0.8);
    const Quat q = rotation_quaternion(theta);
    EXPECT_NEAR(q.w(), std::cos(angle / 2), 1e-16);
    EXPECT_NEAR(q.x(), 0.6 * std::sin(angle / 2), 1e-18 + 1e-15 * angle);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  }
}

TEST(Quaternion, RotationMatrixAgreesWithRodrigues) {
  const Vec3 theta(0.4, -1.1, 2.0);
  const double angle = theta.norm();
  const Vec3 k = theta / angle;
  const Vec3 v(0.3, 0.7, -1.9);
  const Vec3 rodrigues = v * std::cos(angle) + k.cross(v) * std::sin(angle) + k * k.dot(v) * (1 - std::cos(angle));
  EXPECT_LT((rotation_quaternion(theta) * v - rodrigues).norm(), 1e-14);
}

TEST(Quaternion, DisplacementBoundIsTightForPerpendicularVector) {
  const Quat a = Quat::Identity();
  const Quat b = rotation_quaternion(Vec3(0, 0, 0.7));
  const double moved = (b * Vec3::UnitX() - a * Vec3::UnitX()).norm();
  EXPECT_NEAR(rotation_displacement_bound(a, b, 1.0), moved, 1e-14);
  EXPECT_NEAR(rotation_angle_between(a, b), 0.7, 1e-12);
}
