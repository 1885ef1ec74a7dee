#include "visforce/closed_loop.hpp"

#include "visforce/storage.hpp"

namespace visforce {

Plant::Plant(const PlantParameters& p) : p_(p), arm_(p.arm), camera_(p.camera), wall_(p.wall) {}

ClosedLoop::ClosedLoop(const Plant& plant, const PassivityController& controller, const OutputWeights& weights)
    : plant_(plant), controller_(controller), weights_(weights) {}

LoopState ClosedLoop::initial_state(const Vec2& q0, const Vec2& dq0) {
  return {q0[0], q0[1], dq0[0], dq0[1], 0.0, 0.0, 0.0};
}

void ClosedLoop::evaluate(double t, const LoopState& x, LoopSample& o) const noexcept {
  const PlantParameters& pp = plant_.parameters();
  o.t = t;
  o.q << x[0], x[1];
  o.dq << x[2], x[3];
  ArmData a;
  plant_.arm().compute(o.q, o.dq, a);
  o.p_wc = a.p_wc;
  o.theta = a.theta;
  o.det_J = a.J_p.determinant();
  o.p_wo = pp.target.position_at(t);
  o.dp_wo = pp.target.velocity_at(t);
  o.d = pp.disturbance.at(t);
  o.in_contact = plant_.wall().in_contact(a.p_wc);
  o.F = plant_.wall().force(a.p_wc);
  o.f = plant_.camera().image(a.theta, a.p_wc, o.p_wo);
  o.c = Camera::virtual_image(a.theta, o.f);
  o.in_image = plant_.camera().in_image(o.f);

  ControllerOutput co;
  controller_.update(Measurement{t, o.q, o.dq, o.F, o.f}, co);
  o.s = co.s;
  o.xi = co.xi;
  o.u_xi = co.u_xi;
  o.u_d = co.u_d;
  o.tau = co.tau;

  // Plant dynamics (3): every generalised force on the joints.
  o.ddq = TwoLinkArm::forward_dynamics(a, o.dq, o.tau + a.J_p.transpose() * (o.F + o.d));

  // Storage, supply and the L2 quantities use the plant's (true) model with the controller's gains.
  const Vec2& K_Fc = controller_.parameters().K_Fc;
  o.V = storage_function(a.M, o.xi, o.s, K_Fc, pp.wall.stiffness[0], plant_.camera().scale());
  o.uv = supply_rate(a.J_p, K_Fc, o.xi, o.s, o.u_xi, o.u_d);
  o.z_norm = controlled_output(weights_.eps_xi, weights_.eps_s, o.xi, o.s).norm();
  o.w_norm2 = disturbance_vector(o.d, o.dp_wo).squaredNorm();
}

void ClosedLoop::operator()(const LoopState& x, LoopState& dxdt, double t) const noexcept {
  ++evaluations_;
  LoopSample o;
  evaluate(t, x, o);
  dxdt[0] = x[2];
  dxdt[1] = x[3];
  dxdt[2] = o.ddq[0];
  dxdt[3] = o.ddq[1];
  dxdt[4] = o.uv;
  dxdt[5] = o.z_norm * o.z_norm;
  dxdt[6] = o.w_norm2;
}

}  // namespace visforce
