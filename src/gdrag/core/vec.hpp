#pragma once
// Geometry types used across gdrag: Eigen's fixed-size vectors and quaternions, SI units.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gdrag {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

}  // namespace gdrag
