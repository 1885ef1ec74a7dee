#pragma once
// The closed loop of Sec. III on a planar chain of n joints: the plant (the chain (3), the wall (8)
// at the tool, the camera (4), the target and the disturbance at the tool) under ChainController, as
// an ODE in (q, q̇) augmented with the integrals of the supply rate uᵀν, of ‖z‖² and of ‖w‖², as
// ClosedLoop is for the closed-form arm.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "visforce/chain/chain_controller.hpp"
#include "visforce/chain/planar_chain.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/target.hpp"
#include "visforce/core/wall.hpp"

namespace visforce {

/// The physical system around the arm.
struct ChainPlantParameters {
  CameraParameters camera;
  WallParameters wall;
  TargetMotion target;
  Disturbance disturbance;  ///< a force on the tool [N]
};

/// Weights of the controlled output z = [ε_ξ ξ; ε_s s] (Theorem 2); eps_xi has n entries.
struct ChainOutputWeights {
  Eigen::VectorXd eps_xi;
  Vec2 eps_s{1.0, 1.0};
};

/// Every quantity of the loop at one instant.
struct ChainSample {
  double t = 0;
  Eigen::VectorXd q, dq, ddq, xi, u_xi, u_d, tau;
  Vec2 p_tool, p_cam;  ///< [m]
  double theta = 0;    ///< the image's rotation θ of (7) [rad]
  Vec2 p_wo, dp_wo, d, F, f, c, s;
  double V = 0;        ///< storage function (23)
  double uv = 0;       ///< supply rate uᵀν (24)
  double z_norm = 0, w_norm2 = 0;
  Vec2 p_wo_hat{0, 0}, dp_wo_hat{0, 0};  ///< the estimated loop: the observer's estimate at t
  Vec2 s_used{0, 0};   ///< the sampled loop: s of the last tick at or before t
  double frame_age = 0;  ///< the sampled loop: t_k − t_j of that tick's frame [s]
  double manipulability = 0;  ///< √det(J_y J_yᵀ) of the plant: |det J_p| on a two-joint arm [m^2]
  bool in_contact = true, in_image = true;
};

/// The state of the augmented ODE: q (n), q̇ (n), ∫uᵀν dt, ∫‖z‖² dt, ∫‖w‖² dt.
using ChainState = std::vector<double>;

/// The buffers one evaluation needs, for one thread: made by ChainClosedLoop::make_workspace().
struct ChainLoopWorkspace {
  PlanarChainData plant;             ///< the plant's arm at (q, q̇)
  ChainControllerOutput controller;  ///< the controller's update
  Eigen::VectorXd q, dq, tau_total;
  Eigen::VectorXd tau;               ///< the torque that drives the plant (the law's, or the held one)
  Eigen::VectorXd JtKs;              ///< J_yᵀ K_Fc s with the plant's J_y: the supply rate's
  Vec2 p_wo, dp_wo, d, F, f;         ///< target, disturbance, contact force (8) and image (4) at t
  TargetEstimate estimate;           ///< the continuous estimated loop's, predicted to t
};

/// The closed loop as an immutable model; evaluate() and rhs() are const, allocation-free and never
/// throw, and write into a workspace.
class ChainClosedLoop {
 public:
  /// The plant's arm and the controller's may be different models of the same chain (same n).
  ChainClosedLoop(PlanarChain plant_arm, const ChainPlantParameters& plant, ChainController controller,
                  ChainOutputWeights weights);

  const PlanarChain& plant_arm() const { return arm_; }
  const ChainPlantParameters& plant() const { return p_; }
  const ChainController& controller() const { return controller_; }
  const Wall& wall() const { return wall_; }
  const Camera& camera() const { return camera_; }
  int dof() const { return arm_.dof(); }

  ChainLoopWorkspace make_workspace() const;
  /// The augmented state at (q(0), q̇(0)): the integrals start at 0.
  ChainState initial_state(const Eigen::VectorXd& q0, const Eigen::VectorXd& dq0) const;

  /// All quantities at (t, x). Allocates (the sample's vectors, V's M ξ): output samples only.
  void evaluate(double t, const ChainState& x, ChainLoopWorkspace& w, ChainSample& out) const noexcept;
  /// The right-hand side of the augmented ODE.
  void rhs(const ChainState& x, ChainState& dxdt, double t, ChainLoopWorkspace& w) const noexcept;

  /// What the sampled loop's sensors see at (t, x): w.q, w.dq, w.F, w.f and the plant's θ in
  /// w.plant (the rest of w as rhs() leaves it). Allocation-free, noexcept.
  void measure(double t, const ChainState& x, ChainLoopWorkspace& w) const noexcept {
    core(t, x, nullptr, nullptr, w);
  }
  /// The same for the sampled loop: the plant driven by the held torque `tau` (n entries); s, ξ, u,
  /// V, uᵀν and z still follow the continuous loop's formulas at the true state, and `out.tau` is
  /// `tau`, as ClosedLoop's.
  void evaluate(double t, const ChainState& x, const Eigen::VectorXd& tau, ChainLoopWorkspace& w,
                ChainSample& out) const noexcept;
  void rhs(const ChainState& x, ChainState& dxdt, double t, const Eigen::VectorXd& tau,
           ChainLoopWorkspace& w) const noexcept;
  /// The same for the continuous estimated loop: the law at the true state with the observer's
  /// estimate predicted to t (update_estimated), as ClosedLoop's; `out.p_wo_hat`, `out.dp_wo_hat` are
  /// that estimate. The observer is read, never changed.
  void evaluate(double t, const ChainState& x, const TargetObserver& observer, ChainLoopWorkspace& w,
                ChainSample& out) const noexcept;
  void rhs(const ChainState& x, ChainState& dxdt, double t, const TargetObserver& observer,
           ChainLoopWorkspace& w) const noexcept;
  std::uint64_t rhs_evaluations() const { return evaluations_; }

 private:
  // `held`: the torque that drives the plant, when it is not the controller's continuous one.
  // `observer`: the continuous estimated loop's, whose prediction to t the controller uses.
  void core(double t, const ChainState& x, const Eigen::VectorXd* held, const TargetObserver* observer,
            ChainLoopWorkspace& w) const noexcept;
  void fill(double t, const ChainState& x, const Eigen::VectorXd* held, const TargetObserver* observer,
            ChainLoopWorkspace& w, ChainSample& out) const noexcept;
  void derivative(const ChainState& x, ChainState& dxdt, double t, const Eigen::VectorXd* held,
                  const TargetObserver* observer, ChainLoopWorkspace& w) const noexcept;

  PlanarChain arm_;
  ChainPlantParameters p_;
  ChainController controller_;
  ChainOutputWeights weights_;
  Wall wall_;
  Camera camera_;
  mutable std::uint64_t evaluations_ = 0;
};

}  // namespace visforce
