#include "visforce/core/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"
#include "core/require.hpp"

namespace visforce {
Camera::Camera(const CameraParameters& p) : p_(p) {
  require_positive(p.focal_length, "camera.", "focal_length");
  require_positive(p.depth, "camera.", "depth");
  if (p.image_size) {
    require_positive((*p.image_size)[0], "camera.", "image_size[0]");
    require_positive((*p.image_size)[1], "camera.", "image_size[1]");
  }
  scale_ = p.focal_length / p.depth;
}

Vec2 Camera::image(double theta, const Vec2& p_wc, const Vec2& p_wo) const { return image(rotation(theta), p_wc, p_wo); }

Vec2 Camera::image(const Mat2& R, const Vec2& p_wc, const Vec2& p_wo) const {
  return scale_ * (R.transpose() * (p_wo - p_wc));
}

Vec2 Camera::image_rate(double theta, double dtheta, const Vec2& f, const Vec2& dp_wc,
                        const Vec2& dp_wo) const {
  const Mat2 Rt = rotation(theta).transpose();
  Mat2 RtdR;  // RᵀṘ, skew-symmetric
  RtdR << 0.0, -dtheta, dtheta, 0.0;
  return -scale_ * (Rt * dp_wc) - RtdR * f + scale_ * (Rt * dp_wo);
}

Vec2 Camera::virtual_image(double theta, const Vec2& f) { return virtual_image(rotation(theta), f); }

bool Camera::in_image(const Vec2& f) const {
  if (!p_.image_size) return true;
  return std::abs(f[0]) <= 0.5 * (*p_.image_size)[0] && std::abs(f[1]) <= 0.5 * (*p_.image_size)[1];
}

Vec2 Camera::pixel(const Vec2& f) const {
  if (!p_.image_size) throw std::logic_error("Camera::pixel: the camera has no image_size");
  const auto& [w, h] = *p_.image_size;
  return {0.5 * (w - 1.0) + f[0], 0.5 * (h - 1.0) - f[1]};
}

Vec2 Camera::image_of_pixel(const Vec2& uv) const {
  if (!p_.image_size) throw std::logic_error("Camera::image_of_pixel: the camera has no image_size");
  const auto& [w, h] = *p_.image_size;
  return {uv[0] - 0.5 * (w - 1.0), 0.5 * (h - 1.0) - uv[1]};
}

}  // namespace visforce
