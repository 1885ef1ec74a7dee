#pragma once
// The passivity-based visual force feedback controller: control law (19) with the inputs (26).
#include <array>

#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/enum_names.hpp"
#include "visforce/core/target.hpp"
#include "visforce/core/target_observer.hpp"
#include "visforce/core/types.hpp"

namespace visforce {

/// Whether the controller is told the target's velocity ṗ_wo, which M u̇_d in (19) needs through
/// ṡ (18). `known` is the loop the paper analyses (21); `unknown` takes ṗ_wo = 0, the law that can
/// be implemented with Remark 1's measurements alone; `estimated` takes ṗ̂_wo from the target
/// observer (core/target_observer.hpp), which whoever drives the controller runs on the frames.
enum class TargetVelocity { known, unknown, estimated };

/// `controller.target_velocity`.
inline constexpr std::array<EnumName<TargetVelocity>, 3> kTargetVelocityNames{{
    {TargetVelocity::known, "known"}, {TargetVelocity::unknown, "unknown"}, {TargetVelocity::estimated, "estimated"}}};
constexpr const auto& enum_names(TargetVelocity) { return kTargetVelocityNames; }

/// `controller.image`: the c_y that s (13) is formed from. `frame`: the frame in use (at a
/// camera's latency, stale); `predicted`: ĉ_y(t) = (λ/ẑ_wo)(p̂_wo,y(t) − p_wc,y(q(t))), the
/// observer's estimate predicted to t against the encoders at t (needs `estimated`).
enum class ImageSource { frame, predicted };

inline constexpr std::array<EnumName<ImageSource>, 2> kImageSourceNames{{
    {ImageSource::frame, "frame"}, {ImageSource::predicted, "predicted"}}};
constexpr const auto& enum_names(ImageSource) { return kImageSourceNames; }

/// What Remark 1 calls measurable, and the time.
struct Measurement {
  double t = 0;  ///< [s]
  Vec2 q;        ///< joint angles [rad]
  Vec2 dq;       ///< joint rates [rad/s]
  Vec2 F;        ///< contact force on the end-effector [N]
  Vec2 f;        ///< image of the target (4) [px]
};

/// The controller's own model of the system and its gains. It is separate from the plant's, so
/// the two may differ.
struct ControllerParameters {
  ArmParameters arm;
  double k_ex = 200.0;          ///< wall stiffness normal to the wall [N/m]
  CameraParameters camera;      ///< λ and z_wo (the estimated loop's depth is observer.depth when given)
  double desired_force = 18.0;  ///< F_dx [N]
  double desired_image = 0.0;   ///< c_dy [px]
  Vec2 K_xi{0.1, 0.1};          ///< diagonal of K_ξ
  Vec2 K_p{1.0, 0.1};           ///< diagonal of K_p
  Vec2 K_Fc{10.0, 0.1};         ///< k_F, k_c of K_Fc
  TargetVelocity target_velocity = TargetVelocity::known;
  TargetMotion target;          ///< consulted for ṗ_wo only when target_velocity is known
  ImageSource image = ImageSource::frame;
  ObserverParameters observer;  ///< used when target_velocity is estimated
};

/// The controller's camera model: its depth is observer.depth when the estimated loop gives one.
/// Throws std::invalid_argument when that depth is not > 0.
CameraParameters believed_camera(const CameraParameters& camera, TargetVelocity target_velocity,
                                 const ObserverParameters& observer);

/// Everything one controller update computes.
struct ControllerOutput {
  Vec2 tau;    ///< joint torques τ of (19) [N m]
  Vec2 s;      ///< visual force error (13)
  Vec2 ds;     ///< the controller's ṡ (18), with ṗ_wo = 0 when unknown, ṗ̂_wo when estimated
  Vec2 xi;     ///< ξ = q̇ − u_d (20) [rad/s]
  Vec2 u_xi;   ///< u_ξ of (26)
  Vec2 u_d;    ///< u_d of (26) [rad/s]
  Vec2 du_d;   ///< u̇_d [rad/s^2]
  ArmData arm; ///< the controller's arm model at the measured state
};

/// Control law (19): τ = u_ξ + J_pᵀ K_Fc s + M u̇_d + C u_d + g − J_pᵀ F, for general inputs
/// u = [u_ξ; u_d] and the derivative u̇_d. `arm` holds M, C, g, J_p at the measured state.
inline Vec2 control_torque(const ArmData& arm, const Vec2& K_Fc, const Vec2& s, const Vec2& F,
                           const Vec2& u_xi, const Vec2& u_d, const Vec2& du_d) {
  return u_xi + arm.J_p.transpose() * K_Fc.cwiseProduct(s) + arm.M * du_d + arm.C * u_d + arm.g -
         arm.J_p.transpose() * F;
}

class PassivityController {
 public:
  /// Throws std::invalid_argument naming the parameter when a gain is not positive, or the
  /// controller's model is invalid.
  explicit PassivityController(const ControllerParameters& parameters);

