#pragma once
// Brown–Conrady lens distortion in OpenCV's convention (docs/vision.md): a point of normalised
// coordinates (x, y) = ((u − c_u)/λ, (v − c_v)/λ) is seen at
//   x_d = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2 x²),
//   y_d = y (1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2 y²) + 2 p2 x y,    r² = x² + y².
#include "visforce/core/types.hpp"
#include "visforce/sim/vision_options.hpp"

namespace visforce {

/// The distorted normalised point (x_d, y_d) of (x, y).
Vec2 distort_normalised(const Vec2& xy, const LensDistortion& d);
/// Whether every coefficient is zero.
bool is_pinhole(const LensDistortion& d);
/// The pixel at which a lens `d` of focal length λ [px] shows the ideal pixel `uv`, principal
/// point `c`: c + λ · distort((uv − c)/λ).
Vec2 distort_pixel(const Vec2& uv, const Vec2& c, double focal_length, const LensDistortion& d);

}  // namespace visforce
