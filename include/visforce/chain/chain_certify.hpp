#pragma once
// `visforce certify` on a URDF arm (arm.urdf): Theorems 1 and 2 for the known and the unknown loop on
// the planar chain, along each loop's run and over a seeded sample of a box of joint space
// (docs/planar-chain.md). The two-link arm's worst-case search and estimated loop are not part of it yet.
#include <cstdint>
#include <optional>
#include <string>

#include "visforce/chain/chain_certificate.hpp"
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

struct ChainCertificate {
  std::string scenario;
  std::optional<double> gamma;        ///< the scenario's γ
  Eigen::VectorXd region_lower, region_upper;  ///< the box sampled (analysis.region.joints)
  std::size_t region_samples = 0;     ///< configurations drawn from it (analysis.region.samples)
  std::uint64_t region_seed = 0;      ///< their seed
  double min_manipulability = 0;      ///< analysis.region.min_det: below it a configuration is excluded
  ChainLoopCertificate known, unknown;
};

/// The seed of the region's sample.
inline constexpr std::uint64_t kChainRegionSeed = 26;

/// Runs the scenario with each loop on its URDF arm and certifies them, over analysis.region.samples
/// configurations of the box analysis.region.joints. Throws std::invalid_argument for a scenario
/// without arm.urdf, or on the MuJoCo plant (require_analytic_plant).
ChainCertificate certify_chain(const Scenario& scenario, std::uint64_t seed = kChainRegionSeed);

/// The claim `visforce certify` gates on, as for the two-link arm (certificate_holds): the known loop's
/// K ≻ 0, and P(γ) ⪰ 0 at every used configuration along its run and over the sample at the
/// scenario's γ, or (without one) γ_min existing on both.
bool chain_certificate_holds(const ChainCertificate& certificate);

}  // namespace visforce
