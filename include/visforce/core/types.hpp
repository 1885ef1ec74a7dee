#pragma once
// Fixed-size types used throughout visforce: nothing here ever allocates.
#include <Eigen/Core>
#include <Eigen/LU>

namespace visforce {

using Vec2 = Eigen::Vector2d;
using Vec4 = Eigen::Vector4d;
using Mat2 = Eigen::Matrix2d;
using Mat4 = Eigen::Matrix4d;

/// R(θ) of (7): rotation of the camera frame in the world frame.
inline Mat2 rotation(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Mat2 R;
  R << c, -s, s, c;
  return R;
}

}  // namespace visforce
