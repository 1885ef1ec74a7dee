#pragma once
// The MuJoCo plant of a three-dimensional scenario (docs/three-d.md, "On MuJoCo"): MuJoCo compiles
// the scenario's URDF, and the model gets the wall of any orientation as a frictionless plane, the tip
// sphere at the tool frame, the eye-in-hand camera at the camera frame and the target as a disc on the
// wall; the closed loop runs SpatialController every MuJoCo step. Built with VISFORCE_WITH_URDF.
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "visforce/config.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/spatial/spatial_scenario.hpp"

namespace visforce {

/// The scenario's arm as a compiled MuJoCo model: the MJCF is written from MuJoCo's own compile of the
/// URDF as for the planar chain (mujoco_chain_plant.hpp: no shapes, fixed links kept as bodies, the
/// inertials as the file gives them, no joint limit, damping, armature or friction), with
/// - the wall: a plane geom with normal n one tip radius behind the rest surface, so that MuJoCo's
///   penetration of the tip sphere is δ = nᵀ(p_w − p_t), with the contact's S = k_e (1 − d) Â making
///   the steady normal force k_e δ (docs/mujoco-plant.md);
/// - the sites `end_effector` (the tool frame, with the tip sphere, in the body the tool is welded to)
///   and `camera_frame` (the camera's optical frame, with the MuJoCo camera `eye_in_hand` looking
///   along its z), each composed with arm.tool_offset / camera_offset;
/// - the target: a mocap disc of radius 1 cm whose face lies on the wall's rest surface.
class MujocoSpatialModel : public MujocoScene {
 public:
  /// Throws std::invalid_argument when MuJoCo's model of the URDF moves other joints than the
  /// chain's (in its order), a joint has damping, friction, armature or a reference position, or the
  /// base link is not fixed at MuJoCo's world origin; std::runtime_error with MuJoCo's message when
  /// the URDF or the model does not compile.
  /// `link_shapes`: the arm's links drawn as capsules (massless, without contact, in kArmGeomGroup),
  /// for pictures of the arm; its dynamics are the same.
  explicit MujocoSpatialModel(const SpatialScenario& scenario, bool link_shapes = false);

  int dof() const { return n_; }
  int camera_site() const { return camera_site_; }

  /// Sets qpos = q, qvel = q̇ (n entries each; does not run MuJoCo's pipeline).
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& dq);
  /// The force the wall exerts on the tip in Σ_w [N], from mj_contactForce; zero without contact.
  Eigen::Vector3d wall_force() const;

 private:
  int n_ = 0;
  int camera_site_ = -1;
};

/// The MJCF of a three-dimensional scenario's plant (what `visforce export-mjcf` writes).
std::string export_mjcf(const SpatialScenario& scenario);
/// The same with the arm's links drawn (MujocoSpatialModel's link_shapes): the scene its pictures are
/// rendered from.
std::string spatial_scene_mjcf(const SpatialScenario& scenario);

/// What a MuJoCo run of the three-dimensional loop adds to its SpatialSimulationResult.
struct MujocoSpatialRunInfo : MujocoWarningReport {
  SpatialSample final_sample;  ///< every quantity at final_time, from MuJoCo
};

/// The continuous three-dimensional loop on MuJoCo: the planar MuJoCo plant's schedule (one
/// controller update per step, the torque held over it, steps shortened to land on every output
/// sample and breakpoint, MuJoCo's warnings as events), with `loop`'s controller measuring q, q̇ and
/// the tip's contact force from MuJoCo. The sample's plant quantities are MuJoCo's: the tool's and the
/// camera frame's poses and Jacobians (J_y, √det(J_y J_yᵀ), the supply of d), M(q) in V, the images
/// from the camera frame's pose; s, ξ, u and φ are the controller's, as in SpatialClosedLoop. The
/// integrals ∫uᵀν, ∫‖z‖², ∫‖w‖², ∫xᵀBw by the trapezoidal rule over the steps. Contact is unilateral
/// on this plant whatever the scenario's wall says. Events as simulate() gives them. With `sensing`,
/// the sampled loop (docs/three-d.md, "The sampled loop"): SpatialSampledController ticks at step
/// ends (the control period a whole number of steps, else std::invalid_argument), frame j is
/// captured at the first step at or after t_j from MuJoCo's camera pose, its torque held in ctrl.
/// With a `source` (a rendered camera, with `sensing`) frame j is its capture from MuJoCo's state at
/// that step, as simulate_sampled() takes it; the result's camera_frames lists them.
SpatialSimulationResult simulate_mujoco(const SpatialScenario& scenario, MujocoSpatialModel& plant,
                                        const SpatialClosedLoop& loop, MujocoSpatialRunInfo* info = nullptr,
                                        FrameSource* source = nullptr);

/// The largest differences between two runs of the three-dimensional loop on their common samples.
struct SpatialPlantDifference {
  std::size_t samples = 0;
  double max_abs_dq = 0;   ///< max over samples and joints of |Δq| [rad]
  double max_abs_ddq = 0;  ///< |Δq̇| [rad/s]
  Vector6d max_abs_ds = Vector6d::Zero();    ///< per entry of s: [N, px, px, 1, 1, 1]
  double max_abs_dp_tool = 0;                ///< ‖Δp_t‖ [m]
  double max_abs_dtau = 0;                   ///< max over joints of |Δτ| [N m]
  Vector6d final_abs_ds = Vector6d::Zero();  ///< |Δs| at the last common sample
  double final_abs_dq = 0;                   ///< |Δq| at the last common sample [rad]
};
SpatialPlantDifference compare_runs(const SpatialSimulationResult& a, const SpatialSimulationResult& b);

/// summary.json of a MuJoCo run: spatial_run_summary's fields with MuJoCo's final values, the plant,
/// MuJoCo's settings and warnings, and `comparison_with_analytic`, the differences from `analytic`,
/// the same loop on the analytic plant.
nlohmann::ordered_json mujoco_spatial_summary(const SpatialScenario& scenario, const SpatialClosedLoop& loop,
                                              const MujocoSpatialModel& plant, const SpatialSimulationResult& r,
                                              const MujocoSpatialRunInfo& info, const SpatialSimulationResult& analytic);

/// A three-dimensional scenario's MuJoCo run: its result, the analytic plant's run of the same loop and
/// summary.json.
struct MujocoSpatialRun {
  SpatialSimulationResult result;
  SpatialSimulationResult analytic;
  nlohmann::ordered_json summary;
};
/// With a rendered camera each run renders its own frames: `source` MuJoCo's, `twin_source` the
/// analytic twin's (both or neither).
MujocoSpatialRun run_on_mujoco(const SpatialScenario& scenario, const SpatialClosedLoop& loop,
                               FrameSource* source = nullptr, FrameSource* twin_source = nullptr);

}  // namespace visforce
#endif
