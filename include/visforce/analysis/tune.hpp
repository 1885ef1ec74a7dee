#pragma once
// `visforce tune`: the gains K_ξ and K_p (K_Fc and ε fixed) that minimise the certified γ over the
// scenario's region, within bounds on each gain.
#include <array>
#include <optional>
#include <string>

#include "visforce/sim/scenario.hpp"

namespace visforce {

struct TuneOptions {
  TargetVelocity loop = TargetVelocity::unknown;
  std::array<double, 2> K_xi_bounds{0.1, 100.0};  ///< each element of K_ξ lies in [lo, hi]
  std::array<double, 2> K_p_bounds{0.1, 100.0};   ///< each element of K_p lies in [lo, hi]
  int global_evaluations = 400;                   ///< NLopt GN_DIRECT_L
  int local_evaluations = 300;                    ///< NLopt LN_SBPLX, from the global optimum
};

struct TuneResult {
  Vec2 K_xi_before, K_p_before, K_xi, K_p;
  std::optional<double> gamma_before;  ///< the region's certified γ; none if not certifiable
  std::optional<double> gamma_after;
  int evaluations = 0;
  Scenario tuned;                      ///< the scenario with the tuned gains, named <name>_tuned
};

/// Works on the controller's model alone and never simulates, so the gains it finds hold whichever
/// plant the scenario names. Throws std::invalid_argument naming the bound when lo <= 0 or lo > hi.
TuneResult tune(const Scenario& scenario, const TuneOptions& options);

}  // namespace visforce
