#pragma once
// The MuJoCo plant: the scenario's arm (1)-(3), wall (8), end-effector and target built as a MuJoCo
// model, and the closed loop with the same PassivityController (19), (26) as the analytic plant.
// MuJoCo's own types stay out of this header: they are opaque pointers here.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visforce/sim/scenario.hpp"
#include "visforce/sim/simulation.hpp"

struct mjModel_;
struct mjData_;

namespace visforce {

/// Radius of the tip sphere at the end-effector [m]. The wall's plane geom lies one radius in front
/// of the undeformed surface x0, so that MuJoCo's penetration equals x0 − x of the sphere's centre.
inline constexpr double kMujocoTipRadius = 0.01;
/// Constant impedance d of the contact (solimp[0] = solimp[1]): MuJoCo's smallest. The steady
/// contact force is then S · pen / ((1 − d) Â), a nearly ideal linear spring (docs/mujoco-plant.md).
inline constexpr double kMujocoImpedance = 1e-4;

/// Half the thickness of the target's disc [m]: its face lies on the target plane at depth z_wo, and
/// so thin that its rim, seen at the edge of the view, widens the disc's image by under 0.01 px.
inline constexpr double kTargetDiscHalfHeight = 1e-5;
/// Geom group of the arm (links and tip): the eye-in-hand camera, which sits in the arm's plane,
/// does not render it.
inline constexpr int kArmGeomGroup = 1;

/// The MJCF text of the scenario's plant with solref = (−S, 0): S is solref's direct stiffness.
/// Besides the dynamics it is the rendered camera's scene (docs/vision.md): the eye-in-hand camera
/// with the field of view of λ and camera.image_size, the target as a disc of target.appearance on
/// the target plane, a plain background just behind that plane, and one directional light from
/// the camera's side with no headlight, so that a face of the plane of motion is seen in exactly
/// its colour. None of it collides or has mass: the dynamics do not see it.
std::string mjcf_text(const Scenario& scenario, double solref_stiffness);

/// Compiles MJCF text through MuJoCo's virtual file system (nothing is written to disk). The caller
/// owns the model (mj_deleteModel). Throws std::runtime_error with MuJoCo's message when it fails.
mjModel_* compile_mjcf(const std::string& xml);

/// What every plant's compiled model holds, whatever the arm: MuJoCo's model and data, the MJCF text,
/// the contact's S = k_ex (1 − d) Â with Â = body_invweight0 of the tip's body (so that the steady
/// contact force is k_ex · penetration), the tip, the wall, the end-effector site and the target's
/// mocap body, and the warnings MuJoCo raised while compiling.
class MujocoScene {
 public:
  mjModel_* model() { return m_.get(); }
  const mjModel_* model() const { return m_.get(); }
  mjData_* data() { return d_.get(); }
  const mjData_* data() const { return d_.get(); }

  /// The MJCF this model was compiled from (what `visforce export-mjcf` writes).
  const std::string& xml() const { return xml_; }
  double solref_stiffness() const { return S_; }  ///< S = −solref[0]
  double inverse_weight() const { return A_; }    ///< Â = body_invweight0 of the tip's body [1/kg]
  double wall_surface() const { return x0_; }     ///< x0 [m]

  int tip_body() const { return tip_body_; }
  int tip_geom() const { return tip_geom_; }
  int wall_geom() const { return wall_geom_; }
  int end_effector_site() const { return site_; }
  int target_mocap() const { return mocap_; }

  /// The force the wall exerts on the tip in Σ_w [N], from mj_contactForce; zero without contact.
  Vec2 contact_force() const;
  /// Whether MuJoCo reports a tip–wall contact.
  bool has_contact() const;

  /// Warnings MuJoCo raised while compiling the model.
  const std::vector<std::string>& warnings() const { return load_warnings_; }

 protected:
  /// Compiles `mjcf(S)` twice, with MuJoCo's handlers: once with S = k_ex to read Â from the body
  /// `tip_body` (Â depends on the arm and qpos0 alone), then with the S that gives the spring k_ex.
  /// The model needs the geoms tip and wall, the site end_effector and the mocap body target.
  void build(const std::function<std::string(double)>& mjcf, double k_ex, const std::string& tip_body);

  /// Throws std::invalid_argument when the wall has a tangential stiffness (k_ey ≠ 0), which a
  /// frictionless contact cannot give.
  explicit MujocoScene(const WallParameters& wall);
  /// A scene whose wall is not the planar scenario's (x0 = 0): the three-dimensional plant's.
  MujocoScene() = default;

 private:
  struct ModelDeleter {
    void operator()(mjModel_* m) const;
  };
  struct DataDeleter {
    void operator()(mjData_* d) const;
  };
  std::unique_ptr<mjModel_, ModelDeleter> m_;
  std::unique_ptr<mjData_, DataDeleter> d_;
  std::string xml_;
  double S_ = 0, A_ = 0, x0_ = 0;
  int tip_body_ = -1, tip_geom_ = -1, wall_geom_ = -1, site_ = -1, mocap_ = -1;
  std::vector<std::string> load_warnings_;
};

/// The scenario's plant as a compiled MuJoCo model and its data.
class MujocoModel : public MujocoScene {
 public:
  /// Throws std::invalid_argument when the wall has a tangential stiffness (k_ey ≠ 0), which a
  /// frictionless contact cannot give, and std::runtime_error with MuJoCo's message when the model
  /// does not compile.
  explicit MujocoModel(const Scenario& scenario);

