#pragma once
// The estimated loop's dissipation inequality, with a separately weighted supply rate
// (docs/implementable-loop.md, "The estimated loop"). With ṗ̂_wo fed forward, only ṗ̂_wo,y enters
// ṡ (18), so the ξ-row sees the estimation error e_v,y = ẏ_wo − ẏ̂_wo and nothing else of it:
//   V̇ = −xᵀQx + xᵀB_w w + xᵀb_e e_v,y,   w = [d; ṗ_wo],
//   B_w = the known loop's B,   b_e = [−(λ/z_wo) M K_p J_pᵀ K_Fc e_y; 0] = [−M K_p J_pᵀ K_Fc K_xy e_y; 0],
// and completing squares in each channel gives
//   V̇ + ½‖z‖² − (γ_w²/2)‖w‖² − (γ_e²/2) e_v,y² ≤ −xᵀ P x,
//   P(γ_w, γ_e) = Q − ½ εᵀε − B_w B_wᵀ/(2γ_w²) − b_e b_eᵀ/(2γ_e²).
// A certificate of the continuous loop with the estimator's error as an input, not of the sampled
// one; with `image: predicted` the position error enters s too, which this does not cover.
#include <cstddef>
#include <optional>
#include <vector>

#include "visforce/analysis/dissipation.hpp"
#include "visforce/core/arm.hpp"
#include "visforce/sim/analysis_settings.hpp"

namespace visforce {

/// b_e: the column through which e_v,y enters V̇. The loop of `m` is not consulted.
Vec4 estimation_error_B(const DissipationModel& m, const Mat2& J_p, const Mat2& M);
/// B_w: the known loop's B (the paper's (29)), whatever the loop of `m`.
Mat4 estimated_loop_B_w(const DissipationModel& m, const Mat2& J_p, const Mat2& M);
/// P(γ_w, γ_e) = Q − ½ εᵀε − B_w B_wᵀ/(2γ_w²) − b_e b_eᵀ/(2γ_e²).
Mat4 two_channel_P(const DissipationModel& m, const Mat2& J_p, const Mat2& M, double gamma_w, double gamma_e);

/// γ_e(q; γ_w), the smallest γ_e with P(γ_w, γ_e) ⪰ 0. With A' = Q − ½εᵀε − B_w B_wᵀ/(2γ_w²) ≻ 0,
/// P ⪰ 0 ⇔ A' ⪰ b_e b_eᵀ/(2γ_e²) ⇔ 2γ_e² ≥ λ_max(b_e b_eᵀ, A') = b_eᵀ A'⁻¹ b_e (rank one).
/// nullopt when A' is not positive definite (γ_w at or below the known loop's γ_min at q, or
/// Q − ½εᵀε indefinite): then no γ_e works.
std::optional<double> gamma_e_min(const DissipationModel& m, const Mat2& J_p, const Mat2& M, double gamma_w);

/// The estimated loop's certificate over a set of configurations, at one γ_w.
struct TwoChannelScan {
  double gamma_w = 0;
  std::size_t used = 0;             ///< configurations with |det J_p| >= min_det
  std::size_t excluded = 0;         ///< left out for |det J_p| < min_det
  std::size_t not_certifiable = 0;  ///< A' not ≻ 0: no γ_e there
  double min_abs_det_J = 0;         ///< over every configuration, used or not [m^2]
  /// max of γ_e(q; γ_w) over the certifiable configurations, and where; nullopt if none is.
  std::optional<double> gamma_e_certifiable;
  Vec2 gamma_e_worst_q{0, 0};
  /// the configuration where A' is least positive definite, when some is not certifiable
  std::optional<Vec2> worst_uncertifiable_q;

  /// The γ_e that holds over the whole set at γ_w: nullopt when some configuration has none.
  std::optional<double> gamma_e() const {
    return not_certifiable == 0 ? gamma_e_certifiable : std::nullopt;
  }
};

TwoChannelScan scan_two_channel(const DissipationModel& m, const TwoLinkArm& arm,
                                const std::vector<Vec2>& configurations, double min_det, double gamma_w);
/// The same over a grid.
TwoChannelScan scan_two_channel(const DissipationModel& m, const TwoLinkArm& arm, const JointRegion& region,
                                double gamma_w);

}  // namespace visforce
