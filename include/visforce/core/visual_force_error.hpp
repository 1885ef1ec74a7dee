#pragma once
// The visual force error s of (13)-(14), the gain K_xy and its rate ṡ of (16)/(18).
#include "visforce/core/types.hpp"

namespace visforce {

/// K_xy = diag(k_ex, λ/z_wo) of (18): maps end-effector motion to the rate of s.
inline Mat2 K_xy(double k_ex, double camera_scale) {
  return Vec2(k_ex, camera_scale).asDiagonal();
}

/// The part of K_xy through which the target's velocity enters ṡ: diag(0, λ/z_wo).
/// The contact force does not depend on the target, so ṡ1 = Ḟ_x = −k_ex ẋ_wc whatever the target
/// does; (18) as printed (K_xy ṗ_wo) agrees with this only for a target moving parallel to the wall
/// (docs/paper-notes.md).
inline Mat2 K_o(double camera_scale) { return Vec2(0.0, camera_scale).asDiagonal(); }

/// s = [F_ex; c_ey] of (13): F_ex = F_x − F_dx (9) from the measured force, and
/// c_ey = c_y − c_dy (11) with c = R(θ) f (7), i.e. c_y = sin θ f_x + cos θ f_y.
/// (12) and (14) hold only up to a constant the paper drops, so s1 is never computed from them.
inline Vec2 visual_force_error(const Vec2& F, double F_dx, double theta, const Vec2& f, double c_dy) {
  return Vec2(F[0] - F_dx, std::sin(theta) * f[0] + std::cos(theta) * f[1] - c_dy);
}

/// ṡ of (16), (18): −K_xy J_p q̇ + K_o ṗ_wo (see K_o for the target term).
inline Vec2 visual_force_error_rate(double k_ex, double camera_scale, const Mat2& J_p, const Vec2& dq,
                                    const Vec2& dp_wo) {
  const Vec2 dp_wc = J_p * dq;
  return Vec2(-k_ex * dp_wc[0], camera_scale * (dp_wo[1] - dp_wc[1]));
}

}  // namespace visforce
