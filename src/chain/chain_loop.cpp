#include "visforce/chain/chain_loop.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "visforce/core/storage.hpp"

namespace visforce {

ChainClosedLoop::ChainClosedLoop(PlanarChain plant_arm, const ChainPlantParameters& plant, ChainController controller,
                                 ChainOutputWeights weights)
    : arm_(std::move(plant_arm)),
      p_(plant),
      controller_(std::move(controller)),
      weights_(std::move(weights)),
      wall_(plant.wall),
      camera_(plant.camera) {
  if (controller_.arm().dof() != arm_.dof()) {
    throw std::invalid_argument("the controller's arm has " + std::to_string(controller_.arm().dof()) +
                                " joints, the plant's " + std::to_string(arm_.dof()));
  }
  if (weights_.eps_xi.size() != arm_.dof()) {
    throw std::invalid_argument("analysis.eps_xi: has " + std::to_string(weights_.eps_xi.size()) +
                                " entries: the arm has " + std::to_string(arm_.dof()) + " joints");
  }
}

ChainLoopWorkspace ChainClosedLoop::make_workspace() const {
  const int n = arm_.dof();
  return ChainLoopWorkspace{arm_.make_data(),
                            controller_.make_output(),
                            Eigen::VectorXd::Zero(n),
                            Eigen::VectorXd::Zero(n),
                            Eigen::VectorXd::Zero(n),
                            Eigen::VectorXd::Zero(n),
                            Eigen::VectorXd::Zero(n),
                            Vec2::Zero(),
                            Vec2::Zero(),
                            Vec2::Zero(),
                            Vec2::Zero(),
                            Vec2::Zero(),
                            TargetEstimate{}};
}

ChainState ChainClosedLoop::initial_state(const Eigen::VectorXd& q0, const Eigen::VectorXd& dq0) const {
  const int n = arm_.dof();
  if (q0.size() != n || dq0.size() != n) {
    throw std::invalid_argument("initial.q, initial.dq: need " + std::to_string(n) + " entries each (the arm's joints)");
  }
  ChainState x(static_cast<std::size_t>(2 * n + 3), 0.0);
  Eigen::Map<Eigen::VectorXd>(x.data(), n) = q0;
  Eigen::Map<Eigen::VectorXd>(x.data() + n, n) = dq0;
  return x;
}

void ChainClosedLoop::core(double t, const ChainState& x, const Eigen::VectorXd* held, const TargetObserver* observer,
                           ChainLoopWorkspace& w) const noexcept {
  const int n = arm_.dof();
  w.q = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  w.dq = Eigen::Map<const Eigen::VectorXd>(x.data() + n, n);
  PlanarChainData& a = w.plant;
  arm_.kinematics(w.q, a);
  w.p_wo = p_.target.position_at(t);
  w.dp_wo = p_.target.velocity_at(t);
  w.d = p_.disturbance.at(t);
  // The wall (8) pushes on the tool; the camera (4) sees the target from its own origin.
  w.F = wall_.force(a.p_tool);
  w.f = camera_.image(rotation(a.cos_theta, a.sin_theta), a.p_cam, w.p_wo);
  const ChainMeasurement m{t, w.q, w.dq, w.F, w.f};
  if (observer) {
    // The torque from the estimate. s, ξ and u (hence V, uᵀν, z) stay those of the true image: with
    // image: frame they are the estimated update's own, with predicted a second update gives them.
    w.estimate = observer->predict(t);
    const ChainControllerParameters& p = controller_.parameters();
    const Vec2 s(w.F[0] - p.desired_force, a.sin_theta * w.f[0] + a.cos_theta * w.f[1] - p.desired_image);
    controller_.update_estimated(m, s, w.estimate, w.controller);
    w.tau_total = w.controller.tau;
    if (p.image == ImageSource::predicted) controller_.update(m, w.controller);
  } else {
    controller_.update(m, w.controller);
    w.tau_total = w.controller.tau;
  }
  if (held) w.tau_total = *held;
  w.tau = w.tau_total;  // the torque that drives the plant
  // (3): every generalised force on the joints; the wall and the disturbance act at the tool.
  w.tau_total.noalias() += a.J_tool.transpose() * (w.F + w.d);
  arm_.forward_dynamics(w.q, w.dq, w.tau_total, a);
  // The supply (24) with the plant's J_y: the controller's J_yᵀK_Fc s is its model's.
  w.JtKs.noalias() = a.J_y.transpose() * controller_.parameters().K_Fc.cwiseProduct(w.controller.s);
}

void ChainClosedLoop::evaluate(double t, const ChainState& x, ChainLoopWorkspace& w, ChainSample& o) const noexcept {
  fill(t, x, nullptr, nullptr, w, o);
}

void ChainClosedLoop::evaluate(double t, const ChainState& x, const Eigen::VectorXd& tau, ChainLoopWorkspace& w,
                               ChainSample& o) const noexcept {
  fill(t, x, &tau, nullptr, w, o);
}

void ChainClosedLoop::evaluate(double t, const ChainState& x, const TargetObserver& observer, ChainLoopWorkspace& w,
                               ChainSample& o) const noexcept {
  fill(t, x, nullptr, &observer, w, o);
  o.p_wo_hat = w.estimate.position;
  o.dp_wo_hat = w.estimate.velocity;
}

void ChainClosedLoop::fill(double t, const ChainState& x, const Eigen::VectorXd* held, const TargetObserver* observer,
                           ChainLoopWorkspace& w, ChainSample& o) const noexcept {
  core(t, x, held, observer, w);
  const PlanarChainData& a = w.plant;
  const ChainControllerOutput& co = w.controller;
  o.t = t;
  o.q = w.q;
  o.dq = w.dq;
  o.ddq = a.ddq;
  o.xi = co.xi;
  o.u_xi = co.u_xi;
  o.u_d = co.u_d;
  o.tau = w.tau;
  o.p_tool = a.p_tool;
  o.p_cam = a.p_cam;
  o.theta = std::atan2(a.sin_theta, a.cos_theta);
  o.p_wo = w.p_wo;
  o.dp_wo = w.dp_wo;
  o.d = w.d;
  o.F = w.F;
  o.f = w.f;
  o.c = Camera::virtual_image(rotation(a.cos_theta, a.sin_theta), w.f);
  o.s = co.s;
  o.in_contact = wall_.in_contact(a.p_tool);
  o.in_image = camera_.in_image(w.f);
  // Storage, supply and the L2 quantities: the plant's (true) model with the controller's gains, as
  // ClosedLoop's. M is the plant's, from the forward dynamics above.
  const Vec2& K_Fc = controller_.parameters().K_Fc;
  o.V = storage_function(a.M, o.xi, o.s, K_Fc, p_.wall.stiffness[0], camera_.scale());
  o.uv = supply_rate_from<Eigen::VectorXd>(w.JtKs, o.xi, o.u_xi, o.u_d);
  o.z_norm = std::sqrt(controlled_output_squared_norm(weights_.eps_xi, weights_.eps_s, o.xi, o.s));
  o.w_norm2 = disturbance_vector(o.d, o.dp_wo).squaredNorm();
  o.manipulability = std::sqrt(std::max(0.0, (a.J_y * a.J_y.transpose()).determinant()));
}

void ChainClosedLoop::rhs(const ChainState& x, ChainState& dxdt, double t, ChainLoopWorkspace& w) const noexcept {
  derivative(x, dxdt, t, nullptr, nullptr, w);
}

void ChainClosedLoop::rhs(const ChainState& x, ChainState& dxdt, double t, const Eigen::VectorXd& tau,
                          ChainLoopWorkspace& w) const noexcept {
  derivative(x, dxdt, t, &tau, nullptr, w);
}

void ChainClosedLoop::rhs(const ChainState& x, ChainState& dxdt, double t, const TargetObserver& observer,
                          ChainLoopWorkspace& w) const noexcept {
  derivative(x, dxdt, t, nullptr, &observer, w);
}

void ChainClosedLoop::derivative(const ChainState& x, ChainState& dxdt, double t, const Eigen::VectorXd* held,
                                 const TargetObserver* observer, ChainLoopWorkspace& w) const noexcept {
  ++evaluations_;
  core(t, x, held, observer, w);
  const int n = arm_.dof();
  const ChainControllerOutput& co = w.controller;
  for (int i = 0; i < n; ++i) {
    dxdt[static_cast<std::size_t>(i)] = w.dq[i];
    dxdt[static_cast<std::size_t>(n + i)] = w.plant.ddq[i];
  }
  dxdt[static_cast<std::size_t>(2 * n)] = supply_rate_from<Eigen::VectorXd>(w.JtKs, co.xi, co.u_xi, co.u_d);
  dxdt[static_cast<std::size_t>(2 * n + 1)] = controlled_output_squared_norm(weights_.eps_xi, weights_.eps_s, co.xi, co.s);
  dxdt[static_cast<std::size_t>(2 * n + 2)] = disturbance_vector(w.d, w.dp_wo).squaredNorm();
}

}  // namespace visforce
