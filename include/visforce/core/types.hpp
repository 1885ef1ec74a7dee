#pragma once
// Fixed-size types used throughout visforce: nothing here ever allocates.
#include <Eigen/Core>
#include <Eigen/LU>

namespace visforce {

using Vec2 = Eigen::Vector2d;
using Vec4 = Eigen::Vector4d;
using Mat2 = Eigen::Matrix2d;
using Mat4 = Eigen::Matrix4d;

/// R(θ) of (7) from θ's cosine and sine, as an arm model that has them gives them.
inline Mat2 rotation(double c, double s) {
  Mat2 R;
  R << c, -s, s, c;
  return R;
}

/// R(θ) of (7): rotation of the camera frame in the world frame.
inline Mat2 rotation(double theta) { return rotation(std::cos(theta), std::sin(theta)); }

}  // namespace visforce
