#pragma once
// The estimated loop's dissipation inequality on a planar chain of n joints, with a separately
// weighted supply rate (docs/implementable-loop.md, "The estimated loop"; analysis/two_channel.hpp
// for the two-link arm). With ṗ̂_wo fed forward only ṗ̂_wo,y enters ṡ (18), so the ξ-row sees the
// estimation error e_v,y = ẏ_wo − ẏ̂_wo and nothing else of it:
//   V̇ = −xᵀQx + xᵀB_w w + xᵀb_e e_v,y,   x = [ξ (n); s (2)],   w = [d; ṗ_wo],
//   B_w = the known loop's B (chain_dissipation.hpp),   b_e = [−M K_p J_yᵀ K_Fc K_xy e_y; 0],
// and completing squares in each channel gives
//   V̇ + ½‖z‖² − (γ_w²/2)‖w‖² − (γ_e²/2) e_v,y² ≤ −xᵀ P x,
//   P(γ_w, γ_e) = Q − ½ εᵀε − B_w B_wᵀ/(2γ_w²) − b_e b_eᵀ/(2γ_e²).
#include <optional>

#include <Eigen/Core>

#include "visforce/chain/chain_dissipation.hpp"

namespace visforce {

/// b_e, n + 2 entries: the column through which e_v,y enters V̇. m.loop is not consulted.
Eigen::VectorXd chain_estimation_error_B(const ChainDissipationModel& m, const TaskJacobian& J_y, const Eigen::MatrixXd& M);
/// B_w: the known loop's B, whatever m.loop.
Eigen::MatrixXd chain_estimated_loop_B_w(const ChainDissipationModel& m, const TaskJacobian& J_y,
                                         const TaskJacobian& J_tool, const Eigen::MatrixXd& M);
/// P(γ_w, γ_e) = Q − ½ εᵀε − B_w B_wᵀ/(2γ_w²) − b_e b_eᵀ/(2γ_e²).
Eigen::MatrixXd chain_two_channel_P(const ChainDissipationModel& m, const TaskJacobian& J_y, const TaskJacobian& J_tool,
                                    const Eigen::MatrixXd& M, double gamma_w, double gamma_e);
/// γ_e(q; γ_w), the smallest γ_e with P(γ_w, γ_e) ⪰ 0: with A' = Q − ½εᵀε − B_w B_wᵀ/(2γ_w²) ≻ 0,
/// 2γ_e² = b_eᵀ A'⁻¹ b_e (rank one). nullopt when A' is not positive definite (γ_w at or below the
/// known loop's γ_min at q, or Q − ½εᵀε indefinite): then no γ_e works.
std::optional<double> chain_gamma_e_min(const ChainDissipationModel& m, const TaskJacobian& J_y,
                                        const TaskJacobian& J_tool, const Eigen::MatrixXd& M, double gamma_w);

}  // namespace visforce
