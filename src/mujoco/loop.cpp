// The closed loop on the MuJoCo plant, with the same PassivityController as the analytic plant.
#include <algorithm>
#include <array>
#include <cmath>

#include <mujoco/mujoco.h>

#include "mujoco/handlers.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/storage.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/monitor.hpp"

namespace visforce {
namespace {

// Every quantity of the loop at the state MuJoCo's last mj_forward saw, with the controller's
// torque for it. Mirrors ClosedLoop::evaluate, with the plant's quantities taken from MuJoCo.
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
  o.s = co.s;
  o.xi = co.xi;
  o.u_xi = co.u_xi;
  o.u_d = co.u_d;
  o.tau = co.tau;

  const Vec2& K_Fc = controller.parameters().K_Fc;
  o.V = storage_function(P.mass_matrix(), o.xi, o.s, K_Fc, pp.wall.stiffness[0], camera.scale());
  o.uv = supply_rate(J, K_Fc, o.xi, o.s, o.u_xi, o.u_d);
  o.z_norm = controlled_output(sc.weights.eps_xi, sc.weights.eps_s, o.xi, o.s).norm();
  o.w_norm2 = disturbance_vector(o.d, o.dp_wo).squaredNorm();
}

}  // namespace

SimulationResult simulate_mujoco(const Scenario& sc, MujocoModel& P, const PassivityController& controller,
                                 MujocoRunInfo* info_out) {
  const mujoco_detail::HandlerScope handlers;
  take_mujoco_warnings();
  MujocoRunInfo info;
  SimulationResult r;
  const SimulationOptions& o = sc.simulation;
  AssumptionMonitor watcher(o.singular_det, P.wall_surface(), "MuJoCo's unilateral contact", r);
  const Camera camera(sc.plant.camera);
  mjModel* m = P.model();
  mjData* d = P.data();
  const std::size_t n = output_sample_count(o);
  r.samples.reserve(n);
  for (const std::string& w : P.warnings()) watcher.note(0.0, EventKind::mujoco_warning, w);

  mj_resetData(m, d);
  P.set_state(sc.q0, sc.dq0);
  d->time = 0.0;
  mj_forward(m, d);

  const double h = sc.mujoco.timestep;
  const double eps = 1e-12 * std::max(1.0, o.duration);
  const std::vector<double> ends = segment_ends(sc.plant, o.duration);
  std::size_t k = 0;  // next output sample
  auto sample_time = [&](std::size_t i) { return static_cast<double>(i) / o.output_rate; };
  double t = 0.0;
  LoopSample s, prev;
  LoopState integrals{};  // only the integrals are used
  bool have_prev = false, failed = false;
  std::array<int, mjNWARNING> seen{};

  for (const double b : ends) {
    while (!failed) {
      measure(sc, P, camera, controller, t, s);
      if (!sample_finite(s)) {
        watcher.fail(t, EventKind::non_finite, "a state, torque, error or storage value became non-finite");
        failed = true;
        break;
      }
      if (have_prev) {
        const double dt = t - prev.t;
        integrals[kSupplyIntegral] += 0.5 * dt * (prev.uv + s.uv);
        integrals[kZEnergy] += 0.5 * dt * (prev.z_norm * prev.z_norm + s.z_norm * s.z_norm);
        integrals[kWEnergy] += 0.5 * dt * (prev.w_norm2 + s.w_norm2);
      }
      prev = s;
      have_prev = true;
      const bool on_sample = k < n && t >= sample_time(k) - eps;
      if (t >= b - eps) {
        // The end of this segment: its sample (if any) is recorded at the start of the next one,
        // where the target and the disturbance take their new values; at the end of the run, here.
        if (b == ends.back() && on_sample) {
          s.ddq = Vec2(d->qacc[0], d->qacc[1]);
          watcher.watch(s);
          r.samples.push_back(s);
          ++k;
        }
        break;
      }

      // Actuation: motor torques τ, the disturbance d at the end-effector point, the target marker.
      d->ctrl[0] = s.tau[0];
      d->ctrl[1] = s.tau[1];
      mju_zero(d->qfrc_applied, m->nv);
      if (s.d[0] != 0.0 || s.d[1] != 0.0) {
        const mjtNum force[3] = {s.d[0], s.d[1], 0.0}, torque[3] = {0.0, 0.0, 0.0};
        mj_applyFT(m, d, force, torque, d->site_xpos + 3 * P.end_effector_site(), P.tip_body(), d->qfrc_applied);
      }
      d->mocap_pos[3 * P.target_mocap() + 0] = s.p_wo[0];
      d->mocap_pos[3 * P.target_mocap() + 1] = s.p_wo[1];

      // The step: to the next sample or breakpoint when nearer than h, without slivers.
      const double stop = std::min(b, k < n ? sample_time(k + (on_sample ? 1 : 0)) : b);
      double next = t + h;
      if (next >= stop - 1e-6 * h) next = stop;
      m->opt.timestep = next - t;
      for (int i = 0; i < mjNWARNING; ++i) d->warning[i].number = 0;
      const double time_before = d->time;
      mj_step(m, d);
      ++r.steps;

      if (on_sample) {
        s.ddq = Vec2(d->qacc[0], d->qacc[1]);  // the acceleration of this step, at t
        watcher.watch(s);
        r.samples.push_back(s);
        ++k;
      }
      const std::vector<std::string> messages = take_mujoco_warnings();
      bool reset = d->time < time_before;
      for (int i = 0; i < mjNWARNING; ++i) {
        const int count = d->warning[i].number;
        if (count <= 0) continue;
        const std::string text = mju_warningText(i, d->warning[i].lastinfo);
        info.warnings[text] += static_cast<std::uint64_t>(count);
        if (i == mjWARN_BADQPOS || i == mjWARN_BADQVEL || i == mjWARN_BADQACC) reset = true;
        if (!seen[i]++) watcher.note(next, EventKind::mujoco_warning, text);
      }
      for (const std::string& msg : messages) {
        if (info.warnings.count(msg) == 0) {
          info.warnings[msg] += 1;
          watcher.note(next, EventKind::mujoco_warning, msg);
        }
      }
      if (reset) {
        info.state_reset = true;
        watcher.fail(next, EventKind::mujoco_state_reset,
                     "mj_step reset the state after a non-finite or huge position, velocity or acceleration");
        failed = true;
        break;
      }
      t = next;
      mj_forward(m, d);  // contact and kinematics at the new state, for its measurement
      if (r.steps >= o.max_steps) {
        watcher.fail(t, EventKind::integrator_failure, "more than " + std::to_string(o.max_steps) + " steps");
        failed = true;
        break;
      }
    }
    if (failed) break;
  }
  m->opt.timestep = h;

  info.final_sample = failed && !r.samples.empty() ? r.samples.back() : s;
  r.final_time = info.final_sample.t;
  const LoopSample& f = info.final_sample;
  r.final_state = integrals;
  r.final_state[kQ1] = f.q[0];
  r.final_state[kQ2] = f.q[1];
  r.final_state[kDq1] = f.dq[0];
  r.final_state[kDq2] = f.dq[1];
  r.rhs_evaluations = r.steps;  // one controller update and one MuJoCo step each
  if (info_out) *info_out = std::move(info);
  return r;
}

SimulationResult simulate_mujoco(const Scenario& sc, MujocoRunInfo* info) {
  MujocoModel plant(sc);
  const PassivityController controller(sc.controller);
  return simulate_mujoco(sc, plant, controller, info);
}

}  // namespace visforce
