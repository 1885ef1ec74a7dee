#pragma once
// `visforce tune`: the gains K_ξ and K_p (and, if asked, K_Fc; ε fixed) that minimise the certified γ
// over the scenario's region, or that maximise the sampled loop's camera delay margin while that γ
// stays within analysis.gamma, within bounds on each gain; on the two-link arm or a planar URDF arm.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "visforce/analysis/margins.hpp"
#include "visforce/sim/scenario.hpp"
#include "visforce/analysis/progress.hpp"

namespace visforce {

enum class TuneObjective {
  gamma,         ///< minimise the region's certified γ (Theorem 2)
  delay_margin,  ///< maximise the camera delay margin subject to that γ <= analysis.gamma
};

struct TuneOptions {
  TuneObjective objective = TuneObjective::gamma;
  TargetVelocity loop = TargetVelocity::unknown;  ///< known or unknown; estimated is refused (two γ's)
  std::array<double, 2> K_xi_bounds{0.1, 100.0};  ///< each element of K_ξ lies in [lo, hi]
  std::array<double, 2> K_p_bounds{0.1, 100.0};   ///< each element of K_p lies in [lo, hi]
  bool tune_K_Fc = false;                         ///< else K_Fc stays the scenario's
  std::array<double, 2> K_Fc_bounds{1e-3, 10.0};  ///< each element of K_Fc lies in [lo, hi]
  /// delay_margin: the surrogate is the largest ρ over latencies in [0, target_latency] [s]; raised
  /// while the exact margin of the optimum reaches it.
  double target_latency = 0.1;
  int global_evaluations = 400;                   ///< NLopt GN_DIRECT_L
  int local_evaluations = 300;                    ///< NLopt LN_SBPLX, from the global optimum
  /// Told of each evaluation of the objective; total is the evaluations planned so far (it grows
  /// when a search is run again) and equals done at the last call.
  ProgressCallback progress;
};

/// One set of gains the search evaluated, for the trade-off between γ and the delay margin.
struct TunePoint {
  Eigen::VectorXd K_xi, K_p;          ///< one entry per joint
  Vec2 K_Fc;
  double gamma = 0;                   ///< the region's certified γ
  double rho = 0;                     ///< ρ at the scenario's rates and latency
  Margin delay_margin;                ///< exact, at the scenario's control and camera rates
  bool frontier = false;              ///< no other point has both a lower γ and a longer margin
};

struct TuneResult {
  TuneObjective objective = TuneObjective::gamma;
  Eigen::VectorXd K_xi_before, K_p_before, K_xi, K_p;  ///< one entry per joint
  Vec2 K_Fc_before, K_Fc;
  std::optional<double> gamma_before;  ///< the region's certified γ; none if not certifiable
  std::optional<double> gamma_after;
  int evaluations = 0;
  Scenario tuned;                      ///< the scenario with the tuned gains, named `<name>_tuned`

  // With a `sensing` section only: the sampled loop at the scenario's rates and latency.
  std::optional<double> rho_before, rho_after;
  std::optional<Margin> margin_before, margin_after;  ///< exact camera delay margins
  /// The bound on ρ every candidate kept: analysis.rho_max (default kDefaultRhoMax).
  double rho_max = kDefaultRhoMax;
  /// The optimum of the first pass (gamma: the continuous optimum, no bound on ρ; delay_margin:
  /// ρ < 1) had ρ > rho_max and was dropped for a second pass with ρ <= rho_max (its gains and ρ).
  bool continuous_optimum_cut = false;
  Eigen::VectorXd K_xi_continuous, K_p_continuous;
  Vec2 K_Fc_continuous;
  double rho_continuous = 0;
  /// With sensing, what the margin cost: the objective (gamma: the region's certified γ;
  /// delay_margin: the exact camera delay margin [s], 0 when unstable at zero latency) at the first
  /// pass's optimum and at the result. Equal when nothing was cut and the search kept its optimum.
  std::optional<double> objective_unconstrained, objective_after;
  /// The result has ρ <= rho_max (and for delay_margin γ <= analysis.gamma); false when no evaluated
  /// gains did (the result is then the least infeasible point the search found, not an answer).
  bool feasible = true;
  double target_latency = 0;           ///< delay_margin: the surrogate's last target [s]
  std::vector<TunePoint> tradeoff;     ///< evaluated points with exact margins, by increasing γ
};

/// Works on the controller's model alone and never simulates, so the gains it finds hold whichever
/// plant the scenario names. Throws std::invalid_argument naming the key when a bound has lo <= 0
/// or lo > hi, when analysis.rho_max lies outside (0, 1), or when delay_margin lacks `sensing` or
/// analysis.gamma. The sampled loop is that of the analytic model linearised at its equilibrium
/// (visforce margins). On a URDF arm (arm.urdf) each of K_ξ's and K_p's n entries is searched, the
/// region is certify's seeded sample of analysis.region.joints (kChainRegionSeed), and the sampled
/// loop is linearised at chain_equilibrium's posture with the self-motion left out (chain_margins.hpp).
TuneResult tune(const Scenario& scenario, const TuneOptions& options);

/// tune.json: the scenario, the loop, the bounds, the gains and γ before and after, the evaluations;
/// for a sampled scenario or the delay_margin objective also the objective, K_Fc, ρ, the camera
/// delay margins, feasibility, rho_max, the margin's cost (margin_cost) and the continuous optimum
/// when it was cut.
nlohmann::ordered_json tune_json(const Scenario& scenario, const TuneOptions& options, const TuneResult& result);

/// tradeoff.csv: K_xi1,K_xi2,K_p1,K_p2,K_Fc1,K_Fc2,gamma,rho,delay_margin,frontier (on n joints
/// K_xi1..K_xin, K_p1..K_pn); delay_margin is empty where the margin has no value (unstable at zero
/// latency, or stable up to max_latency).
std::string tradeoff_csv(const TuneResult& result);

}  // namespace visforce
