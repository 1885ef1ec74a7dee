// Brown–Conrady distortion in OpenCV's convention (the model of cv::projectPoints and
// cv::undistortPoints with five coefficients [k1, k2, p1, p2, k3]); docs/vision.md, "The lens".
#include "visforce/vision/lens.hpp"

namespace visforce {

Vec2 distort_normalised(const Vec2& xy, const LensDistortion& d) {
  const auto& [k1, k2, p1, p2, k3] = d;
  const double x = xy[0], y = xy[1];
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

bool is_pinhole(const LensDistortion& d) {
  for (double k : d) {
    if (k != 0.0) return false;
  }
  return true;
}

Vec2 distort_pixel(const Vec2& uv, const Vec2& c, double focal_length, const LensDistortion& d) {
  return c + focal_length * distort_normalised((uv - c) / focal_length, d);
}

}  // namespace visforce
