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

// The estimated loop's observer in the continuous loop: frames of the exact image and the encoders
// at t_j = j / observer.rate, each a step end (the steps are shortened to land there).
class ContinuousObserver {
 public:
  explicit ContinuousObserver(const PassivityController& controller)
      : controller_(controller),
        observer_(controller.parameters().observer,
                  measurement_noise_of(controller.parameters().observer, controller.camera_scale(), 0.0, 0.0)) {}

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

// The continuous loop's hooks on the two-link arm (run_continuous): the sample of MuJoCo's state,
// the observer's frames and estimate when target_velocity is estimated.
class TwoLinkContinuous {
 public:
  TwoLinkContinuous(const Scenario& sc, MujocoModel& P, const PassivityController& controller,
                    std::optional<ContinuousObserver>& observer, AssumptionMonitor& watcher, SimulationResult& r)
      : sc_(sc), P_(P), controller_(controller), camera_(sc.plant.camera), observer_(observer), watcher_(watcher), r_(r) {}

  bool measure(double t) {
    mujoco_detail::measure(sc_, P_, camera_, controller_, t, s_);
    if (observer_) observer_->act(s_);
    return sample_finite(s_);
  }
  void accumulate() { integrals_.add(s_); }
  void actuate() { mujoco_detail::actuate(P_, s_, s_.tau); }
  double limit_stop(double stop) const { return observer_ ? std::min(stop, observer_->next_frame_time()) : stop; }
  void before_step(double t, double next) {
    if (observer_) r_.observer->add_velocity_error(sc_.plant.target, observer_->observer(), t, next);
  }
  void record() {
    const mjData* d = P_.data();
    s_.ddq = Vec2(d->qacc[0], d->qacc[1]);
    watcher_.watch(s_);
    r_.samples.push_back(s_);
    if (observer_) {
      r_.observer->max_position_error = std::max(r_.observer->max_position_error, (s_.p_wo - s_.p_wo_hat).norm());
    }
  }

  const LoopSample& last() const { return s_; }
  const LoopState& integrals() const { return integrals_.state(); }

 private:
  const Scenario& sc_;
  MujocoModel& P_;
  const PassivityController& controller_;
  const Camera camera_;
  std::optional<ContinuousObserver>& observer_;
  AssumptionMonitor& watcher_;
  SimulationResult& r_;
  LoopSample s_;
  mujoco_detail::StepIntegrals<LoopSample, LoopState> integrals_{LoopState{}, kSupplyIntegral};  // only the integrals are used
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
  r.samples.reserve(output_sample_count(o));
  TwoLinkContinuous loop(sc, P, controller, observer, watcher, r);
  const bool ok = mujoco_detail::run_continuous(loop, P, sc, watcher, info, r.steps, [&] { P.set_state(sc.q0, sc.dq0); });
  mujoco_detail::finish(r, info, loop.last(), !ok, loop.integrals());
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
