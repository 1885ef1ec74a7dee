#pragma once
// Theorem 2 in three dimensions (docs/three-d.md): along the loop V̇ = −xᵀQx + xᵀBw with
// x = [ξ (n); s (6)], w = [d (3); v_o (2)],
//   Q = blockdiag(K_ξ, K_Fc J_y K_p J_yᵀ K_Fc)
//   B = [[J_t,vᵀ, 0], [0, B_s]]                             (known v_o)
//   B = [[J_t,vᵀ, −M K_p J_yᵀ K_Fc B_o], [0, B_s]]           (v_o unknown)
// with B_s = [0; K_c; 0] and B_o = [0; (λ/z_d) I₂; 0]; P(γ) = Q − ½ εᵀε − (1/(2γ²)) B Bᵀ.
#include <optional>

#include <Eigen/Core>

#include "visforce/spatial/spatial_controller.hpp"
#include "visforce/spatial/spatial_loop.hpp"

namespace visforce {

/// The gains, weights and image scale of the inequality; K_ξ, K_p and ε_ξ have n entries.
struct SpatialDissipationModel {
  Eigen::VectorXd K_xi, K_p;
  Vector6d K_Fc = Vector6d::Ones();  ///< the diagonal of blockdiag(k_F, K_c, k_R I₃)
  Eigen::VectorXd eps_xi;
  Vector6d eps_s = Vector6d::Ones();
  double image_scale = 1.0;  ///< λ / z_d [px/m]
  TargetVelocity loop = TargetVelocity::known;

  /// The controller's gains and loop with the output's weights.
  static SpatialDissipationModel from(const SpatialController& controller, const SpatialOutputWeights& weights);
};

/// Q, (n + 6) × (n + 6).
Eigen::MatrixXd spatial_dissipation_Q(const SpatialDissipationModel& m, const TaskJacobian6& J_y);
/// B, (n + 6) × 5; J_tool_v the tool's translational Jacobian (3 × n); M enters only for the unknown loop.
Eigen::MatrixXd spatial_dissipation_B(const SpatialDissipationModel& m, const TaskJacobian6& J_y,
                                      const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& J_tool_v,
                                      const Eigen::MatrixXd& M);
/// P(γ) = Q − ½ εᵀε − (1/(2γ²)) B Bᵀ; γ = +∞ gives Q − ½ εᵀε.
Eigen::MatrixXd spatial_theorem2_P(const SpatialDissipationModel& m, const TaskJacobian6& J_y,
                                   const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& J_tool_v,
                                   const Eigen::MatrixXd& M, double gamma);
/// The smallest γ with P(γ) ⪰ 0 at this configuration; nullopt when Q − ½εᵀε is not positive definite.
std::optional<double> spatial_gamma_min(const SpatialDissipationModel& m, const TaskJacobian6& J_y,
                                        const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& J_tool_v,
                                        const Eigen::MatrixXd& M);

}  // namespace visforce
