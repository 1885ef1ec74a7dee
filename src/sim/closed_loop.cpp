#include "visforce/sim/closed_loop.hpp"

#include "visforce/core/storage.hpp"

namespace visforce {

Plant::Plant(const PlantParameters& p) : p_(p), arm_(p.arm), camera_(p.camera), wall_(p.wall) {}

ClosedLoop::ClosedLoop(const Plant& plant, const PassivityController& controller, const OutputWeights& weights)
    : plant_(plant), controller_(controller), weights_(weights) {}

LoopState ClosedLoop::initial_state(const Vec2& q0, const Vec2& dq0) {
  return {q0[0], q0[1], dq0[0], dq0[1], 0.0, 0.0, 0.0};
}

namespace {

// What both the right-hand side and a full sample need: the plant at (t, x), the controller's
// update, and the plant's forward dynamics. One set of sines and cosines serves both the plant's
// arm model and the controller's (they depend on the measured q only); each model still evaluates
// its own parameters.
struct Core {
  Vec2 q, dq, ddq;
  JointTrig trig;
  ArmData a;           // the plant's arm at (q, q̇)
  Vec2 p_wo, dp_wo, d, F, f;
  ControllerOutput co;
  Vec2 tau;                 // the torque that drives the plant
  TargetEstimate estimate;  // the continuous estimated loop's, predicted to t
};

// `held`: the torque that drives the plant, when it is not the controller's continuous one;
// `observer`: the continuous estimated loop's observer, whose prediction to t the controller uses.
inline void core(const Plant& plant, const PassivityController& controller, double t, const LoopState& x,
                 Core& c, const Vec2* held, const TargetObserver* observer) noexcept {
  const PlantParameters& pp = plant.parameters();
  c.q << x[kQ1], x[kQ2];
  c.dq << x[kDq1], x[kDq2];
  c.trig = TwoLinkArm::trig(c.q);
  plant.arm().compute(c.trig, c.q, c.dq, c.a);
  c.p_wo = pp.target.position_at(t);
  c.dp_wo = pp.target.velocity_at(t);
  c.d = pp.disturbance.at(t);
  c.F = plant.wall().force(c.a.p_wc);
  // Image (4): f = (λ/z_wo) Rᵀ(θ)(p_wo − p_wc), with R(θ) from θ's sine and cosine above; the same
  // as Camera::image.
  const Vec2 r = c.p_wo - c.a.p_wc;
  const double k = plant.camera().scale();
  c.f << k * (c.trig.c12 * r[0] + c.trig.s12 * r[1]), k * (-c.trig.s12 * r[0] + c.trig.c12 * r[1]);
  const Measurement m{t, c.q, c.dq, c.F, c.f};
  if (observer) {
    // The torque from the estimate. s, ξ and u (hence V, uᵀν, z) stay those of the true image: with
    // image: frame they are the estimated update's own, with predicted a second update gives them.
    c.estimate = observer->predict(t);
    const ControllerParameters& p = controller.parameters();
    const Vec2 s(c.F[0] - p.desired_force, c.trig.s12 * c.f[0] + c.trig.c12 * c.f[1] - p.desired_image);
    controller.update_estimated(m, c.trig, s, c.estimate, c.co);
    c.tau = c.co.tau;
    if (p.image == ImageSource::predicted) controller.update(m, c.trig, c.co);
  } else {
    controller.update(m, c.trig, c.co);
    c.tau = c.co.tau;
  }
  if (held) c.tau = *held;
  // Plant dynamics (3): every generalised force on the joints.
  c.ddq = TwoLinkArm::forward_dynamics(c.a, c.dq, c.tau + c.a.J_p.transpose() * (c.F + c.d));
}

}  // namespace

void ClosedLoop::evaluate(double t, const LoopState& x, LoopSample& o) const noexcept {
  fill(t, x, nullptr, nullptr, o);
}

void ClosedLoop::evaluate(double t, const LoopState& x, const Vec2& tau, LoopSample& o) const noexcept {
  fill(t, x, &tau, nullptr, o);
}

void ClosedLoop::evaluate(double t, const LoopState& x, const TargetObserver& observer, LoopSample& o) const noexcept {
  fill(t, x, nullptr, &observer, o);
}

void ClosedLoop::fill(double t, const LoopState& x, const Vec2* held, const TargetObserver* observer,
                      LoopSample& o) const noexcept {
  Core c;
  core(plant_, controller_, t, x, c, held, observer);
  const ArmData& a = c.a;
  o.t = t;
  o.q = c.q;
  o.dq = c.dq;
  o.ddq = c.ddq;
  o.p_wc = a.p_wc;
  o.theta = a.theta;
  o.det_J = a.J_p.determinant();
  o.p_wo = c.p_wo;
  o.dp_wo = c.dp_wo;
  o.d = c.d;
  o.in_contact = plant_.wall().in_contact(a.p_wc);
  o.F = c.F;
  o.f = c.f;
  // Virtual image c = R(θ) f (7), as Camera::virtual_image.
  o.c << a.c12 * c.f[0] - a.s12 * c.f[1], a.s12 * c.f[0] + a.c12 * c.f[1];
  o.in_image = plant_.camera().in_image(o.f);
  o.s = c.co.s;
  o.xi = c.co.xi;
  o.u_xi = c.co.u_xi;
  o.u_d = c.co.u_d;
  o.tau = c.tau;
  if (observer) {
    o.p_wo_hat = c.estimate.position;
    o.dp_wo_hat = c.estimate.velocity;
  }

  // Storage, supply and the L2 quantities use the plant's (true) model with the controller's gains.
  const Vec2& K_Fc = controller_.parameters().K_Fc;
  o.V = storage_function(a.M, o.xi, o.s, K_Fc, plant_.parameters().wall.stiffness[0], plant_.camera().scale());
  o.uv = supply_rate(a.J_p, K_Fc, o.xi, o.s, o.u_xi, o.u_d);
  o.z_norm = controlled_output(weights_.eps_xi, weights_.eps_s, o.xi, o.s).norm();
  o.w_norm2 = disturbance_vector(o.d, o.dp_wo).squaredNorm();
}

void ClosedLoop::operator()(const LoopState& x, LoopState& dxdt, double t) const noexcept {
  rhs(x, dxdt, t, nullptr, nullptr);
}

void ClosedLoop::derivative(const LoopState& x, LoopState& dxdt, double t, const Vec2& tau) const noexcept {
  rhs(x, dxdt, t, &tau, nullptr);
}

void ClosedLoop::derivative(const LoopState& x, LoopState& dxdt, double t, const TargetObserver& observer) const noexcept {
  rhs(x, dxdt, t, nullptr, &observer);
}

void ClosedLoop::rhs(const LoopState& x, LoopState& dxdt, double t, const Vec2* held,
                     const TargetObserver* observer) const noexcept {
  ++evaluations_;
  // The lean path: only what the derivative of the augmented state needs (no V, c, det J_p).
  Core c;
  core(plant_, controller_, t, x, c, held, observer);
  const ControllerOutput& co = c.co;
  dxdt[kQ1] = x[kDq1];
  dxdt[kQ2] = x[kDq2];
  dxdt[kDq1] = c.ddq[0];
  dxdt[kDq2] = c.ddq[1];
  dxdt[kSupplyIntegral] = supply_rate(c.a.J_p, controller_.parameters().K_Fc, co.xi, co.s, co.u_xi, co.u_d);
  dxdt[kZEnergy] = controlled_output(weights_.eps_xi, weights_.eps_s, co.xi, co.s).squaredNorm();
  dxdt[kWEnergy] = disturbance_vector(c.d, c.dp_wo).squaredNorm();
}

}  // namespace visforce
