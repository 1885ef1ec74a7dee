// The closed loop on the MuJoCo plant, with the same PassivityController as the analytic plant.
#include <algorithm>
#include <cstdint>
#include <optional>

#include <mujoco/mujoco.h>

#include "visforce/mujoco/mujoco_handlers.hpp"
#include "mujoco/loop_parts.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/monitor.hpp"

namespace visforce {
namespace {

using mujoco_detail::measure;

// The estimated loop's observer in the continuous loop: frames of the exact image and the encoders
// at t_j = j / observer.rate, each a step end (the steps are shortened to land there).
class ContinuousObserver {
 public:
  explicit ContinuousObserver(const PassivityController& controller)
      : controller_(controller),
        observer_(controller.parameters().observer,
                  controller.parameters().observer.measurement_noise.value_or(
                      default_measurement_noise(controller.camera_scale(), 0.0, 0.0))) {}

  const TargetObserver& observer() const { return observer_; }
  double next_frame_time() const { return static_cast<double>(frames_) / observer_.parameters().rate; }

  // At t, from MuJoCo's state in `s` (measured): the frames due (t_j <= t + 1e-9), then the torque
  // from the estimate predicted to t.
  void act(LoopSample& s) noexcept {
    while (next_frame_time() <= s.t + kScheduleTolerance) {
      observer_.update(next_frame_time(), controller_.target_measurement(s.q, s.f));
      ++frames_;
    }
    mujoco_detail::apply_estimate(controller_, observer_, s);
  }

 private:
  const PassivityController& controller_;
  TargetObserver observer_;
  std::uint64_t frames_ = 0;
};

// The continuous loop: one controller update per MuJoCo step; with target_velocity estimated the
// controller uses the observer's estimate (docs/mujoco-plant.md).
SimulationResult simulate_continuous(const Scenario& sc, MujocoModel& P, const PassivityController& controller,
                                     MujocoRunInfo& info) {
  SimulationResult r;
  std::optional<ContinuousObserver> observer;
  if (controller.parameters().target_velocity == TargetVelocity::estimated) {
    observer.emplace(controller);
    r.observer.emplace();
  }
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
  const auto record = [&](const LoopSample& sample) {
    watcher.watch(sample);
    r.samples.push_back(sample);
    if (observer) {
      r.observer->max_position_error =
          std::max(r.observer->max_position_error, (sample.p_wo - sample.p_wo_hat).norm());
    }
  };

  for (const double b : ends) {
    while (!failed) {
      measure(sc, P, camera, controller, t, s);
      if (observer) observer->act(s);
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
          record(s);
          ++k;
        }
        break;
      }

      mujoco_detail::actuate(P, s, s.tau);
      // The step: to the next sample, breakpoint or observer frame when nearer than h, without
      // slivers.
      double stop = std::min(b, k < n ? sample_time(k + (on_sample ? 1 : 0)) : b);
      if (observer) stop = std::min(stop, observer->next_frame_time());
      double next = t + h;
      if (next >= stop - 1e-6 * h) next = stop;
      if (observer) {
        r.observer->add_velocity_error(sc.plant.target, observer->observer(), t, next);
      }
      stepper.step(next - t);

      if (on_sample) {
        s.ddq = Vec2(d->qacc[0], d->qacc[1]);  // the acceleration of this step, at t
        record(s);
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
  if (observer) r.observer->updates = observer->observer().updates();
  return r;
}

}  // namespace

SimulationResult simulate_mujoco(const Scenario& sc, MujocoModel& P, const PassivityController& controller,
                                 MujocoRunInfo* info_out, FrameSource* source) {
  const mujoco_detail::HandlerScope handlers;
  take_mujoco_warnings();
  MujocoRunInfo info;
  SimulationResult r = sc.sensing ? mujoco_detail::simulate_sampled(sc, P, controller, info, source)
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
