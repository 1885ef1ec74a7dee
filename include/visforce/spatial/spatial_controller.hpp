#pragma once
// The law of docs/three-d.md, generalising (19) with (26) to the three-dimensional task of WallTask:
//   u_d = K_p J_yᵀ K_Fc s,  ξ = q̇ − u_d,  u_ξ = −K_ξ ξ,
//   τ = u_ξ + J_yᵀ K_Fc s + M u̇_d + C(q, q̇) u_d + g − J_t,vᵀ F,
//   u̇_d = K_p (J̇_yᵀ K_Fc s + J_yᵀ K_Fc ṡ),  ṡ = −K(q) J_y q̇ + B_o v_o,
// with K_Fc = blockdiag(k_F, K_c, k_R I₃).
#include <Eigen/Core>

#include "visforce/core/controller.hpp"
#include "visforce/core/target_observer.hpp"
#include "visforce/spatial/wall_task.hpp"

namespace visforce {

struct SpatialControllerParameters {
  Eigen::VectorXd K_xi, K_p;  ///< the diagonals of K_ξ and K_p, one entry per joint
  double k_F = 1.0;           ///< K_Fc's force entry
  Eigen::Vector2d K_c{1.0, 1.0};  ///< K_Fc's image entries
  double k_R = 1.0;           ///< K_Fc's orientation entry, one number (docs/three-d.md, Lemma 1)
  /// known: ṡ with the target's velocity v_o (the loop of Theorem 2); unknown: with v_o = 0, the
  /// implementable loop; estimated: with the target observer's v̂_o, in the sampled loop alone
  /// (SpatialSampledController runs the observer; docs/three-d.md, "The target observer").
  TargetVelocity target_velocity = TargetVelocity::known;
  /// The estimated loop's image: the frame's s_c, or (predicted) the observer's target predicted to
  /// the tick, seen from the camera's pose at the tick.
  ImageSource image = ImageSource::frame;
  ObserverParameters observer;  ///< the estimated loop's; `depth` and `rate` are not used in 3-D
};

/// What one update computes; made by SpatialController::make_output(), filled without allocating.
struct SpatialControllerOutput {
  explicit SpatialControllerOutput(WallTaskData data) : task(std::move(data)) {}

  WallTaskData task;               ///< the controller's task at (q, q̇, p_o), s[0] from the measured force
  Vector6d K_Fc_s = Vector6d::Zero();  ///< K_Fc s
  Vector6d ds = Vector6d::Zero();  ///< the ṡ the law used (v_o = 0 for the unknown loop)
  Eigen::VectorXd JtKs, u_d, du_d, xi, u_xi, tau;
};

/// The law on the controller's own model of the arm and the task. Immutable; update() never
/// allocates or throws.
class SpatialController {
 public:
  /// Throws std::invalid_argument naming the gain when K_ξ or K_p has not n entries or one is not
  /// finite and > 0, when k_F, K_c or k_R is not, or for image predicted without target_velocity
  /// estimated.
  SpatialController(WallTask task, const SpatialControllerParameters& parameters);

  const WallTask& task() const { return task_; }
  const SpatialControllerParameters& parameters() const { return p_; }
  int dof() const { return task_.dof(); }
  /// The diagonal of K_Fc.
  const Vector6d& K_Fc() const { return K_Fc_; }
  SpatialControllerOutput make_output() const;

  /// τ at (q, q̇) with the target at p_o moving at v_o (read by the known and estimated loops, not the
  /// unknown one: the estimated loop's caller passes its estimate) and the measured
  /// wall force F on the tool [N].
  void update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
              const Eigen::Vector3d& p_o, const Eigen::Vector2d& v_o, const Eigen::Vector3d& F,
              SpatialControllerOutput& out) const noexcept;
  /// The update from the sensors' errors, as the sampled controller forms them: s_F from the force
  /// reading, s_c from a frame (WallTask::frame_image_error); e_R, J_y and K from the encoders' (q, q̇);
  /// F is the force in the law's −J_t,vᵀF term. out.task's image fields are the target plane's point's.
  void update_from_measurements(const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& dq, double s_F, const Eigen::Vector2d& s_c,
                                const Eigen::Vector2d& v_o, const Eigen::Vector3d& F,
                                SpatialControllerOutput& out) const noexcept;

 private:
  // The law from out.task (s and the task at q, q̇ already in it).
  void law(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
           const Eigen::Vector2d& v_o, const Eigen::Vector3d& F, SpatialControllerOutput& out) const noexcept;
  WallTask task_;
  SpatialControllerParameters p_;
  Vector6d K_Fc_;
};

}  // namespace visforce
