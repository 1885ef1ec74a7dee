#pragma once
// `visforce certify`: what Theorems 1 and 2 guarantee for a scenario's arm and gains, along its run
// and over a region of joint space, for the loop the paper analyses (target velocity known) and the
// implementable one (unknown), next to what the simulation measures.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "visforce/analysis/certificate.hpp"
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

struct Certificate {
  std::string scenario;
  std::optional<double> gamma;  ///< the scenario's γ
  LoopCertificate known, unknown;
};

/// Simulates the scenario with each loop and certifies both. `worst_case` false skips the search.
/// Throws std::invalid_argument for a scenario on the MuJoCo plant (require_analytic_plant).
Certificate certify(const Scenario& scenario, bool worst_case = true);

nlohmann::ordered_json certificate_json(const Certificate& certificate);
/// A short table a person reads at a glance.
std::string certificate_table(const Certificate& certificate);

}  // namespace visforce
