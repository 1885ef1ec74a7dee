#pragma once
// `visforce certify` on a URDF arm (arm.urdf): Theorems 1 and 2 for the known and the unknown loop on
// the planar chain, along each loop's run and over a seeded sample of a box of joint space
// (docs/planar-chain.md), and the estimated loop's two-channel certificate (chain_two_channel.hpp). The
// worst-case search is the analysis layer's (worst_case_search), added by `visforce certify`.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "visforce/chain/chain_certificate.hpp"
#include "visforce/chain/chain_two_channel.hpp"
#include "visforce/sim/analysis_settings.hpp"
#include "visforce/sim/events.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce {

struct ChainLoopCertificate {
  TargetVelocity loop = TargetVelocity::known;
  RunStatus run_status = RunStatus::ok;
  double z_energy = 0, w_energy = 0, V_initial = 0;
  std::optional<double> empirical_l2_gain;  ///< √(∫‖z‖²/∫‖w‖²); none when w = 0
  double K_min_eig = 0;                     ///< Theorem 1: K = blockdiag(K_ξ, K_p) ≻ 0
  ChainScan trajectory;                     ///< over the run's output samples
  ChainScan region;                         ///< over the joint-limit sample
  /// The worst-case search's lower bound on the L2 gain (worst_case_search, analysis layer): no
  /// probes when it did not run; certify_chain leaves it empty.
  WorstCaseResult worst_case;
};

/// The estimated loop's certificate on a chain, as EstimatedLoopCertificate on the two-link arm: at
/// γ_w, with γ_e(q; γ_w) over the run's samples and the region's, P(γ_w, γ_e) ⪰ 0 there and so
/// along a run inside the region ∫‖z‖² ≤ 2(V(0) − V(T)) + γ_w² ∫‖w‖² + γ_e² ∫e_v,y². The run is the
/// continuous loop (no `sensing`) with the observer of controller.observer taking the exact image at
/// observer.rate, `image: frame` and ẑ_wo = z_wo.
struct ChainEstimatedCertificate {
  /// γ_w: given, or 1.01 × the known loop's γ_min over the region; none when that has no γ.
  std::optional<double> gamma_w;
  bool gamma_w_given = false;
  RunStatus run_status = RunStatus::ok;
  double z_energy = 0;               ///< ∫‖z‖² dt
  double w_energy = 0;               ///< ∫‖(d, ṗ_wo)‖² dt
  double e_energy = 0;               ///< ∫ e_v,y² dt [m²/s]
  double velocity_error_energy = 0;  ///< ∫‖e_v‖² dt [m²/s]
  double V_initial = 0, V_final = 0;
  std::optional<double> empirical_l2_gain;  ///< √(∫‖z‖²/∫‖w‖²); none when w = 0
  ChainTwoChannelScan trajectory;  ///< over the run's output samples (empty without γ_w)
  ChainTwoChannelScan region;      ///< over the region's sample (empty without γ_w)
  /// The scenario's settings the certified run leaves out (e.g. "controller.image = predicted").
  std::vector<std::string> not_covered;
};

struct ChainCertificate {
  std::string scenario;
  std::optional<double> gamma;        ///< the scenario's γ
  Eigen::VectorXd region_lower, region_upper;  ///< the box sampled (analysis.region.joints)
  std::size_t region_samples = 0;     ///< configurations drawn from it (analysis.region.samples)
  std::uint64_t region_seed = 0;      ///< their seed
  double min_manipulability = 0;      ///< analysis.region.min_det: below it a configuration is excluded
  ChainLoopCertificate known, unknown;
  std::optional<ChainEstimatedCertificate> estimated;  ///< none when ChainCertifyOptions::estimated is false
};

/// The seed of the region's sample.
inline constexpr std::uint64_t kChainRegionSeed = 26;

struct ChainCertifyOptions {
  std::uint64_t seed = kChainRegionSeed;  ///< the region's sample's
  bool estimated = true;  ///< false skips the estimated loop's run and certificate
  /// γ_w of the estimated loop's certificate, > 0; none: 1.01 × the known loop's γ_min over the region.
  std::optional<double> gamma_w;
};

/// Runs the scenario with each loop on its URDF arm and certifies them, over analysis.region.samples
/// configurations of the box analysis.region.joints. Throws std::invalid_argument for a scenario
/// without arm.urdf, on the MuJoCo plant (require_analytic_plant), or for a γ_w not finite and > 0.
ChainCertificate certify_chain(const Scenario& scenario, const ChainCertifyOptions& options = {});

/// The claim `visforce certify` gates on, as for the two-link arm (certificate_holds): the known loop's
/// K ≻ 0, and P(γ) ⪰ 0 at every used configuration along its run and over the sample at the
/// scenario's γ, or (without one) γ_min existing on both.
bool chain_certificate_holds(const ChainCertificate& certificate);

}  // namespace visforce