  const ControllerParameters& parameters() const { return p_; }
  const TwoLinkArm& arm() const { return arm_; }
  /// λ / ẑ_wo of the controller's camera model, ẑ_wo = observer.depth when the estimated loop gives it.
  double camera_scale() const { return scale_; }

  /// One update: τ from a measurement, with inputs (26): u_d = K_p J_pᵀ K_Fc s, u_ξ = −K_ξ ξ.
  /// Allocation-free and never throws.
  void update(const Measurement& m, ControllerOutput& out) const noexcept;
  Vec2 update(const Measurement& m) const noexcept;
  /// The same with the sines and cosines of the measured angles computed beforehand (by whoever
  /// holds the measurement, e.g. the closed loop): `trig` must be TwoLinkArm::trig(m.q). The
  /// controller still evaluates its own model of the arm from them.
  void update(const Measurement& m, const JointTrig& trig, ControllerOutput& out) const noexcept;
  /// The update from an error s already formed, as a sampled controller forms it from its sensors'
  /// readings (sim/sampled_controller.hpp): `m.F` is the force reading that enters −J_pᵀF of (19);
  /// `m.f` is not used. ṡ (18) is from the exact q, q̇ of `m`.
  void update_from_error(const Measurement& m, const JointTrig& trig, const Vec2& s,
                         ControllerOutput& out) const noexcept;
  /// The estimated loop's update: ṗ̂_wo of `estimate` in ṡ (18) and, with image `predicted`,
  /// s_2 = ĉ_y(m.t) − c_dy from `estimate.position` and the encoders in place of s[1]. `s` is the
  /// error from the frame in use, `estimate` the observer's prediction to m.t.
  void update_estimated(const Measurement& m, const JointTrig& trig, const Vec2& s, const TargetEstimate& estimate,
                        ControllerOutput& out) const noexcept;

  /// A frame as a measurement of the target: p_wo = p_wc(q) + (ẑ_wo/λ) R(θ) f, with the
  /// controller's arm and depth at the encoders' q of the capture (from (4), (7)).
  Vec2 target_measurement(const Vec2& q, const Vec2& f) const noexcept;
  /// ĉ_y = (λ/ẑ_wo)(p̂_wo,y − p_wc,y), with p_wc from the controller's arm model in `arm`.
  double predicted_image(const ArmData& arm, const Vec2& p_wo_hat) const noexcept {
    return scale_ * (p_wo_hat[1] - arm.p_wc[1]);
  }

 private:
  // Everything after s: ṡ, u_d, u̇_d, ξ, u_ξ, τ, with out.arm and out.s set; dy_wo is the ṗ_wo,y
  // that ṡ uses.
  void finish(const Measurement& m, double dy_wo, ControllerOutput& out) const noexcept;
  double target_velocity_y(double t) const noexcept;

  ControllerParameters p_;
  TwoLinkArm arm_;
  double scale_;  // λ / z_wo of the controller's camera model
};

}  // namespace visforce
