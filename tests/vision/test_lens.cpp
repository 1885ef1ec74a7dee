// Brown–Conrady distortion in OpenCV's convention: distort_normalised and distort_pixel against
// cv::projectPoints (an independent evaluation of the same model), their inverse by
// cv::undistortPoints as the detector calls it, and is_pinhole.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "visforce/vision/lens.hpp"

namespace visforce {
namespace {

constexpr double kLambda = 1000.0;
const Vec2 kCentre(319.5, 239.5);  // the principal point of a 640 × 480 frame

cv::Matx33d camera_matrix() { return {kLambda, 0, kCentre[0], 0, kLambda, kCentre[1], 0, 0, 1}; }

cv::Mat coefficients(const LensDistortion& d) { return (cv::Mat_<double>(1, 5) << d[0], d[1], d[2], d[3], d[4]); }

/// Lenses a user would give: |k1| ≤ 0.3 and smaller higher orders and tangential terms.
std::vector<LensDistortion> lenses() {
  return {{0.1, 0, 0, 0, 0},       {-0.3, 0, 0, 0, 0},    {0.3, 0.1, 0, 0, 0},       {-0.25, 0.08, 0.002, -0.001, 0.0},
          {0.2, -0.05, 0, 0, 0.02}, {0, 0, 0.003, 0.002, 0}, {-0.3, 0.12, -0.002, 0.003, -0.03}};
}

TEST(Lens, HandComputedCases) {
  // Each value is a few double operations on numbers below 1: rounding below 1e-16, so 1e-15.
  // k1 = 0.1 at (0.1, 0.2): r² = 0.05, the radial factor 1.005.
  const Vec2 radial = distort_normalised(Vec2(0.1, 0.2), {0.1, 0, 0, 0, 0});
  EXPECT_NEAR(radial[0], 0.1005, 1e-15);
  EXPECT_NEAR(radial[1], 0.2010, 1e-15);
  // p1 = 0.01 alone: x_d = x + 2 p1 x y = 0.1004, y_d = y + p1 (r² + 2 y²) = 0.2013.
  const Vec2 tangential = distort_normalised(Vec2(0.1, 0.2), {0, 0, 0.01, 0, 0});
  EXPECT_NEAR(tangential[0], 0.1004, 1e-15);
  EXPECT_NEAR(tangential[1], 0.2013, 1e-15);
  // p2 = 0.01 alone: x_d = x + p2 (r² + 2 x²) = 0.1007, y_d = y + 2 p2 x y = 0.2004.
  const Vec2 other = distort_normalised(Vec2(0.1, 0.2), {0, 0, 0, 0.01, 0});
  EXPECT_NEAR(other[0], 0.1007, 1e-15);
  EXPECT_NEAR(other[1], 0.2004, 1e-15);
  // The centre is a fixed point of every radial lens.
  EXPECT_EQ(distort_pixel(kCentre, kCentre, kLambda, {0.3, 0.1, 0, 0, 0.02}), kCentre);
}

TEST(Lens, DistortPixelMatchesOpenCvProjectPoints) {
  // cv::projectPoints of the 3-D point (x, y, 1) with no rotation or translation is the pixel at
  // which OpenCV's five-coefficient model shows the ideal pixel c + λ (x, y).
  std::mt19937 rng(20240613);
  std::uniform_real_distribution<double> u(-0.5, 639.5), v(-0.5, 479.5);
  for (const LensDistortion& d : lenses()) {
    std::vector<cv::Point3d> points;
    std::vector<Vec2> ideal;
    for (int i = 0; i < 200; ++i) {
      const Vec2 uv(u(rng), v(rng));
      ideal.push_back(uv);
      const Vec2 xy = (uv - kCentre) / kLambda;
      points.emplace_back(xy[0], xy[1], 1.0);
    }
    std::vector<cv::Point2d> projected;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(), coefficients(d), projected);
    for (std::size_t i = 0; i < ideal.size(); ++i) {
      const Vec2 ours = distort_pixel(ideal[i], kCentre, kLambda, d);
      // Both evaluate the same polynomial in double at |x| ≤ 0.4: rounding ~1e-16 relative of
      // pixels ~600, so 1e-9 px leaves room for a different order of the operations only.
      EXPECT_NEAR(ours[0], projected[i].x, 1e-9) << "lens " << d[0] << " point " << i;
      EXPECT_NEAR(ours[1], projected[i].y, 1e-9) << "lens " << d[0] << " point " << i;
    }
  }
}

TEST(Lens, UndistortPointsInvertsDistortPixel) {
  // The detector's call: the TermCriteria overload with up to 100 iterations, stopping at 1e-9 px.
  // OpenCV's default (5 iterations) leaves errors of ~0.1 px at the corners for |k1| = 0.3, which
  // is why the detector iterates further; the bound asked of the inversion is far below 0.01 px.
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-9);
  double worst = 0, worst_default = 0;
  for (const LensDistortion& d : lenses()) {
    for (double u = 0; u <= 639; u += 639.0 / 16) {
      for (double v = 0; v <= 479; v += 479.0 / 12) {
        const Vec2 ideal(u, v);
        const Vec2 seen = distort_pixel(ideal, kCentre, kLambda, d);
        cv::Mat src(1, 1, CV_64FC2), dst(1, 1, CV_64FC2), dst_default(1, 1, CV_64FC2);
        src.at<cv::Vec2d>(0) = cv::Vec2d(seen[0], seen[1]);
        cv::undistortPoints(src, dst, camera_matrix(), coefficients(d), cv::noArray(), cv::noArray(), criteria);
        cv::undistortPoints(src, dst_default, camera_matrix(), coefficients(d));
        const cv::Vec2d x = dst.at<cv::Vec2d>(0), x_default = dst_default.at<cv::Vec2d>(0);
        const Vec2 back = kCentre + kLambda * Vec2(x[0], x[1]);
        const Vec2 back_default = kCentre + kLambda * Vec2(x_default[0], x_default[1]);
        worst = std::max(worst, (back - ideal).norm());
        worst_default = std::max(worst_default, (back_default - ideal).norm());
      }
    }
  }
  RecordProperty("worst_inversion_error_px", std::to_string(worst));
  RecordProperty("worst_inversion_error_default_px", std::to_string(worst_default));
  // The iteration stops when the distorted estimate is within 1e-9 px of the measured pixel and
  // the lens magnifies by less than 2 here, so the error is below ~2e-9 px; 1e-6 px is far
  // below the 0.01 px asked and far above the iteration's floor.
  EXPECT_LT(worst, 1e-6);
  std::printf("undistortPoints round trip: worst %.3g px (OpenCV's default criteria: %.3g px)\n", worst,
              worst_default);
}

TEST(Lens, IsPinhole) {
  EXPECT_TRUE(is_pinhole({0, 0, 0, 0, 0}));
  EXPECT_TRUE(is_pinhole({-0.0, 0, 0, 0, 0}));
  for (int i = 0; i < 5; ++i) {
    LensDistortion d{};
    d[i] = 1e-12;
    EXPECT_FALSE(is_pinhole(d)) << "coefficient " << i;
  }
  // A pinhole leaves every pixel where it is.
  const Vec2 uv(12.25, 470.5);
  EXPECT_EQ(distort_pixel(uv, kCentre, kLambda, {}), uv);
}

}  // namespace
}  // namespace visforce
