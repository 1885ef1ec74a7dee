#pragma once
// The MuJoCo plant of a scenario's URDF arm (arm.urdf): MuJoCo compiles the same URDF the chain
// layer loads, and the model gets the wall (8), the tip sphere at the tool frame and the target of
// the two-link plant (mujoco_plant.hpp); the closed loop runs the chain's ChainController (19), (26)
// every MuJoCo step (docs/mujoco-plant.md, "URDF arms"). Built with VISFORCE_WITH_URDF.
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "visforce/config.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/scenario.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/chain/chain_controller.hpp"
#include "visforce/chain/chain_loop.hpp"
#include "visforce/chain/chain_simulation.hpp"

namespace visforce {

/// The scenario's URDF arm as a compiled MuJoCo model. The MJCF is written from MuJoCo's own compile
/// of the URDF (its <visual> and <collision> shapes left out, fixed links kept as bodies, the
/// inertials as the file gives them): every body's pose and inertial and every joint's axis, to 17
/// digits, with no joint limit, damping, armature or friction; the tip sphere and the end_effector
/// site at the tool frame's origin, in the body the tool is fixed to (its Â gives S).
class MujocoChainModel : public MujocoScene {
 public:
  /// Throws std::invalid_argument when the scenario has no URDF arm, the wall has a tangential
  /// stiffness, MuJoCo's model of the URDF moves other joints than the chain's (in its order), a
  /// joint of the URDF has damping or friction (`<dynamics>`: neither model of the arm has them, so
  /// they are refused rather than dropped), or the base link is not fixed at MuJoCo's world origin;
  /// std::runtime_error with MuJoCo's message when the URDF or the model does not compile.
  explicit MujocoChainModel(const Scenario& scenario);

  int dof() const { return n_; }
  int camera_body() const { return camera_body_; }  ///< the camera frame's body

  /// Sets qpos = q, qvel = q̇ (n entries each; does not run MuJoCo's pipeline).
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& dq);

 private:
  int n_ = 0;
  int camera_body_ = -1;
};

/// What a MuJoCo run of a URDF arm adds to its ChainSimulationResult.
struct MujocoChainRunInfo : MujocoWarningReport {
  ChainSample final_sample;  ///< every quantity at final_time, from MuJoCo
};

/// The continuous loop on the MuJoCo model of a URDF arm: the two-link MuJoCo plant's schedule
/// (simulate_mujoco: one controller update per step, steps shortened to land on every output sample
/// and breakpoint, the integrals by the trapezoidal rule, MuJoCo's warnings as events) with
/// `controller` measuring q, q̇ and the tip's contact force from MuJoCo, and the image (4) from the
/// camera frame's pose in MuJoCo. Events as simulate() gives them for the chain (AssumptionMonitor,
/// with √det(J_y J_yᵀ) from MuJoCo's Jacobians); contact is unilateral, as on the two-link plant.
/// With a `source` (a rendered camera, sampled loop only) each frame comes from it, posed from
/// MuJoCo's state at the step where the frame is captured; the result's camera_frames lists them.
ChainSimulationResult simulate_mujoco(const Scenario& scenario, MujocoChainModel& plant, const ChainController& controller,
                                      MujocoChainRunInfo* info = nullptr, FrameSource* source = nullptr);

/// The largest differences between two runs of a URDF arm on their common output samples: as
/// compare_runs of two-link runs, over every joint, with the tool's position for p_wc.
PlantDifference compare_runs(const ChainSimulationResult& a, const ChainSimulationResult& b);

/// summary.json of a MuJoCo run of a URDF arm: chain_run_summary's fields (final values from
/// MuJoCo's state), the plant and its settings, MuJoCo's warnings and `comparison_with_analytic`,
/// the differences from `analytic`, `loop`'s run on the analytic plant.
nlohmann::ordered_json mujoco_run_summary(const Scenario& scenario, const MujocoChainModel& plant,
                                          const ChainSimulationResult& r, const MujocoChainRunInfo& info,
                                          const ChainClosedLoop& loop, const ChainSimulationResult& analytic);

/// A URDF arm's MuJoCo run: its result, the analytic plant's run of `loop` (the scenario's chain
/// loop) and summary.json.
struct MujocoChainRun {
  ChainSimulationResult result;
  ChainSimulationResult analytic;
  nlohmann::ordered_json summary;
};
/// `source` and `analytic_source` are the frames of the MuJoCo run and of its analytic twin (both
/// or neither; camera.source: rendered).
MujocoChainRun run_on_mujoco(const Scenario& scenario, const ChainClosedLoop& loop, FrameSource* source = nullptr,
                             FrameSource* analytic_source = nullptr);

}  // namespace visforce
#endif
