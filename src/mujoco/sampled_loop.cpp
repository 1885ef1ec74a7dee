// The sampled loop of `sensing` on the MuJoCo plant: MuJoCo steps of the fixed time step, one tick
// of the SampledController every control period, its torque held in ctrl between ticks.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

#include "mujoco/loop_parts.hpp"
#include "visforce/sim/sampled_controller.hpp"
#include "visforce/sim/sampled_events.hpp"

namespace visforce::mujoco_detail {
namespace {

// The run's sampled controller and the events its ticks raise.
class Ticker {
 public:
  Ticker(const PassivityController& controller, const SensingOptions& so, double duration, AssumptionMonitor& watcher,
         FrameSource* source, std::vector<CameraFrameRecord>& frames)
      : sampled_(controller, so, duration), events_(so, watcher), source_(source), frames_(frames) {
    if (source_) frames_.reserve(sampled_.frame_capacity());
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
      if (source_) {
        CameraFrameRecord fr;
        fr.j = j;
        fr.t = sampled_.capture_time(j);
        fr.q = now.q;
        fr.p_wo = now.p_wo;
        fr.f_model = now.f;
        fr.capture = source_->capture(fr.j, fr.t, fr.q, fr.p_wo, fr.f_model);
        sampled_.capture(fr.capture.f, now.q, fr.capture.found);
        if (frames_.size() < frames_.capacity()) frames_.push_back(fr);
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

  // The sample's sampled columns: the held torque and the last tick's s and frame age; the
  // estimated loop's estimate predicted to the sample's time.
  void fill(LoopSample& s) const {
    s.tau = tau_;
    s.s_used = sampled_.last_tick().s_used;
    s.frame_age = sampled_.last_tick().frame_age;
    if (const TargetObserver* o = observer()) {
      const TargetEstimate e = o->predict(s.t);
      s.p_wo_hat = e.position;
      s.dp_wo_hat = e.velocity;
    }
  }

  // The observer once it has its first frame (at the first tick); none without target_velocity:
  // estimated.
  const TargetObserver* observer() const {
    const auto& o = sampled_.observer();
    return o && o->initialised() ? &*o : nullptr;
  }

 private:
  SampledController sampled_;
  SampledEventWatch events_;
  FrameSource* source_;
  std::vector<CameraFrameRecord>& frames_;
  Vec2 tau_{0, 0};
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
  const Camera camera(sc.plant.camera);
  Ticker ticker(controller, so, o.duration, watcher, source, r.camera_frames);
  mjModel* m = P.model();
  mjData* d = P.data();
  const std::size_t n = output_sample_count(o);
  r.samples.reserve(n);
  for (const std::string& w : P.warnings()) watcher.note(0.0, EventKind::mujoco_warning, w);

  mj_resetData(m, d);
  P.set_state(sc.q0, sc.dq0);
  d->time = 0.0;
  mj_forward(m, d);

  const double eps = 1e-12 * std::max(1.0, o.duration);
  const std::vector<double> ends = segment_ends(sc.plant, o.duration);
  std::size_t k = 0;  // next output sample
  auto sample_time = [&](std::size_t i) { return static_cast<double>(i) / o.output_rate; };
  double t = 0.0;
  LoopSample s, prev;
  LoopState integrals{};
  bool have_prev = false, failed = false;
  Stepper stepper(P.model(), P.data(), watcher, info, r.steps);
  if (ticker.sampled().observer()) r.observer.emplace();
  const auto record = [&](const LoopSample& sample) {
    watcher.watch(sample);
    r.samples.push_back(sample);
    if (r.observer && ticker.observer()) {
      r.observer->max_position_error =
          std::max(r.observer->max_position_error, (sample.p_wo - sample.p_wo_hat).norm());
    }
  };

  for (const double b : ends) {
    while (!failed) {
      measure(sc, P, camera, controller, t, s);
      if (!ticker.act(t, s)) {
        failed = true;
        break;
      }
      ticker.fill(s);
      if (!sample_finite(s)) {
        watcher.fail(t, EventKind::non_finite, "a state, torque, error or storage value became non-finite");
        failed = true;
        break;
      }
      if (have_prev) accumulate(integrals, kSupplyIntegral, prev, s);
      prev = s;
      have_prev = true;
      const bool on_sample = k < n && t >= sample_time(k) - eps;
      if (t >= b - eps) {
        // As in the continuous loop: a segment's last sample is recorded at the next one's start.
        if (b == ends.back() && on_sample) {
          s.ddq = Vec2(d->qacc[0], d->qacc[1]);
          record(s);
          ++k;
        }
        break;
      }

      actuate(P, s, ticker.tau());
      // The step: to the next point of the grid i·h, or to the next tick, output sample or
      // breakpoint when nearer, without slivers (1e-6 h). Ticks are multiples of h·P, on the grid.
      const double stop = std::min({b, k < n ? sample_time(k + (on_sample ? 1 : 0)) : b, ticker.next_tick_time()});
      double next = h * (std::floor(t / h + 1e-6) + 1.0);
      if (next >= stop - 1e-6 * h) next = stop;
      // The estimate over the step is one prediction: the observer changes at ticks only.
      if (r.observer && ticker.observer()) {
        r.observer->add_velocity_error(sc.plant.target, *ticker.observer(), t, next);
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
      mj_forward(m, d);
      if (!ticker.rates_bounded(t, Vec2(d->qvel[0], d->qvel[1]))) {
        failed = true;
        break;
      }
      if (r.steps >= o.max_steps) {
        watcher.fail(t, EventKind::integrator_failure, "more than " + std::to_string(o.max_steps) + " steps");
        failed = true;
        break;
      }
    }
    if (failed) break;
  }
  m->opt.timestep = h;
  finish(r, info, s, failed, integrals);
  r.sensing = ticker.sampled().report();
  SampledEventWatch::finish(r);
  if (r.observer) r.observer->updates = ticker.sampled().observer()->updates();
  return r;
}

}  // namespace visforce::mujoco_detail
