#pragma once
// A lower bound on the true L2 gain from w to z: the largest empirical ratio √(∫‖z‖²/∫‖w‖²) over a
// family of disturbances, each applied from x(0) = 0.
#include <array>
#include <string>
#include <vector>

#include "visforce/sim/scenario.hpp"
#include "visforce/sim/analysis_settings.hpp"
#include "visforce/analysis/progress.hpp"

namespace visforce {

/// The scenario moved to its equilibrium at q(0): q̇(0) = 0, the wall's rest point placed so that
/// F(0) = (F_dx, 0) and the target so that c_ey(0) = 0, so x(0) = 0. Static target, no disturbance.
Scenario at_equilibrium(const Scenario& scenario);

/// The frequencies of the search, log-spaced over the range, ends included.
std::vector<double> worst_case_frequencies(const WorstCaseOptions& options);

/// Runs the family on the equilibrium of `scenario` (analytic plant only) with the controller's target_velocity set to
/// `loop` (the continuous loop; the estimated one with its observer on the exact image, as
/// simulate_observed). A URDF arm's scenario (arm.urdf) runs on its chain, from chain_at_equilibrium
/// (known and unknown loops). Probes run in parallel; the result does not depend on the thread count.
/// `progress` is told of each finished probe (3 per frequency).
WorstCaseResult worst_case_search(const Scenario& scenario, TargetVelocity loop, const WorstCaseOptions& options,
                                  const ProgressCallback& progress = {});

}  // namespace visforce
