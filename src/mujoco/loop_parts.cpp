// The pieces both MuJoCo loops are made of.
#include "mujoco/loop_parts.hpp"

#include <array>
#include <string>
#include <vector>

#include "visforce/core/storage.hpp"

namespace visforce::mujoco_detail {

void measure(const Scenario& sc, const MujocoModel& P, const Camera& camera, const PassivityController& controller,
             double t, LoopSample& o) {
  const PlantParameters& pp = sc.plant;
  o.t = t;
  o.q = P.q();
  o.dq = P.dq();
  o.p_wc = P.end_effector();
  o.theta = P.end_effector_angle();
  const Mat2 J = P.jacobian();
  o.det_J = J.determinant();
  o.p_wo = pp.target.position_at(t);
  o.dp_wo = pp.target.velocity_at(t);
  o.d = pp.disturbance.at(t);
  o.ddq = Vec2::Zero();  // MuJoCo's acceleration of the step from t, set once the step is taken
  o.F = P.contact_force();
  // 1e-12 m: below the rounding of MuJoCo's kinematic chain (a tip placed exactly on the surface
  // reads x0 - x = -6e-17 m), far below any penetration the contact produces.
  o.in_contact = P.has_contact() || P.wall_surface() - o.p_wc[0] >= -1e-12;
  o.f = camera.image(o.theta, o.p_wc, o.p_wo);
  o.c = Camera::virtual_image(o.theta, o.f);
  o.in_image = camera.in_image(o.f);

  ControllerOutput co;
  controller.update(Measurement{t, o.q, o.dq, o.F, o.f}, co);
  take_controller_output(o, co);

  const Vec2& K_Fc = controller.parameters().K_Fc;
  o.V = storage_function(P.mass_matrix(), o.xi, o.s, K_Fc, pp.wall.stiffness[0], camera.scale());
  o.uv = supply_rate(J, K_Fc, o.xi, o.s, o.u_xi, o.u_d);
  o.z_norm = controlled_output(sc.weights.eps_xi, sc.weights.eps_s, o.xi, o.s).norm();
  o.w_norm2 = disturbance_vector(o.d, o.dp_wo).squaredNorm();
}

void apply_estimate(const PassivityController& controller, const TargetObserver& observer, LoopSample& o) noexcept {
  const TargetEstimate e = observer.predict(o.t);
  ControllerOutput co;
  // o.s is the true image's s: update_estimated replaces its c_y with the prediction when asked to.
  controller.update_estimated(Measurement{o.t, o.q, o.dq, o.F, o.f}, TwoLinkArm::trig(o.q), o.s, e, co);
  o.tau = co.tau;
  o.p_wo_hat = e.position;
  o.dp_wo_hat = e.velocity;
}

void apply_disturbance_and_target(MujocoScene& P, const Vec2& disturbance, const Vec2& p_wo) noexcept {
  mjModel* m = P.model();
  mjData* d = P.data();
  mju_zero(d->qfrc_applied, m->nv);
  if (disturbance[0] != 0.0 || disturbance[1] != 0.0) {
    const mjtNum force[3] = {disturbance[0], disturbance[1], 0.0}, torque[3] = {0.0, 0.0, 0.0};
    mj_applyFT(m, d, force, torque, d->site_xpos + 3 * P.end_effector_site(), P.tip_body(), d->qfrc_applied);
  }
  d->mocap_pos[3 * P.target_mocap() + 0] = p_wo[0];
  d->mocap_pos[3 * P.target_mocap() + 1] = p_wo[1];
}

void actuate(MujocoModel& P, const LoopSample& s, const Vec2& tau) noexcept {
  mjData* d = P.data();
  d->ctrl[0] = tau[0];
  d->ctrl[1] = tau[1];
  apply_disturbance_and_target(P, s.d, s.p_wo);
}

void Stepper::step(double dt) {
  m_->opt.timestep = dt;
  for (int i = 0; i < mjNWARNING; ++i) d_->warning[i].number = 0;
  time_before_ = d_->time;
  mj_step(m_, d_);
  ++steps_;
}

bool Stepper::take(double t_end) {
  const mjData* d = d_;
  const std::vector<std::string> messages = take_mujoco_warnings();
  bool reset = d->time < time_before_;
  for (int i = 0; i < mjNWARNING; ++i) {
    const int count = d->warning[i].number;
    if (count <= 0) continue;
    const std::string text = mju_warningText(i, d->warning[i].lastinfo);
    info_.warnings[text] += static_cast<std::uint64_t>(count);
    if (i == mjWARN_BADQPOS || i == mjWARN_BADQVEL || i == mjWARN_BADQACC) reset = true;
    if (!seen_[i]++) watcher_.note(t_end, EventKind::mujoco_warning, text);
  }
  for (const std::string& msg : messages) {
    if (info_.warnings.count(msg) == 0) {
      info_.warnings[msg] += 1;
      watcher_.note(t_end, EventKind::mujoco_warning, msg);
    }
  }
  if (reset) {
    info_.state_reset = true;
    watcher_.fail(t_end, EventKind::mujoco_state_reset,
                  "mj_step reset the state after a non-finite or huge position, velocity or acceleration");
    return false;
  }
  return true;
}

void finish(SimulationResult& r, MujocoRunInfo& info, const LoopSample& last, bool failed, const LoopState& integrals) {
  info.final_sample = failed && !r.samples.empty() ? r.samples.back() : last;
  r.final_time = info.final_sample.t;
  const LoopSample& f = info.final_sample;
  r.final_state = integrals;
  r.final_state[kQ1] = f.q[0];
  r.final_state[kQ2] = f.q[1];
  r.final_state[kDq1] = f.dq[0];
  r.final_state[kDq2] = f.dq[1];
  r.rhs_evaluations = r.steps;  // one controller update and one MuJoCo step each
}

}  // namespace visforce::mujoco_detail
