#pragma once
// Theorem 1's preconditions and Theorem 2's certificate over a set of configurations: the samples of
// a run, or a grid over joint space.
#include <array>
#include <optional>
#include <vector>

#include "visforce/core/arm.hpp"
#include "visforce/analysis/dissipation.hpp"
#include "visforce/sim/analysis_settings.hpp"

namespace visforce {

/// Theorem 1 and 2 over a set of configurations.
struct ConfigurationScan {
  std::size_t used = 0;             ///< configurations with |det J_p| >= min_det
  std::size_t excluded = 0;         ///< left out for |det J_p| < min_det
  std::size_t not_certifiable = 0;  ///< no γ makes P ⪰ 0 there
  double min_abs_det_J = 0;         ///< over every configuration, used or not [m^2]
  /// max of γ_min(q) over the certifiable configurations, and where; nullopt if none is.
  std::optional<double> gamma_min_certifiable;
  Vec2 gamma_worst_q{0, 0};
  /// the configuration where Q − ½εᵀε is least positive definite, when some is not certifiable
  std::optional<Vec2> worst_uncertifiable_q;
  /// the smallest eigenvalue of P(γ) at the given γ over the used configurations, and where
  std::optional<double> P_min_eig;
  Vec2 P_min_q{0, 0};

  /// The γ that holds over the whole set: the largest γ_min, or nullopt when some configuration
  /// has no γ at all (or none was used).
  std::optional<double> gamma_min() const {
    return not_certifiable == 0 ? gamma_min_certifiable : std::nullopt;
  }
  /// γ works everywhere in the set: every used configuration certifiable and P(γ) ⪰ 0 there.
  bool holds() const { return P_min_eig.has_value() && *P_min_eig >= 0.0 && not_certifiable == 0; }
};

/// Scans `configurations` (joint angles) with the loop `m` of the arm `arm`; `gamma` is the γ at
/// which P's smallest eigenvalue is reported (none: not reported).
ConfigurationScan scan_configurations(const DissipationModel& m, const TwoLinkArm& arm,
                                      const std::vector<Vec2>& configurations, double min_det,
                                      std::optional<double> gamma);
/// The same over a grid.
ConfigurationScan scan_region(const DissipationModel& m, const TwoLinkArm& arm, const JointRegion& region,
                              std::optional<double> gamma);

}  // namespace visforce
