#pragma once
// The passivity-based controller (19) with the inputs (26) on a planar chain of n joints: the paper's
// law with J_p replaced by the task Jacobian J_y where it maps the task (the K_Fc s terms and u_d) and
// by the tool's J_tool where the contact force acts (−J_toolᵀ F). On the paper's arm J_y = J_tool =
// J_p and this is PassivityController's law (docs/planar-chain.md).
#include <Eigen/Core>

#include "visforce/chain/planar_chain.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/controller.hpp"
#include "visforce/core/target.hpp"
#include "visforce/core/target_observer.hpp"
#include "visforce/core/types.hpp"

namespace visforce {

/// The controller's model and gains. The joint-space gains have n entries, the task gains two.
struct ChainControllerParameters {
  double k_ex = 200.0;          ///< wall stiffness normal to the wall [N/m]
  CameraParameters camera;      ///< λ and z_wo
  double desired_force = 18.0;  ///< F_dx [N]
  double desired_image = 0.0;   ///< c_dy [px]
  Eigen::VectorXd K_xi;         ///< diagonal of K_ξ, n entries
  Eigen::VectorXd K_p;          ///< diagonal of K_p, n entries
  Vec2 K_Fc{10.0, 0.1};         ///< k_F, k_c of K_Fc
  TargetVelocity target_velocity = TargetVelocity::known;
  TargetMotion target;          ///< consulted for ṗ_wo only when target_velocity is known
  ImageSource image = ImageSource::frame;
  ObserverParameters observer;  ///< used when target_velocity is estimated
};

/// What Remark 1 calls measurable, for n joints.
struct ChainMeasurement {
  double t = 0;
  Eigen::Ref<const Eigen::VectorXd> q;   ///< joint positions [rad or m]
  Eigen::Ref<const Eigen::VectorXd> dq;  ///< joint rates
  Vec2 F;  ///< contact force on the tool [N]
  Vec2 f;  ///< image of the target (4) [px]
};

/// One update's results and the controller's arm model at the measured state; make it with
/// ChainController::make_output() (sized once, then never allocates).
struct ChainControllerOutput {
  Eigen::VectorXd tau;   ///< joint torques of (19) [N m]
  Vec2 s;                ///< visual force error (13)
  Vec2 ds;               ///< the controller's ṡ (18)
  Eigen::VectorXd xi;    ///< ξ = q̇ − u_d (20)
  Eigen::VectorXd u_xi;  ///< u_ξ = −K_ξ ξ (26)
  Eigen::VectorXd u_d;   ///< u_d = K_p J_yᵀ K_Fc s (26)
  Eigen::VectorXd du_d;  ///< u̇_d
  Eigen::VectorXd JtKs;  ///< J_yᵀ K_Fc s
  PlanarChainData arm;   ///< the controller's model at the measured state
};

class ChainController {
 public:
  /// Throws std::invalid_argument naming the parameter when a gain is not positive or has the wrong
  /// number of entries, or image is predicted without the estimated target velocity.
  ChainController(PlanarChain arm, const ChainControllerParameters& parameters);

  const ChainControllerParameters& parameters() const { return p_; }
  const PlanarChain& arm() const { return arm_; }
  double camera_scale() const { return scale_; }
  ChainControllerOutput make_output() const;

  /// One update of (19), (26) for n joints: s from the measured force and image, ṡ, u_d, u̇_d, ξ,
  /// u_ξ and τ = u_ξ + J_yᵀ K_Fc s + M u̇_d + C(q, q̇) u_d + g − J_toolᵀ F. Allocation-free, noexcept.
  void update(const ChainMeasurement& m, ChainControllerOutput& out) const noexcept;
  /// The update from an error s already formed, as a sampled controller forms it from its sensors'
  /// readings: `m.F` is the force reading in −J_toolᵀF; `m.f` is not used; ṡ is from the exact q, q̇.
  void update_from_error(const ChainMeasurement& m, const Vec2& s, ChainControllerOutput& out) const noexcept;
  /// The estimated loop's update, as PassivityController::update_estimated: ṗ̂_wo of `estimate` in ṡ
  /// and, with image `predicted`, s_2 = ĉ_y − c_dy with ĉ_y = (λ/ẑ_wo)(p̂_wo,y − p_c,y), p_c the
  /// camera's origin in the controller's model.
  void update_estimated(const ChainMeasurement& m, const Vec2& s, const TargetEstimate& estimate,
                        ChainControllerOutput& out) const noexcept;
  /// A frame as a measurement of the target: p_wo = p_c(q) + (ẑ_wo/λ) R(θ) f, with the controller's
  /// arm (its camera's origin and θ at the encoders' q) and depth; `scratch` is the model's workspace.
  Vec2 target_measurement(const Eigen::Ref<const Eigen::VectorXd>& q, const Vec2& f,
                          PlanarChainData& scratch) const noexcept;

 private:
  // Everything after s (set in out.s, with out.arm's controller terms at m.q, m.dq); dy_wo is the
  // ṗ_wo,y that ṡ feeds forward.
  void after_error(const ChainMeasurement& m, double dy_wo, ChainControllerOutput& out) const noexcept;
  double target_velocity_y(double t) const noexcept;
  PlanarChain arm_;
  ChainControllerParameters p_;
  double scale_;
};

}  // namespace visforce
