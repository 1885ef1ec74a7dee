#include "visforce/chain/chain_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/require.hpp"

namespace visforce {
namespace {

void require_gains(const Eigen::VectorXd& v, int n, const char* name) {
  if (v.size() != n) {
    throw std::invalid_argument(std::string("controller.") + name + ": has " + std::to_string(v.size()) +
                                " entries: the arm has " + std::to_string(n) + " joints");
  }
  for (int i = 0; i < n; ++i) require_positive(v[i], "controller.", std::string(name) + "[" + std::to_string(i) + "]");
}

}  // namespace

ChainController::ChainController(PlanarChain arm, const ChainControllerParameters& p)
    : arm_(std::move(arm)), p_(p), scale_(Camera(believed_camera(p.camera, p.target_velocity, p.observer)).scale()) {
  require_gains(p.K_xi, arm_.dof(), "K_xi");
  require_gains(p.K_p, arm_.dof(), "K_p");
  for (int i = 0; i < 2; ++i) require_positive(p.K_Fc[i], "controller.", "K_Fc[" + std::to_string(i) + "]");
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

ChainControllerOutput ChainController::make_output() const {
  const int n = arm_.dof();
  ChainControllerOutput o{Eigen::VectorXd::Zero(n), Vec2::Zero(),           Vec2::Zero(),
                          Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n),
                          Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), arm_.make_data()};
  return o;
}

void ChainController::update(const ChainMeasurement& m, ChainControllerOutput& o) const noexcept {
  PlanarChainData& a = o.arm;
  arm_.controller_terms(m.q, m.dq, a);
  // s of (13) with c_y = sin θ f_x + cos θ f_y (7), θ the controller's model's.
  o.s << m.F[0] - p_.desired_force, a.sin_theta * m.f[0] + a.cos_theta * m.f[1] - p_.desired_image;
  after_error(m, target_velocity_y(m.t), o);
}

void ChainController::update_from_error(const ChainMeasurement& m, const Vec2& s,
                                        ChainControllerOutput& o) const noexcept {
  arm_.controller_terms(m.q, m.dq, o.arm);
  o.s = s;
  after_error(m, target_velocity_y(m.t), o);
}

void ChainController::update_estimated(const ChainMeasurement& m, const Vec2& s, const TargetEstimate& e,
                                       ChainControllerOutput& o) const noexcept {
  arm_.controller_terms(m.q, m.dq, o.arm);
  o.s = s;
  if (p_.image == ImageSource::predicted) o.s[1] = scale_ * (e.position[1] - o.arm.p_cam[1]) - p_.desired_image;
  after_error(m, e.velocity[1], o);
}

Vec2 ChainController::target_measurement(const Eigen::Ref<const Eigen::VectorXd>& q, const Vec2& f,
                                         PlanarChainData& a) const noexcept {
  arm_.kinematics(q, a);
  // c = R(θ) f (7); p_wo − p_c = c / scale from (4).
  return a.p_cam + Camera::virtual_image(rotation(a.cos_theta, a.sin_theta), f) / scale_;
}

double ChainController::target_velocity_y(double t) const noexcept {
  // The estimated loop feeds forward its estimate through update_estimated(); without one, zero.
  return p_.target_velocity == TargetVelocity::known ? p_.target.velocity_at(t)[1] : 0.0;
}

void ChainController::after_error(const ChainMeasurement& m, double dy_wo, ChainControllerOutput& o) const noexcept {
  PlanarChainData& a = o.arm;
  // ṡ of (16), (18) through J_y: the force moves with the tool's x, the image with the camera's y.
  const Vec2 dy = a.J_y * m.dq;
  o.ds << -p_.k_ex * dy[0], scale_ * (dy_wo - dy[1]);
  const Vec2 Ks = p_.K_Fc.cwiseProduct(o.s);
  o.JtKs.noalias() = a.J_y.transpose() * Ks;
  o.u_d = p_.K_p.cwiseProduct(o.JtKs);
  o.du_d.noalias() = a.dJ_y.transpose() * Ks;
  o.du_d.noalias() += a.J_y.transpose() * p_.K_Fc.cwiseProduct(o.ds);
  o.du_d.array() *= p_.K_p.array();
  o.xi = m.dq - o.u_d;
  o.u_xi = -p_.K_xi.cwiseProduct(o.xi);
  // (19): τ = u_ξ + J_yᵀ K_Fc s + M u̇_d + C(q, q̇) u_d + g − J_toolᵀ F.
  const Eigen::VectorXd& Cu = arm_.coriolis_times(m.q, m.dq, o.u_d, a);
  o.tau = o.u_xi + o.JtKs + Cu + a.g;
  o.tau.noalias() += a.M * o.du_d;
  o.tau.noalias() -= a.J_tool.transpose() * m.F;
}

}  // namespace visforce
