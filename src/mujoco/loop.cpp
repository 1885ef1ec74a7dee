// The closed loop on the MuJoCo plant, with the same PassivityController as the analytic plant.
#include <algorithm>

#include <mujoco/mujoco.h>

#include "mujoco/handlers.hpp"
#include "mujoco/loop_parts.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/monitor.hpp"

namespace visforce {
namespace {

using mujoco_detail::measure;

// The continuous loop: one controller update per MuJoCo step.
SimulationResult simulate_continuous(const Scenario& sc, MujocoModel& P, const PassivityController& controller,
                                     MujocoRunInfo& info) {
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
  mujoco_detail::Stepper stepper(P, watcher, info, r);

  for (const double b : ends) {
    while (!failed) {
      measure(sc, P, camera, controller, t, s);
      if (!sample_finite(s)) {
        watcher.fail(t, EventKind::non_finite, "a state, torque, error or storage value became non-finite");
        failed = true;
        break;
      }
      if (have_prev) mujoco_detail::accumulate(integrals, prev, s);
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

      mujoco_detail::actuate(P, s, s.tau);
      // The step: to the next sample or breakpoint when nearer than h, without slivers.
      const double stop = std::min(b, k < n ? sample_time(k + (on_sample ? 1 : 0)) : b);
      double next = t + h;
      if (next >= stop - 1e-6 * h) next = stop;
      stepper.step(next - t);

      if (on_sample) {
        s.ddq = Vec2(d->qacc[0], d->qacc[1]);  // the acceleration of this step, at t
        watcher.watch(s);
        r.samples.push_back(s);
        ++k;
      }
      if (!stepper.take(next)) {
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
  mujoco_detail::finish(r, info, s, failed, integrals);
  return r;
}

}  // namespace

SimulationResult simulate_mujoco(const Scenario& sc, MujocoModel& P, const PassivityController& controller,
                                 MujocoRunInfo* info_out) {
  const mujoco_detail::HandlerScope handlers;
  take_mujoco_warnings();
  MujocoRunInfo info;
  SimulationResult r = sc.sensing ? mujoco_detail::simulate_sampled(sc, P, controller, info)
                                  : simulate_continuous(sc, P, controller, info);
  if (info_out) *info_out = std::move(info);
  return r;
}

SimulationResult simulate_mujoco(const Scenario& sc, MujocoRunInfo* info) {
  MujocoModel plant(sc);
  const PassivityController controller(sc.controller);
  return simulate_mujoco(sc, plant, controller, info);
}

}  // namespace visforce
