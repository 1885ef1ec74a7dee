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
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "visforce/chain/chain_dissipation.hpp"
#include "visforce/chain/planar_chain.hpp"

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

/// The estimated loop's certificate over a set of configurations at one γ_w (TwoChannelScan's
/// counterpart for n joints).
struct ChainTwoChannelScan {
  double gamma_w = 0;
  std::size_t used = 0;             ///< configurations with √det(J_y J_yᵀ) >= min_det
  std::size_t excluded = 0;         ///< left out below it
  std::size_t not_certifiable = 0;  ///< A' not ≻ 0: no γ_e there
  double min_manipulability = 0;    ///< over every configuration, used or not [m^2]
  /// max of γ_e(q; γ_w) over the certifiable configurations, and where; nullopt if none is.
  std::optional<double> gamma_e_certifiable;
  Eigen::VectorXd gamma_e_worst_q;
  /// the configuration where A' is least positive definite, when some is not certifiable
  std::optional<Eigen::VectorXd> worst_uncertifiable_q;

  /// The γ_e that holds over the whole set at γ_w: nullopt when some configuration has none.
  std::optional<double> gamma_e() const { return not_certifiable == 0 ? gamma_e_certifiable : std::nullopt; }
};

ChainTwoChannelScan scan_chain_two_channel(const ChainDissipationModel& m, const PlanarChain& arm,
                                           const std::vector<Eigen::VectorXd>& configurations, double min_det,
                                           double gamma_w);

}  // namespace visforce
