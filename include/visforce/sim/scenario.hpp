#pragma once
// A scenario: one closed-loop experiment as plain data (the plant, the controller, the initial
// state, how to simulate it and what to certify). io/scenario_file.hpp reads and writes it.
#include <optional>
#include <string>
#include <vector>

#include "visforce/sim/analysis_settings.hpp"
#include "visforce/sim/closed_loop.hpp"
#include "visforce/core/controller.hpp"
#include "visforce/core/robot_description.hpp"
#include "visforce/sim/mujoco_options.hpp"
#include "visforce/sim/sensing.hpp"
#include "visforce/sim/simulation.hpp"
#include "visforce/sim/vision_options.hpp"

namespace visforce {

/// `arm: {urdf: ...}`: the arm loaded from URDF in place of the closed-form TwoLinkArm, a planar
/// chain of n joints (chain/, docs/planar-chain.md). What has one entry per joint has n here; the
/// scenario's two-entry fields of the same keys (controller.K_xi, K_p, initial.q, dq,
/// analysis.eps_xi) keep their defaults and are not used.
struct UrdfArm {
  RobotDescription robot;     ///< urdf as an absolute path; gravity in Σ_w
  int dof = 0;                ///< n, the chain's joints
  Eigen::VectorXd K_xi, K_p;  ///< controller.K_xi, controller.K_p
  Eigen::VectorXd q0, dq0;    ///< initial.q, initial.dq
  Eigen::VectorXd eps_xi;     ///< analysis.eps_xi
  /// analysis.region.joints: the box certify samples, one [lo, hi] per joint (default: the URDF's
  /// limits, a continuous joint's [−π, π]); analysis.region.samples: how many configurations.
  Eigen::VectorXd region_lower, region_upper;
  std::size_t region_samples = 4096;
  /// sensing.torque_limit, one per joint (+inf: none), with `sensing`.
  Eigen::VectorXd torque_limit;
};

/// A fully resolved scenario: every default filled in.
struct Scenario {
  std::string name;
  PlantParameters plant;
  ControllerParameters controller;  ///< the controller's own model is a copy of the plant's
  Vec2 q0{0.0, 0.0};
  Vec2 dq0{0.0, 0.0};
  SimulationOptions simulation;
  OutputWeights weights;
  std::optional<double> gamma;  ///< γ of Theorem 2, when the scenario states one
  bool has_disturbance = false;
  JointRegion region;          ///< analysis.region: where `certify` checks Theorem 2
  WorstCaseOptions worst_case; ///< analysis.worst_case: the family of the lower-bound search
  SimulationPlant plant_kind = SimulationPlant::analytic;  ///< simulation.plant
  MujocoOptions mujoco;        ///< simulation.mujoco_*: used when plant_kind is mujoco
  std::optional<SensingOptions> sensing;  ///< absent: the paper's continuous loop
  VisionOptions vision;  ///< camera.source and the rendered camera's settings (sampled loops only)
  std::optional<MarginsOptions> margins;  ///< analysis.margins, when the file gives it (else defaults)
  std::optional<double> rho_max;  ///< analysis.rho_max, when the file gives it (else kDefaultRhoMax)
  std::optional<UrdfArm> urdf_arm;  ///< arm.urdf: a URDF arm (plant.arm and controller.arm unused)
};

/// Throws std::invalid_argument naming `what` when the scenario's arm is a URDF arm (arm.urdf): what
/// runs on the closed-form TwoLinkArm only, so far (docs/planar-chain.md says what does run on one).
void require_closed_form_arm(const Scenario& scenario, const std::string& what);
/// Throws std::invalid_argument naming simulation.plant unless the scenario runs on the analytic
/// plant: the analyses simulate the model the theorems are about, and never silently another plant.
void require_analytic_plant(const Scenario& scenario, const char* what);

/// The run the estimated loop's two-channel certificate is about (analysis/certify.hpp, and
/// chain/chain_certify.hpp on a URDF arm): the scenario's continuous loop (no `sensing`) with
/// target_velocity estimated, `image: frame` and ẑ_wo = z_wo. Appends to `not_covered` each of the
/// scenario's settings it leaves out.
Scenario estimated_certificate_run(const Scenario& scenario, std::vector<std::string>& not_covered);

/// The simulation a scenario describes, ready to run. Throws for a URDF arm's scenario
/// (require_closed_form_arm): its loop is the chain layer's (chain/chain_scenario.hpp).
ClosedLoop make_closed_loop(const Scenario& scenario);
LoopState initial_state(const Scenario& scenario);

}  // namespace visforce
