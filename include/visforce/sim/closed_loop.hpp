#pragma once
// The closed loop of Sec. III: the plant (arm (3), wall (8), camera (4), target and disturbance)
// under the passivity-based controller (19), (26), as an ODE in (q, q̇) augmented with the
// integrals of the supply rate uᵀν, of ‖z‖² and of ‖w‖².
#include <array>
#include <cstdint>

#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/controller.hpp"
#include "visforce/core/target.hpp"
#include "visforce/core/target_observer.hpp"
#include "visforce/core/wall.hpp"

namespace visforce {

/// The physical system the controller acts on.
struct PlantParameters {
  ArmParameters arm;
  CameraParameters camera;
  WallParameters wall;
  TargetMotion target;
  Disturbance disturbance;
};

/// Weights of the controlled output z = [ε_ξ ξ; ε_s s] (Theorem 2).
struct OutputWeights {
  Vec2 eps_xi{1.0, 1.0};
  Vec2 eps_s{1.0, 1.0};
};

/// Where each quantity sits in the state of the augmented ODE.
enum LoopStateIndex : std::size_t {
  kQ1 = 0,
  kQ2,
  kDq1,
  kDq2,
  kSupplyIntegral,  ///< ∫uᵀν dt, the supply of Lemma 1 [J]
  kZEnergy,         ///< ∫‖z‖² dt of Theorem 2
  kWEnergy,         ///< ∫‖w‖² dt of Theorem 2
  kLoopStateSize
};
/// State of the augmented ODE: q1, q2, q̇1, q̇2, ∫uᵀν dt, ∫‖z‖² dt, ∫‖w‖² dt.
using LoopState = std::array<double, kLoopStateSize>;

/// Every quantity of the loop at one instant.
struct LoopSample {
  double t = 0;
  Vec2 q, dq, ddq;
  Vec2 p_wc;          ///< end-effector position [m]
  double theta = 0;   ///< θ = q1 + q2 [rad]
  Vec2 p_wo, dp_wo;   ///< target position [m] and velocity [m/s]
  Vec2 d;             ///< disturbance force [N]
  Vec2 F;             ///< contact force (8) [N]
  Vec2 f, c;          ///< image (4) and virtual image (7) [px]
  Vec2 s, xi, u_xi, u_d;
  Vec2 tau;           ///< controller torque (19) [N m]
  double V = 0;       ///< storage function (23)
  double uv = 0;      ///< supply rate uᵀν (24)
  double z_norm = 0;  ///< ‖z‖
  double w_norm2 = 0; ///< ‖w‖²
  double det_J = 0;   ///< det J_p of the plant
  Vec2 s_used{0, 0};  ///< sampled loop only: the s the controller used at the last tick
  double frame_age = 0;  ///< sampled loop only: t_k − t_j of that tick's frame [s]
  Vec2 p_wo_hat{0, 0};   ///< estimated loop only: the observer's p̂_wo predicted to t [m]
  Vec2 dp_wo_hat{0, 0};  ///< estimated loop only: ṗ̂_wo predicted to t [m/s]
  bool in_contact = true;
  bool in_image = true;
};

class Plant {
 public:
  explicit Plant(const PlantParameters& parameters);
  const PlantParameters& parameters() const { return p_; }
  const TwoLinkArm& arm() const { return arm_; }
  const Camera& camera() const { return camera_; }
  const Wall& wall() const { return wall_; }

 private:
  PlantParameters p_;
  TwoLinkArm arm_;
  Camera camera_;
  Wall wall_;
};

/// The closed loop as an immutable model: evaluate() and operator() are const, allocation-free
/// and never throw. Only the count of right-hand-side evaluations changes.
class ClosedLoop {
 public:
  ClosedLoop(const Plant& plant, const PassivityController& controller, const OutputWeights& weights);

  const Plant& plant() const { return plant_; }
  const PassivityController& controller() const { return controller_; }

  /// All quantities of the loop at (t, x).
  void evaluate(double t, const LoopState& x, LoopSample& out) const noexcept;
  /// Right-hand side of the augmented ODE, in Boost.Odeint's form.
  void operator()(const LoopState& x, LoopState& dxdt, double t) const noexcept;

  /// The same for the sampled loop: the plant driven by the held torque `tau`; s, ξ, u, V, uᵀν and
  /// z still follow the continuous loop's formulas at the true state (the columns of trajectory.csv
  /// and the integrals), and `out.tau` is `tau`.
  void evaluate(double t, const LoopState& x, const Vec2& tau, LoopSample& out) const noexcept;
  void derivative(const LoopState& x, LoopState& dxdt, double t, const Vec2& tau) const noexcept;

  /// The same for the continuous estimated loop: the controller (19), (26) at the true state with
  /// the observer's estimate predicted to t (update_estimated); `out.p_wo_hat`, `out.dp_wo_hat` are
  /// that estimate. The observer is read, never changed.
  void evaluate(double t, const LoopState& x, const TargetObserver& observer, LoopSample& out) const noexcept;
  void derivative(const LoopState& x, LoopState& dxdt, double t, const TargetObserver& observer) const noexcept;

  /// The initial augmented state for (q(0), q̇(0)): the integrals start at 0.
  static LoopState initial_state(const Vec2& q0, const Vec2& dq0);

  std::uint64_t rhs_evaluations() const { return evaluations_; }

 private:
  void fill(double t, const LoopState& x, const Vec2* held, const TargetObserver* observer,
            LoopSample& out) const noexcept;
  void rhs(const LoopState& x, LoopState& dxdt, double t, const Vec2* held,
           const TargetObserver* observer) const noexcept;

  Plant plant_;
  PassivityController controller_;
  OutputWeights weights_;
  mutable std::uint64_t evaluations_ = 0;
};

}  // namespace visforce
