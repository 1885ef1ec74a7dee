#include "visforce/core/controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"
#include "core/require.hpp"


namespace visforce {
namespace {

void require_positive(const Vec2& v, const char* name) {
  for (int i = 0; i < 2; ++i) {
    visforce::require_positive(v[i], "controller.", std::string(name) + "[" + std::to_string(i) + "]");
  }
}

}  // namespace

CameraParameters believed_camera(const CameraParameters& camera, TargetVelocity target_velocity,
                                 const ObserverParameters& observer) {
  CameraParameters c = camera;
  if (target_velocity == TargetVelocity::estimated && observer.depth) {
    if (!(std::isfinite(*observer.depth) && *observer.depth > 0)) {
      throw std::invalid_argument("controller.observer.depth = " + format_shortest(*observer.depth) + ": must be > 0");
    }
    c.depth = *observer.depth;
  }
  return c;
}

PassivityController::PassivityController(const ControllerParameters& p)
    : p_(p), arm_(p.arm), scale_(Camera(believed_camera(p.camera, p.target_velocity, p.observer)).scale()) {
  require_positive(p.K_xi, "K_xi");
  require_positive(p.K_p, "K_p");
  require_positive(p.K_Fc, "K_Fc");
  if (!(std::isfinite(p.k_ex) && p.k_ex > 0)) {
    throw std::invalid_argument("wall.stiffness[0]: the controller's k_ex must be > 0");
  }
  if (!std::isfinite(p.desired_force)) throw std::invalid_argument("controller.desired_force: must be finite");
  if (!std::isfinite(p.desired_image)) throw std::invalid_argument("controller.desired_image: must be finite");
  if (p.image == ImageSource::predicted && p.target_velocity != TargetVelocity::estimated) {
    throw std::invalid_argument("controller.image = predicted: needs controller.target_velocity = estimated (the "
                                "prediction is the observer's)");
  }
}

void PassivityController::update(const Measurement& m, ControllerOutput& out) const noexcept {
  update(m, TwoLinkArm::trig(m.q), out);
}

void PassivityController::update(const Measurement& m, const JointTrig& trig, ControllerOutput& out) const noexcept {
  ArmData& a = out.arm;
  arm_.compute(trig, m.q, m.dq, a);
  // s of (13): F_ex = F_x − F_dx, c_ey = c_y − c_dy with c_y = sin θ f_x + cos θ f_y (7), as in
  // visual_force_error() but with θ's sine and cosine from the arm's.
  out.s << m.F[0] - p_.desired_force, a.s12 * m.f[0] + a.c12 * m.f[1] - p_.desired_image;
  finish(m, target_velocity_y(m.t), out);
}

double PassivityController::target_velocity_y(double t) const noexcept {
  // ṡ (18) needs ṗ_wo, known or taken as zero; only its y enters (K_o). The estimated loop passes
  // its estimate through update_estimated(); without one it is zero, as for unknown.
  return p_.target_velocity == TargetVelocity::known ? p_.target.velocity_at(t)[1] : 0.0;
}

void PassivityController::update_from_error(const Measurement& m, const JointTrig& trig, const Vec2& s,
                                            ControllerOutput& out) const noexcept {
  arm_.compute(trig, m.q, m.dq, out.arm);
  out.s = s;
  finish(m, target_velocity_y(m.t), out);
}

void PassivityController::update_estimated(const Measurement& m, const JointTrig& trig, const Vec2& s,
                                           const TargetEstimate& e, ControllerOutput& out) const noexcept {
  arm_.compute(trig, m.q, m.dq, out.arm);
  out.s = s;
  if (p_.image == ImageSource::predicted) out.s[1] = predicted_image(out.arm, e.position) - p_.desired_image;
  finish(m, e.velocity[1], out);
}

Vec2 PassivityController::target_measurement(const Vec2& q, const Vec2& f) const noexcept {
  // c = R(θ) f (7) with θ = q1 + q2; p_wo − p_wc = c / scale from (4).
  return arm_.end_effector(q) + Camera::virtual_image(q[0] + q[1], f) / scale_;
}

void PassivityController::finish(const Measurement& m, double dy_wo, ControllerOutput& out) const noexcept {
  const ArmData& a = out.arm;
  // ṡ of (16), (18), as in visual_force_error_rate().
  const Vec2 dp_wc = a.J_p * m.dq;
  out.ds << -p_.k_ex * dp_wc[0], scale_ * (dy_wo - dp_wc[1]);
  const Vec2 Ks = p_.K_Fc.cwiseProduct(out.s);
  const Vec2 JtKs = a.J_p.transpose() * Ks;
  out.u_d = p_.K_p.cwiseProduct(JtKs);
  out.du_d = p_.K_p.cwiseProduct(a.dJ_p.transpose() * Ks + a.J_p.transpose() * p_.K_Fc.cwiseProduct(out.ds));
  out.xi = m.dq - out.u_d;
  out.u_xi = -p_.K_xi.cwiseProduct(out.xi);
  // (19): τ = u_ξ + J_pᵀ K_Fc s + M u̇_d + C u_d + g − J_pᵀ F, as in control_torque().
  out.tau = out.u_xi + JtKs + a.M * out.du_d + a.C * out.u_d + a.g - a.J_p.transpose() * m.F;
}

Vec2 PassivityController::update(const Measurement& m) const noexcept {
  ControllerOutput out;
  update(m, out);
  return out.tau;
}

}  // namespace visforce
