#pragma once
// Synthetic frames of the target for the detector's tests and benchmarks, drawn without any
// rendering: flat-coloured discs of known sub-pixel centre over a grey-blue background, under a
// mild lighting gradient that scales the whole frame, anti-aliased exactly by supersampling each
// edge pixel with 16 × 16 subpixels. A frame may be drawn through a lens: a subpixel is then the
// target's when the point it shows — its undistorted position, found by Newton's method on
// distort_normalised — lies in the disc.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "visforce/core/types.hpp"
#include "visforce/sim/vision_options.hpp"
#include "visforce/vision/image.hpp"
#include "visforce/vision/lens.hpp"

namespace visforce::synthetic {

inline constexpr int kSubpixels = 16;

struct Disc {
  double u = 0, v = 0;  ///< the centre in the ideal (undistorted) image, pixel convention [px]
  double radius = 20;   ///< [px]
};

struct Scene {
  int width = 640, height = 480;
  double focal_length = 1000;
  std::array<double, 3> background{0.45, 0.47, 0.52};  ///< grey-blue, in [0, 1]
  std::array<double, 3> colour{1.0, 0.2, 0.1};          ///< the target's, in [0, 1]
  double target_light = 0.9;  ///< the disc's colour as lit, a fraction of `colour`
  double gradient = 0.15;     ///< the light falls by this fraction across the frame
  LensDistortion lens{};      ///< the lens the frame is seen through
};

/// The exact coverage of a drawn disc: its area and the centroid of its subpixels [px].
struct Coverage {
  double area = 0;
  Vec2 centroid{0, 0};
};

/// The undistorted normalised point whose distortion is `xd` (Newton's method, numerical Jacobian).
inline Vec2 undistort_newton(const Vec2& xd, const LensDistortion& lens) {
  Vec2 x = xd;
  for (int i = 0; i < 20; ++i) {
    const Vec2 r = distort_normalised(x, lens) - xd;
    if (r.norm() < 1e-15) break;
    constexpr double h = 1e-7;
    Mat2 J;
    J.col(0) = (distort_normalised(x + Vec2(h, 0), lens) - distort_normalised(x - Vec2(h, 0), lens)) / (2 * h);
    J.col(1) = (distort_normalised(x + Vec2(0, h), lens) - distort_normalised(x - Vec2(0, h), lens)) / (2 * h);
    x -= J.inverse() * r;
  }
  return x;
}

class Frame {
 public:
  explicit Frame(const Scene& scene)
      : scene_(scene), alpha_(static_cast<std::size_t>(scene.width) * scene.height, 0.0) {}

  /// Adds a disc (covering what is under it) and returns its exact coverage in this frame.
  Coverage add(const Disc& disc) {
    const bool pinhole = is_pinhole(scene_.lens);
    const Vec2 c(0.5 * (scene_.width - 1), 0.5 * (scene_.height - 1));
    const double lambda = scene_.focal_length;
    // The ideal pixel a (distorted-image) pixel position shows.
    const auto ideal = [&](double u, double v) {
      if (pinhole) return Vec2(u, v);
      return Vec2(c + lambda * undistort_newton((Vec2(u, v) - c) / lambda, scene_.lens));
    };
    // The disc's bounding box in the frame: its outline through the lens, grown by 3 px.
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (int k = 0; k < 256; ++k) {
      const double a = 2 * std::numbers::pi * k / 256;
      const Vec2 p(disc.u + disc.radius * std::cos(a), disc.v + disc.radius * std::sin(a));
      const Vec2 q = pinhole ? p : distort_pixel(p, c, lambda, scene_.lens);
      umin = std::min(umin, q[0]);
      umax = std::max(umax, q[0]);
      vmin = std::min(vmin, q[1]);
      vmax = std::max(vmax, q[1]);
    }
    const int u0 = std::max(0, static_cast<int>(std::floor(umin)) - 3);
    const int u1 = std::min(scene_.width - 1, static_cast<int>(std::ceil(umax)) + 3);
    const int v0 = std::max(0, static_cast<int>(std::floor(vmin)) - 3);
    const int v1 = std::min(scene_.height - 1, static_cast<int>(std::ceil(vmax)) + 3);
    // A pixel whose centre shows a point farther than `band` from the outline is wholly in or
    // out: the lens scales lengths by at most ~1.5 for the coefficients the tests use.
    const double band = pinhole ? 0.75 : 1.5;
    Coverage coverage;
    Vec2 moment(0, 0);
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const double r = (ideal(u, v) - Vec2(disc.u, disc.v)).norm();
        double a = 0;
        Vec2 m(0, 0);
        if (r <= disc.radius - band) {
          a = 1;
          m = Vec2(u, v);
        } else if (r < disc.radius + band) {
          int inside = 0;
          for (int i = 0; i < kSubpixels; ++i) {
            for (int j = 0; j < kSubpixels; ++j) {
              const double su = u - 0.5 + (j + 0.5) / kSubpixels, sv = v - 0.5 + (i + 0.5) / kSubpixels;
              const Vec2 p = ideal(su, sv);
              if ((p - Vec2(disc.u, disc.v)).squaredNorm() < disc.radius * disc.radius) {
                ++inside;
                m += Vec2(su, sv);
              }
            }
          }
          a = static_cast<double>(inside) / (kSubpixels * kSubpixels);
          m /= kSubpixels * kSubpixels;
        }
        if (a > 0) {
          double& alpha = alpha_[static_cast<std::size_t>(v) * scene_.width + u];
          alpha = std::max(alpha, a);  // discs of one frame do not overlap in the tests
          coverage.area += a;
          moment += m;
        }
      }
    }
    if (coverage.area > 0) coverage.centroid = moment / coverage.area;
    return coverage;
  }

  /// The frame: 255 L (α lit T + (1 − α) B), rounded, with L the lighting at the pixel.
  RgbImage image() const {
    RgbImage image(scene_.width, scene_.height);
    for (int v = 0; v < scene_.height; ++v) {
      for (int u = 0; u < scene_.width; ++u) {
        const double light = 1.0 - scene_.gradient * (0.7 * u / (scene_.width - 1.0) + 0.3 * v / (scene_.height - 1.0));
        const double a = alpha_[static_cast<std::size_t>(v) * scene_.width + u];
        std::uint8_t* p = image.pixel(u, v);
        for (int k = 0; k < 3; ++k) {
          const double value = light * (a * scene_.target_light * scene_.colour[k] + (1 - a) * scene_.background[k]);
          p[k] = static_cast<std::uint8_t>(std::lround(255.0 * std::clamp(value, 0.0, 1.0)));
        }
      }
    }
    return image;
  }

 private:
  Scene scene_;
  std::vector<double> alpha_;
};

}  // namespace visforce::synthetic
