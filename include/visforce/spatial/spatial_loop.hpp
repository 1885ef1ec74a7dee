#pragma once
// The three-dimensional closed loop of docs/three-d.md: the arm (3) with the wall's force and a
// disturbance at the tool, the target moving in its plane, under SpatialController; an ODE in (q, q̇)
// augmented with the integrals Lemma 1 and Theorem 2 are checked on: ∫uᵀν, ∫‖z‖², ∫‖w‖² and ∫xᵀBw
// (the supply of w: ξᵀJ_t,vᵀd + s_cᵀK_c v_o, and for the unknown loop −ξᵀM K_p J_yᵀK_Fc B_o v_o).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "visforce/core/target.hpp"
#include "visforce/sim/events.hpp"
#include "visforce/sim/frame_source.hpp"
#include "visforce/sim/sensing.hpp"
#include "visforce/sim/simulation.hpp"
#include "visforce/spatial/spatial_controller.hpp"

namespace visforce {

/// A force d [N] in Σ_w on the tool during [interval[0], interval[1]): constant when frequency is 0,
/// else force · sin(2π frequency t).
struct SpatialDisturbance {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  std::array<double, 2> interval{0.0, 0.0};
  double frequency = 0.0;  ///< [Hz]

  Eigen::Vector3d at(double t) const;
};

struct SpatialPlantParameters {
  /// The target in the target plane's coordinates along (x_d, y_d) from target_plane.point [m]:
  /// p_o = point + T position_at(t), v_o = velocity_at(t).
  TargetMotion target;
  SpatialDisturbance disturbance;
};

/// The target's point p_o(t) = target_plane.point + T position_at(t) in Σ_w [m].
Eigen::Vector3d target_position(const WallTaskParameters& task, const TargetMotion& target, double t);
/// The target plane's coordinates of a point p_o: Tᵀ(p_o − target_plane.point) [m].
Eigen::Vector2d target_coordinates(const WallTaskParameters& task, const Eigen::Vector3d& p_o);

/// Weights of z = [ε_ξ ξ; ε_s s] (Theorem 2): ε_ξ has n entries, ε_s six.
struct SpatialOutputWeights {
  Eigen::VectorXd eps_xi;
  Vector6d eps_s = Vector6d::Ones();
};

/// Every quantity of the loop at one instant.
struct SpatialSample {
  double t = 0;
  Eigen::VectorXd q, dq, ddq, xi, u_xi, u_d, tau;
  Vector6d s = Vector6d::Zero();
  Eigen::Vector3d p_tool, p_cam, p_o, F, d;
  Eigen::Vector2d v_o, image, virtual_image;
  double height = 0, phi = 0;
  double V = 0;          ///< the storage of docs/three-d.md's Lemma 1
  double uv = 0;         ///< uᵀν
  double supply_w = 0;   ///< xᵀBw (spatial_dissipation.hpp's B of the controller's loop)
  double z_norm = 0, w_norm2 = 0;
  /// The state's integrals at t: ∫uᵀν, ∫‖z‖², ∫‖w‖², ∫xᵀBw.
  double uv_integral = 0, z_energy = 0, w_energy = 0, supply_w_integral = 0;
  double manipulability = 0;  ///< √det(J_y J_yᵀ) of the plant (its rows in m/rad and 1/rad)
  bool in_contact = true;
  /// The sampled loop's: the s its last tick at or before t used, and t_k − t_j of that tick's frame.
  Vector6d s_used = Vector6d::Zero();
  double frame_age = 0;
  /// The estimated loop's: its last tick's estimate of the target, p̂_o and v̂_o in Σ_w [m, m/s]
  /// (zero before the first frame).
  Eigen::Vector3d p_o_hat = Eigen::Vector3d::Zero(), v_o_hat = Eigen::Vector3d::Zero();
};

/// q (n), q̇ (n), ∫uᵀν, ∫‖z‖², ∫‖w‖², ∫xᵀBw.
using SpatialState = std::vector<double>;

struct SpatialLoopWorkspace {
  WallTaskData plant;                  ///< the plant's task at (q, q̇)
  SpatialControllerOutput controller;  ///< the controller's update
  Eigen::VectorXd q, dq, ddq, rhs;
  Eigen::VectorXd deficit_rate, deficit;  ///< the unknown loop's K_p J_yᵀK_Fc B_o v_o and M times it
  Eigen::LLT<Eigen::MatrixXd> llt;
  Eigen::Vector3d p_o, d;
  Eigen::Vector2d v_o;
};

/// Immutable; rhs() is allocation-free and noexcept.
class SpatialClosedLoop {
 public:
  /// The plant's task (its arm and wall) and the controller's may be different models of one arm.
  /// Throws std::invalid_argument when they have not as many joints, or eps_xi has not n entries.
  SpatialClosedLoop(WallTask plant, const SpatialPlantParameters& parameters, SpatialController controller,
                    SpatialOutputWeights weights);

