#pragma once
// `visforce certify`: what Theorems 1 and 2 guarantee for a scenario's arm and gains, along its run
// and over a region of joint space, for the loop the paper analyses (target velocity known) and the
// implementable one (unknown), next to what the simulation measures; and the estimated loop's
// two-channel certificate (two_channel.hpp) next to its continuous run.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visforce/analysis/certificate.hpp"
#include "visforce/analysis/progress.hpp"
#include "visforce/analysis/two_channel.hpp"
#include "visforce/sim/scenario.hpp"
#include "visforce/analysis/worst_case.hpp"

namespace visforce {

struct LoopCertificate {
  TargetVelocity loop = TargetVelocity::known;
  RunStatus run_status = RunStatus::ok;
  double z_energy = 0, w_energy = 0, V_initial = 0;
  std::optional<double> empirical_l2_gain;  ///< √(∫‖z‖²/∫‖w‖²); none when w = 0
  double K_min_eig = 0;                     ///< Theorem 1: K ≻ 0
  ConfigurationScan trajectory;             ///< over the run's output samples
  ConfigurationScan region;                 ///< over analysis.region
  WorstCaseResult worst_case;
};

/// The estimated loop's certificate: V̇ ≤ ½(γ_w²‖w‖² + γ_e² e_v,y² − ‖z‖²) wherever P(γ_w, γ_e) ⪰ 0,
/// so along a run inside the region ∫‖z‖² ≤ 2(V(0) − V(T)) + γ_w² ∫‖w‖² + γ_e² ∫e_v,y². The run is
/// the continuous loop (no `sensing`) with the observer of controller.observer taking the exact image
/// at observer.rate, `image: frame` and ẑ_wo = z_wo, which is what the certificate covers.
struct EstimatedLoopCertificate {
  /// γ_w: given, or 1.01 × the known loop's γ_min over the region; none when that has no γ.
  std::optional<double> gamma_w;
  bool gamma_w_given = false;
  RunStatus run_status = RunStatus::ok;
  double z_energy = 0;               ///< ∫‖z‖² dt
  double w_energy = 0;               ///< ∫‖(d, ṗ_wo)‖² dt
  double e_energy = 0;               ///< ∫ e_v,y² dt, the error the controller feeds forward [m²/s]
  double velocity_error_energy = 0;  ///< ∫‖e_v‖² dt, both components [m²/s]
  double V_initial = 0, V_final = 0;
  std::optional<double> empirical_l2_gain;  ///< √(∫‖z‖²/∫‖w‖²); none when w = 0
  TwoChannelScan trajectory;  ///< over the run's output samples (empty without γ_w)
  TwoChannelScan region;      ///< over analysis.region (empty without γ_w)
  /// The scenario's settings the certified run leaves out (e.g. "controller.image = predicted").
  std::vector<std::string> not_covered;
};

struct Certificate {
  std::string scenario;
  std::optional<double> gamma;  ///< the scenario's γ
  LoopCertificate known, unknown;
  std::optional<EstimatedLoopCertificate> estimated;  ///< none when CertifyOptions::estimated is false
};

struct CertifyOptions {
  bool worst_case = true;  ///< false skips the search
  bool estimated = true;   ///< false skips the estimated loop's run and certificate
  /// γ_w of the estimated loop's certificate, > 0; none: 1.01 × the known loop's γ_min over the region.
  std::optional<double> gamma_w;
  /// Told of each finished probe of the worst-case search, the known loop's then the unknown's.
  ProgressCallback progress;
};

/// Simulates the scenario with each loop and certifies them. Throws std::invalid_argument for a
/// scenario on the MuJoCo plant (require_analytic_plant) or a γ_w that is not finite and > 0.
Certificate certify(const Scenario& scenario, const CertifyOptions& options);
/// The same with the default γ_w.
Certificate certify(const Scenario& scenario, bool worst_case = true);

/// The claim `visforce certify` gates on: the paper's certificate for the loop it analyses (known
/// target velocity, (21)): Theorem 1's K ≻ 0, and Theorem 2's P(γ) ⪰ 0 at every used configuration
/// along the run and over analysis.region, at the scenario's γ, or (without one) at some γ (γ_min
/// exists on both). The unknown and estimated loops are reported beside it, not gated on.
bool certificate_holds(const Certificate& certificate);

nlohmann::ordered_json certificate_json(const Certificate& certificate);
/// A short table a person reads at a glance.
std::string certificate_table(const Certificate& certificate);

}  // namespace visforce
