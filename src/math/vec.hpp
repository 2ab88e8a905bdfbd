#pragma once
/// Small value types over Eigen. Vec3 and Mat3 are plain 3-vectors and 3x3 matrices of doubles;
/// quaternions are Eigen::Quaterniond, unit length, (w, x, y, z), rotating body frame to space.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace superdem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

}  // namespace superdem
