#pragma once
// Eye-in-hand pinhole camera: eqs. (4), (6) and (7) of the paper.
#include <array>
#include <optional>

#include "visforce/core/types.hpp"

namespace visforce {

/// Camera parameters: focal length λ [px], constant target depth z_wo [m], and optionally the
/// image size [px] with the principal point at its centre.
struct CameraParameters {
  double focal_length = 1000.0;
  double depth = 0.5;
  std::optional<std::array<double, 2>> image_size;
};

/// The pinhole camera on the end-effector, looking along the depth axis at the target plane.
class Camera {
 public:
  /// Throws std::invalid_argument naming the parameter when λ, z_wo or an image side is not
  /// positive and finite.
  explicit Camera(const CameraParameters& parameters);

  const CameraParameters& parameters() const { return p_; }
  /// λ / z_wo [px/m]: the image's scale in the target plane.
  double scale() const { return scale_; }

  /// Image f = (λ/z_wo) Rᵀ(θ)(p_wo − p_wc) of (4) [px].
  Vec2 image(double theta, const Vec2& p_wc, const Vec2& p_wo) const;
  /// The same with R(θ) given (rotation(cos θ, sin θ)).
  Vec2 image(const Mat2& R, const Vec2& p_wc, const Vec2& p_wo) const;
  /// ḟ of (6): −(λ/z_wo) Rᵀ J_p q̇ − RᵀṘ f + (λ/z_wo) Rᵀ ṗ_wo [px/s], where J_p q̇ = ṗ_wc.
  Vec2 image_rate(double theta, double dtheta, const Vec2& f, const Vec2& dp_wc, const Vec2& dp_wo) const;
  /// Virtual image c = R(θ) f of (7) [px].
  static Vec2 virtual_image(double theta, const Vec2& f);
  static Vec2 virtual_image(const Mat2& R, const Vec2& f) { return R * f; }
  /// Whether f lies inside the image (always true without an image size).
  bool in_image(const Vec2& f) const;

  /// The pixel convention of a rendered or captured frame (README, "The camera's pixels"): (u, v)
  /// are pixel coordinates with (0, 0) the centre of the top-left pixel, u to the right, v down
  /// (OpenCV's). The principal point is the image centre c = ((W − 1)/2, (H − 1)/2), the camera's
  /// x axis points along +u and its y axis along −v: u = c_u + f_x, v = c_v − f_y. Both need an
  /// image size (std::logic_error without one).
  Vec2 pixel(const Vec2& f) const;
  /// The inverse of pixel(): f = (u − c_u, c_v − v) [px].
  Vec2 image_of_pixel(const Vec2& uv) const;

 private:
  CameraParameters p_;
  double scale_;
};

}  // namespace visforce