  const WallTask& plant() const { return plant_; }
  const SpatialPlantParameters& parameters() const { return p_; }
  const SpatialController& controller() const { return controller_; }
  const SpatialOutputWeights& weights() const { return weights_; }
  int dof() const { return plant_.dof(); }
  SpatialLoopWorkspace make_workspace() const;
  SpatialState initial_state(const Eigen::VectorXd& q0, const Eigen::VectorXd& dq0) const;

  void rhs(const SpatialState& x, SpatialState& dxdt, double t, SpatialLoopWorkspace& w) const noexcept;
  /// The sampled loop's: the plant under the held torque `tau` (n entries). The integrals are the
  /// continuous law's, from the true state (docs/sampled-loop.md): ∫uᵀν and ∫xᵀBw then no longer
  /// close Lemma 1's equality, and the residual measures what sampling costs.
  void rhs(const SpatialState& x, SpatialState& dxdt, double t, const Eigen::VectorXd& tau,
           SpatialLoopWorkspace& w) const noexcept;
  /// All quantities at (t, x). Allocates (the sample's vectors): output samples only.
  void evaluate(double t, const SpatialState& x, SpatialLoopWorkspace& w, SpatialSample& out) const noexcept;
  /// The same under the held torque `tau`, which the sample's tau reports.
  void evaluate(double t, const SpatialState& x, const Eigen::VectorXd& tau, SpatialLoopWorkspace& w,
                SpatialSample& out) const noexcept;

 private:
  void core(double t, const SpatialState& x, SpatialLoopWorkspace& w, const Eigen::VectorXd* held) const noexcept;
  void derivative(const SpatialState& x, SpatialState& dxdt, double t, SpatialLoopWorkspace& w,
                  const Eigen::VectorXd* held) const noexcept;
  void fill(double t, const SpatialState& x, SpatialLoopWorkspace& w, const Eigen::VectorXd* held,
            SpatialSample& out) const noexcept;
  WallTask plant_;
  SpatialPlantParameters p_;
  SpatialController controller_;
  SpatialOutputWeights weights_;
};

struct SpatialSimulationResult {
  std::vector<SpatialSample> samples;  ///< on the output grid, up to the last finite one
  std::vector<Event> events;
  SpatialState final_state;
  double final_time = 0;
  std::uint64_t steps = 0;
  RunStatus status = RunStatus::ok;
  std::optional<SensingReport> sensing;  ///< the sampled loop's counts (simulate_sampled)
  bool estimated = false;  ///< the estimated loop's run: its samples carry p̂_o and v̂_o
  /// A rendered camera's frames (simulate_sampled with a FrameSource): q and p_wo at capture, p_wo
  /// the target's plane coordinates (θ unused).
  std::vector<ChainCameraFrameRecord> camera_frames;
};

/// The ends of the segments a run is integrated over: the breakpoints of the target's motion and the
/// disturbance's interval in (0, duration), and the duration (sim's segment_ends).
std::vector<double> segment_ends(const SpatialPlantParameters& parameters, double duration);

/// Why a continuous run refuses the estimated loop: its observer takes frames, which only the sampled
/// loop has.
inline constexpr const char* kEstimatedNeedsSampling =
    "target_velocity = estimated: the three-dimensional observer runs on the sampled loop's frames (give `sensing`)";

/// Simulates the loop from x0 with sim's integrators (dopri5 or RK4, segments at the target's and the
/// disturbance's breakpoints). Throws as check() does for invalid options and when x0 has not 2n + 4
/// entries, and for the estimated loop (kEstimatedNeedsSampling); a failing integration becomes an
/// event.
SpatialSimulationResult simulate(const SpatialClosedLoop& loop, const SpatialState& x0, const SimulationOptions& options);

}  // namespace visforce
