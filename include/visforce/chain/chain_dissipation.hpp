#pragma once
// Theorem 2's dissipation inequality (28)-(32) on a planar chain of n joints (docs/planar-chain.md):
// along the closed loop V̇ = −xᵀQx + xᵀBw with x = [ξ (n); s (2)], w = [d; ṗ_wo],
//   Q = blockdiag(K_ξ, K_Fc J_y K_p J_yᵀ K_Fc)
//   B = [[J_toolᵀ, 0], [0, K_Fc]]                            (known)
//   B = [[J_toolᵀ, −M K_p J_yᵀ K_Fc K_xy], [0, K_Fc]]        (unknown)
// the two-link arm's (analysis/dissipation.hpp) with J_p split into the task's J_y and the tool's J_tool,
// where the disturbance acts; P(γ) = Q − ½ εᵀε − (1/(2γ²)) B Bᵀ, and γ_min the smallest γ with P ⪰ 0.
#include <optional>

#include <Eigen/Core>

#include "visforce/core/controller.hpp"
#include "visforce/core/l2_gain.hpp"
#include "visforce/core/types.hpp"

namespace visforce {

/// The gains, weights and camera of the dissipation inequality; K_ξ, K_p and ε_ξ have n entries.
struct ChainDissipationModel {
  Eigen::VectorXd K_xi, K_p;
  Vec2 K_Fc;
  Eigen::VectorXd eps_xi;
  Vec2 eps_s;
  double k_ex = 0;          ///< [N/m]
  double camera_scale = 0;  ///< λ / z_wo [px/m]
  TargetVelocity loop = TargetVelocity::known;
};

using TaskJacobian = Eigen::Matrix<double, 2, Eigen::Dynamic>;

/// Q, (n + 2) × (n + 2).
Eigen::MatrixXd chain_dissipation_Q(const ChainDissipationModel& m, const TaskJacobian& J_y);
/// B, (n + 2) × 4; M enters only for the unknown loop.
Eigen::MatrixXd chain_dissipation_B(const ChainDissipationModel& m, const TaskJacobian& J_y, const TaskJacobian& J_tool,
                                    const Eigen::MatrixXd& M);
/// P(γ) = Q − ½ εᵀε − (1/(2γ²)) B Bᵀ.
Eigen::MatrixXd chain_theorem2_P(const ChainDissipationModel& m, const TaskJacobian& J_y, const TaskJacobian& J_tool,
                                 const Eigen::MatrixXd& M, double gamma);
/// γ_min = √(λ_max(BBᵀ, A) / 2) with A = Q − ½ εᵀε ≻ 0; nullopt when A is not positive definite.
std::optional<double> chain_gamma_min(const ChainDissipationModel& m, const TaskJacobian& J_y,
                                      const TaskJacobian& J_tool, const Eigen::MatrixXd& M);
/// ½ εᵀε, (n + 2) × (n + 2) diagonal: the controlled output's part of P.
Eigen::MatrixXd chain_half_output_weight(const ChainDissipationModel& m);

}  // namespace visforce
