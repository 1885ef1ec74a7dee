#pragma once
// Theorem 2's dissipation inequality (28)-(32), for the loop the paper analyses (the controller knows
// the target's velocity) and for the implementable loop (it takes ṗ_wo = 0).
//
// Along either closed loop, V̇ = −xᵀQx + xᵀBw with x = [ξ; s], w = [d; ṗ_wo],
//   Q = blockdiag(K_ξ, K_Fc J_p K_p J_pᵀ K_Fc)                                  (27), (29)
//   B = [[J_pᵀ, 0], [0, K_Fc]]                          (known: the paper's (29))
//   B = [[J_pᵀ, −M K_p J_pᵀ K_Fc K_xy], [0, K_Fc]]      (unknown, docs/implementable-loop.md)
// and completing squares as in (30) gives V̇ + ½‖z‖² − (γ²/2)‖w‖² ≤ −xᵀPx with
//   P(γ) = Q − ½ εᵀε − (1/(2γ²)) B Bᵀ,   ε = blockdiag(ε_ξ, ε_s),
// which is (28) for the known loop. B models the target's input through K_xy as (18) prints it; the
// physical input (K_o, docs/paper-notes.md) is B · blockdiag(I, diag(0, 1)), so BBᵀ over-bounds it and
// every certificate here holds for the physics too. The estimated loop adds a second input, its
// estimation error (two_channel.hpp).
#include <optional>

#include "visforce/sim/closed_loop.hpp"
#include "visforce/core/controller.hpp"

namespace visforce {

/// What the dissipation inequality needs of a loop: the gains, the weights of z, and the model
/// (the controller's) whose J_p and M enter Q and B.
struct DissipationModel {
  Vec2 K_xi, K_p, K_Fc;
  Vec2 eps_xi, eps_s;
  double k_ex = 0;           ///< [N/m]
  double camera_scale = 0;   ///< λ / z_wo [px/m]
  TargetVelocity loop = TargetVelocity::known;

  static DissipationModel from(const ControllerParameters& controller, const OutputWeights& weights,
                               TargetVelocity loop);
};

/// Q of V̇ = −xᵀQx + xᵀBw.
Mat4 dissipation_Q(const DissipationModel& m, const Mat2& J_p);
/// B of V̇ = −xᵀQx + xᵀBw; M enters only for the unknown loop. For the estimated loop it is B_w,
/// the known loop's B: its estimation error is a second channel (two_channel.hpp), so γ_min of the
/// estimated loop is that of a perfect estimate.
Mat4 dissipation_B(const DissipationModel& m, const Mat2& J_p, const Mat2& M);
/// ½ εᵀε.
Mat4 half_output_weight(const DissipationModel& m);
/// P(γ) = Q − ½ εᵀε − (1/(2γ²)) B Bᵀ: (28) for the known loop, its full 4×4 form for the unknown.
Mat4 theorem2_P(const DissipationModel& m, const Mat2& J_p, const Mat2& M, double gamma);

/// γ_min at one configuration: the smallest γ with P(γ) ⪰ 0. With A = Q − ½εᵀε ≻ 0 and G = BBᵀ,
/// P ⪰ 0 ⇔ A ⪰ G/(2γ²) ⇔ 2γ² ≥ λ_max(G, A), the largest generalised eigenvalue of G v = λ A v.
/// nullopt when A is not positive definite: then no γ works.
std::optional<double> gamma_min(const DissipationModel& m, const Mat2& J_p, const Mat2& M);

/// The smallest eigenvalue of a symmetric 4×4 matrix.
double min_eigenvalue(const Mat4& P);

}  // namespace visforce
