#pragma once
// Passivity and L2-gain quantities of Sec. III: the storage function V (23), the output ν = N x
// and supply rate uᵀν of Lemma 1 (22), (24), the gain matrix K of (26), and the controlled output z
// and disturbance w of Theorem 2.
#include "visforce/core/types.hpp"

namespace visforce {

/// V = ½ ξᵀ M ξ + ½ sᵀ K_Fc K_xy⁻¹ s of (23), with K_Fc = diag(K_Fc) and K_xy = diag(k_ex, λ/z_wo);
/// M and ξ of any number of joints.
template <class MatM, class VecXi>
double storage_function(const MatM& M, const VecXi& xi, const Vec2& s, const Vec2& K_Fc, double k_ex,
                        double camera_scale) {
  return 0.5 * xi.dot(M * xi) + 0.5 * (K_Fc[0] * s[0] * s[0] / k_ex + K_Fc[1] * s[1] * s[1] / camera_scale);
}

/// N = [[I, 0], [0, −J_pᵀ K_Fc]] of Lemma 1.
inline Mat4 passivity_output_matrix(const Mat2& J_p, const Vec2& K_Fc) {
  Mat4 N = Mat4::Zero();
  N.topLeftCorner<2, 2>().setIdentity();
  N.bottomRightCorner<2, 2>() = -J_p.transpose() * K_Fc.asDiagonal();
  return N;
}

/// ν = N x with x = [ξ; s] (22).
inline Vec4 passivity_output(const Mat2& J_p, const Vec2& K_Fc, const Vec2& xi, const Vec2& s) {
  Vec4 nu;
  nu << xi, -J_p.transpose() * K_Fc.cwiseProduct(s);
  return nu;
}

/// Supply rate uᵀν = u_ξᵀ ξ − u_dᵀ (J_pᵀ K_Fc s) of (22), (24), from J_pᵀ K_Fc s formed beforehand:
/// for any number of joints (a planar chain's J_y in place of J_p, chain/chain_loop.hpp).
template <class Vec>
double supply_rate_from(const Vec& JtKs, const Vec& xi, const Vec& u_xi, const Vec& u_d) {
  return u_xi.dot(xi) - u_d.dot(JtKs);
}

/// Supply rate uᵀν = u_ξᵀ ξ − u_dᵀ J_pᵀ K_Fc s of (22), (24).
inline double supply_rate(const Mat2& J_p, const Vec2& K_Fc, const Vec2& xi, const Vec2& s, const Vec2& u_xi,
                          const Vec2& u_d) {
  return supply_rate_from<Vec2>(J_p.transpose() * K_Fc.cwiseProduct(s), xi, u_xi, u_d);
}

/// K = blockdiag(K_ξ, K_p) of (26).
inline Mat4 gain_matrix(const Vec2& K_xi, const Vec2& K_p) {
  Vec4 k;
  k << K_xi, K_p;
  return k.asDiagonal();
}

/// Controlled output z = [ε_ξ ξ; ε_s s] of Theorem 2.
inline Vec4 controlled_output(const Vec2& eps_xi, const Vec2& eps_s, const Vec2& xi, const Vec2& s) {
  Vec4 z;
  z << eps_xi.cwiseProduct(xi), eps_s.cwiseProduct(s);
  return z;
}

/// ‖z‖² of Theorem 2 for ξ and ε_ξ of any number of joints: ‖ε_ξ ξ‖² + ‖ε_s s‖².
template <class VecXi>
double controlled_output_squared_norm(const VecXi& eps_xi, const Vec2& eps_s, const VecXi& xi, const Vec2& s) {
  return eps_xi.cwiseProduct(xi).squaredNorm() + eps_s.cwiseProduct(s).squaredNorm();
}

/// Disturbance w = [d; ṗ_wo] of (21).
inline Vec4 disturbance_vector(const Vec2& d, const Vec2& dp_wo) {
  Vec4 w;
  w << d, dp_wo;
  return w;
}

}  // namespace visforce
