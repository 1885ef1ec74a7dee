#include "visforce/controller.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "visforce/visual_force_error.hpp"

namespace visforce {
namespace {

void require_positive(const Vec2& v, const char* name) {
  for (int i = 0; i < 2; ++i) {
    if (!(std::isfinite(v[i]) && v[i] > 0)) {
      std::ostringstream os;
      os.precision(17);
      os << "controller." << name << "[" << i << "] = " << v[i] << ": must be > 0";
      throw std::invalid_argument(os.str());
    }
  }
}

}  // namespace

PassivityController::PassivityController(const ControllerParameters& p)
    : p_(p), arm_(p.arm), scale_(Camera(p.camera).scale()) {
  require_positive(p.K_xi, "K_xi");
  require_positive(p.K_p, "K_p");
  require_positive(p.K_Fc, "K_Fc");
  if (!(std::isfinite(p.k_ex) && p.k_ex > 0)) {
    throw std::invalid_argument("wall.stiffness[0]: the controller's k_ex must be > 0");
  }
  if (!std::isfinite(p.desired_force)) throw std::invalid_argument("controller.desired_force: must be finite");
  if (!std::isfinite(p.desired_image)) throw std::invalid_argument("controller.desired_image: must be finite");
}

void PassivityController::update(const Measurement& m, ControllerOutput& out) const noexcept {
  ArmData& a = out.arm;
  arm_.compute(m.q, m.dq, a);
  const Vec2 dp_wo = p_.target_velocity == TargetVelocity::known ? p_.target.velocity_at(m.t) : Vec2::Zero();
  out.s = visual_force_error(m.F, p_.desired_force, a.theta, m.f, p_.desired_image);
  out.ds = visual_force_error_rate(p_.k_ex, scale_, a.J_p, m.dq, dp_wo);
  const Vec2 Ks = p_.K_Fc.cwiseProduct(out.s);
  out.u_d = p_.K_p.cwiseProduct(a.J_p.transpose() * Ks);
  out.du_d = p_.K_p.cwiseProduct(a.dJ_p.transpose() * Ks + a.J_p.transpose() * p_.K_Fc.cwiseProduct(out.ds));
  out.xi = m.dq - out.u_d;
  out.u_xi = -p_.K_xi.cwiseProduct(out.xi);
  out.tau = control_torque(a, p_.K_Fc, out.s, m.F, out.u_xi, out.u_d, out.du_d);
}

Vec2 PassivityController::update(const Measurement& m) const noexcept {
  ControllerOutput out;
  update(m, out);
  return out.tau;
}

}  // namespace visforce