  /// Sets qpos = q, qvel = q̇ (does not run MuJoCo's pipeline).
  void set_state(const Vec2& q, const Vec2& dq);
  Vec2 q() const;
  Vec2 dq() const;
  /// End-effector site position (x, y) in Σ_w [m] and θ from its orientation, after mj_forward.
  Vec2 end_effector() const;
  double end_effector_angle() const;
  /// M(q) from mj_fullM and J_p from mj_jacSite at the state of the last mj_forward.
  Mat2 mass_matrix() const;
  Mat2 jacobian() const;
};

/// The MJCF of the scenario's plant with the contact stiffness set from the compiled model.
std::string export_mjcf(const Scenario& scenario);

/// Warnings MuJoCo raised on this thread since the last call, in order; clears them. visforce's
/// warning and error handlers are installed only while it calls MuJoCo (building a MujocoModel,
/// simulate_mujoco), so that MuJoCo never prints them or writes MUJOCO_LOG.TXT there, and a MuJoCo
/// error becomes a std::runtime_error; the host program's handlers are restored afterwards.
std::vector<std::string> take_mujoco_warnings();

/// What MuJoCo raised during a run, on any arm.
struct MujocoWarningReport {
  std::map<std::string, std::uint64_t> warnings;  ///< MuJoCo warning → how many steps raised it
  bool state_reset = false;  ///< mj_step reset the state after a bad position, velocity or acceleration
};

/// What a MuJoCo run adds to a SimulationResult.
struct MujocoRunInfo : MujocoWarningReport {
  LoopSample final_sample;  ///< every quantity at final_time, from MuJoCo
};

/// Simulates the scenario on the MuJoCo plant: one controller update per MuJoCo step (the torque
/// is held over the step), steps shortened to land on every output sample and every breakpoint of
/// the target motion and the disturbance. Samples, events and the integrals (LoopState[4..6], by the
/// trapezoidal rule over the steps) as simulate() gives them for the analytic plant. MuJoCo warnings
/// become `mujoco_warning` events; a state reset is a `mujoco_state_reset` event and fails the run.
/// Contact is unilateral on this plant whatever wall.contact says: leaving the wall is always a
/// `contact_lost` event. With `sensing`, the sampled loop instead (docs/mujoco-plant.md): one tick of
/// the SampledController every control period, a whole number of steps, its torque held in ctrl;
/// frame j captured at the first step at or after t_j; the result's `sensing` its report(). With
/// target_velocity estimated the observer runs on the frames (without `sensing`: the exact image and
/// the encoders at t_j = j / observer.rate, where a step ends), the samples hold its estimate and the
/// result's `observer` its report. Throws std::invalid_argument when the time step does not divide
/// the control period. With a `source` (a rendered camera, sampled loop only) each frame comes from
/// it, posed from MuJoCo's state at the step where the frame is captured; the result's camera_frames
/// lists them.
SimulationResult simulate_mujoco(const Scenario& scenario, MujocoModel& plant, const PassivityController& controller,
                                 MujocoRunInfo* info = nullptr, FrameSource* source = nullptr);
SimulationResult simulate_mujoco(const Scenario& scenario, MujocoRunInfo* info = nullptr);

/// The largest differences between two runs on their common output samples.
struct PlantDifference {
  std::size_t samples = 0;    ///< samples compared (the shorter run's)
  double max_abs_dq = 0;      ///< max over samples and joints of |Δq| [rad]
  double max_abs_ddq = 0;     ///< |Δq̇| [rad/s]
  Vec2 max_abs_ds{0, 0};      ///< per component of s: |Δs1| [N], |Δs2| [px]
  double max_abs_dp_wc = 0;   ///< ‖Δp_wc‖ [m]
  Vec2 final_abs_ds{0, 0};    ///< |Δs| at the last common sample
  double final_abs_dq = 0;    ///< |Δq| at the last common sample [rad]
  double max_dp_wo_hat = 0;   ///< estimated loop: ‖Δp̂_wo‖ [m] (0 for the other loops)
  double max_ddp_wo_hat = 0;  ///< ‖Δṗ̂_wo‖ [m/s]
};
PlantDifference compare_runs(const SimulationResult& a, const SimulationResult& b);

/// The first `contact_lost` event of a run, or a negative time when there is none.
double first_contact_lost(const SimulationResult& r);

/// summary.json of a MuJoCo run: run_summary's fields (final values from MuJoCo's state), the
/// plant and its settings, MuJoCo's warnings, and `comparison_with_analytic`: the differences from
/// `analytic`, the analytic plant run on the same scenario.
nlohmann::ordered_json mujoco_run_summary(const Scenario& scenario, const MujocoModel& plant, const SimulationResult& r,
                                          const MujocoRunInfo& info, const SimulationResult& analytic);

/// Everything `visforce run` needs for a MuJoCo run: its result and summary.json.
struct MujocoRun {
  SimulationResult result;
  SimulationResult analytic;
  nlohmann::ordered_json summary;
};
/// `source` and `analytic_source` are the frames of the MuJoCo run and of its analytic twin (both
/// or neither; camera.source: rendered).
MujocoRun run_on_mujoco(const Scenario& scenario, FrameSource* source = nullptr, FrameSource* analytic_source = nullptr);

}  // namespace visforce
