// The sampled loop of `sensing` on the MuJoCo plant: MuJoCo steps of the fixed time step, one tick
// of the SampledController every control period, its torque held in ctrl between ticks.
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

#include "mujoco/loop_parts.hpp"
#include "sim/rendered_frames.hpp"
#include "visforce/sim/sampled_controller.hpp"
#include "visforce/sim/sampled_events.hpp"

namespace visforce::mujoco_detail {
namespace {

// The run's sampled controller and the events its ticks raise.
class Ticker {
 public:
  Ticker(const PassivityController& controller, const SensingOptions& so, double duration, AssumptionMonitor& watcher,
         FrameSource* source, std::vector<CameraFrameRecord>& frames)
      : sampled_(controller, so, duration), events_(so, watcher) {
    if (source) rendered_.emplace(*source, frames, sampled_.frame_capacity(), CameraFrameRecord{});
  }

  const SampledController& sampled() const { return sampled_; }
  double next_tick_time() const { return sampled_.tick_time(sampled_.next_tick()); }
  const Vec2& tau() const { return tau_; }

  // At a step end t: the frames due (t_j <= t + 1e-9, so each at the first step at or after its
  // t_j) from MuJoCo's state in `now`, then the tick due at t. The estimated loop's frames carry
  // the encoders at capture too, for the observer's measurement; the others keep θ of MuJoCo's
  // site, so that their outputs stay as they were. A rendered frame is posed from MuJoCo's state
  // at the step end. False when the run stops: a rendered frame 0 without the target.
  bool act(double t, const LoopSample& now) {
    const double tol = kScheduleTolerance;
    while (sampled_.capture_time(sampled_.next_frame()) <= t + tol) {
      const std::uint64_t j = sampled_.next_frame();
      if (rendered_) {
        const CameraFrameRecord& fr = rendered_->capture(j, sampled_.capture_time(j), now.q, now.theta, now.p_wo, now.f);
        sampled_.capture(fr.capture.f, now.q, fr.capture.found);
        if (!events_.frame_found(fr)) return false;
      } else if (sampled_.observer()) {
        sampled_.capture(now.f, now.q);
      } else {
        sampled_.capture(now.f, now.theta);
      }
      if (sampled_.next_frame() == j) break;  // the controller's reserve is full: no frame is due
    }
    if (sampled_.tick_time(sampled_.next_tick()) > t + tol) return true;
    const TickResult& k = sampled_.tick(now.q, now.dq, now.F);
    tau_ = k.tau;
    events_.watch(k);
    return true;
  }

  bool rates_bounded(double t, const Vec2& dq) { return events_.rates_bounded(t, dq); }
  // The rendered frames' list down to those captured.
  void finish() {
    if (rendered_) rendered_->finish();
  }

  // The sample's sampled columns: the held torque and the last tick's s and frame age; the
  // estimated loop's estimate predicted to the sample's time.
  void fill(LoopSample& s) const {
    s.tau = tau_;
    s.s_used = sampled_.last_tick().s_used;
    s.frame_age = sampled_.last_tick().frame_age;
    if (const TargetObserver* o = observer()) set_estimate(s, *o);
  }

  const TargetObserver* observer() const { return initialised(sampled_.observer()); }

 private:
  SampledController sampled_;
  SampledEventWatch events_;
  std::optional<sim_detail::RenderedFrames<CameraFrameRecord>> rendered_;  // none: the model's image
  Vec2 tau_{0, 0};
};

// The two-link arm's hooks of run_sampled() (continue_loop): measure() at MuJoCo's state, the
// ticker's frames and tick, the samples and their integrals.
class TwoLinkSampled {
 public:
  TwoLinkSampled(const Scenario& sc, MujocoModel& P, const PassivityController& controller, Ticker& ticker,
                 AssumptionMonitor& watcher, SimulationResult& r)
      : sc_(sc), P_(P), camera_(sc.plant.camera), controller_(controller), ticker_(ticker), watcher_(watcher), r_(r) {}

  void measure(double t) { mujoco_detail::measure(sc_, P_, camera_, controller_, t, s_); }
  bool act(double t) { return ticker_.act(t, s_); }
  void fill() { ticker_.fill(s_); }
  bool finite() const { return sample_finite(s_); }
  void accumulate() {
    if (have_prev_) mujoco_detail::accumulate(integrals_, kSupplyIntegral, prev_, s_);
    prev_ = s_;
    have_prev_ = true;
  }
  void actuate() { mujoco_detail::actuate(P_, s_, ticker_.tau()); }
  double next_tick_time() const { return ticker_.next_tick_time(); }
  // The estimate over the step is one prediction: the observer changes at ticks only.
  void before_step(double t, double next) {
    if (r_.observer && ticker_.observer()) r_.observer->add_velocity_error(sc_.plant.target, *ticker_.observer(), t, next);
  }
  void record() {
    const mjData* d = P_.data();
    s_.ddq = Vec2(d->qacc[0], d->qacc[1]);  // the acceleration of the step from t
    watcher_.watch(s_);
    r_.samples.push_back(s_);
    if (r_.observer && ticker_.observer()) {
      r_.observer->max_position_error = std::max(r_.observer->max_position_error, (s_.p_wo - s_.p_wo_hat).norm());
    }
  }
  bool rates_bounded(double t) {
    const mjData* d = P_.data();
    return ticker_.rates_bounded(t, Vec2(d->qvel[0], d->qvel[1]));
  }

  const LoopSample& last() const { return s_; }
  const LoopState& integrals() const { return integrals_; }

 private:
  const Scenario& sc_;
  MujocoModel& P_;
  const Camera camera_;
  const PassivityController& controller_;
  Ticker& ticker_;
  AssumptionMonitor& watcher_;
  SimulationResult& r_;
  LoopSample s_, prev_;
  LoopState integrals_{};
  bool have_prev_ = false;
};

}  // namespace

SimulationResult simulate_sampled(const Scenario& sc, MujocoModel& P, const PassivityController& controller,
                                  MujocoRunInfo& info, FrameSource* source) {
  const SensingOptions& so = *sc.sensing;
  check(so);
  const double h = sc.mujoco.timestep;
  // The scenario reader refuses such a step; a Scenario built in code meets the same rule here.
  if (const std::string problem = mujoco_timestep_problem(so, h); !problem.empty()) throw std::invalid_argument(problem);
  SimulationResult r;
  const SimulationOptions& o = sc.simulation;
  AssumptionMonitor watcher(o.singular_det, P.wall_surface(), "MuJoCo's unilateral contact", r);
  Ticker ticker(controller, so, o.duration, watcher, source, r.camera_frames);
  r.samples.reserve(output_sample_count(o));
  if (ticker.sampled().observer()) r.observer.emplace();
  TwoLinkSampled loop(sc, P, controller, ticker, watcher, r);
  const bool failed = !run_sampled(loop, P, sc, watcher, info, r.steps, [&] { P.set_state(sc.q0, sc.dq0); });
  finish(r, info, loop.last(), failed, loop.integrals());
  r.sensing = ticker.sampled().report();
  ticker.finish();
  SampledEventWatch::finish(r);
  if (r.observer) r.observer->updates = ticker.sampled().observer()->updates();
  return r;
}

}  // namespace visforce::mujoco_detail
