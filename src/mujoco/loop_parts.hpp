#pragma once
// What the continuous and the sampled MuJoCo loops share: the measurement at MuJoCo's state, the
// actuation of a step, the step itself with MuJoCo's warnings, the integrals and the final result.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "visforce/core/camera.hpp"
#include "visforce/core/target_observer.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/monitor.hpp"

namespace visforce::mujoco_detail {

/// Every quantity of the loop at the state MuJoCo's last mj_forward saw, with the continuous
/// controller's torque for it. Mirrors ClosedLoop::evaluate, with the plant's quantities from MuJoCo.
void measure(const Scenario& sc, const MujocoModel& P, const Camera& camera, const PassivityController& controller,
             double t, LoopSample& o);

/// The estimated loop's torque at the sample `o` that measure() filled: update_estimated with the
/// observer's estimate predicted to o.t, which goes into o.p_wo_hat, o.dp_wo_hat; o.tau becomes
/// that torque. s, ξ, u (hence V, uᵀν, z) stay those of the true image, as in ClosedLoop.
void apply_estimate(const PassivityController& controller, const TargetObserver& observer, LoopSample& o) noexcept;

/// ∫uᵀν, ∫‖z‖², ∫‖w‖² over [prev.t, s.t] by the trapezoidal rule, into x[first], x[first + 1],
/// x[first + 2]: any sample with t, uv, z_norm and w_norm2 (LoopSample, ChainSample).
template <class State, class Sample>
void accumulate(State& x, std::size_t first, const Sample& prev, const Sample& s) noexcept {
  const double dt = s.t - prev.t;
  x[first] += 0.5 * dt * (prev.uv + s.uv);
  x[first + 1] += 0.5 * dt * (prev.z_norm * prev.z_norm + s.z_norm * s.z_norm);
  x[first + 2] += 0.5 * dt * (prev.w_norm2 + s.w_norm2);
}

/// The integrals of accumulate() over a run's step ends, in x[first..first + 2] of a state `x` (the
/// rest of x untouched): add() each step end's sample in turn.
template <class Sample, class State>
class StepIntegrals {
 public:
  StepIntegrals(State x, std::size_t first) : x_(std::move(x)), first_(first) {}
  void add(const Sample& s) {
    if (have_prev_) accumulate(x_, first_, prev_, s);
    prev_ = s;
    have_prev_ = true;
  }
  const State& state() const { return x_; }

 private:
  State x_;
  std::size_t first_;
  Sample prev_;
  bool have_prev_ = false;
};

/// A sampled controller's observer once it has its first frame (at the first tick); none before, or
/// without target_velocity: estimated.
inline const TargetObserver* initialised(const std::optional<TargetObserver>& o) {
  return o && o->initialised() ? &*o : nullptr;
}

/// The estimated loop's columns of a sample (LoopSample or ChainSample): the estimate predicted to its time.
template <class Sample>
void set_estimate(Sample& s, const TargetObserver& observer) {
  const TargetEstimate e = observer.predict(s.t);
  s.p_wo_hat = e.position;
  s.dp_wo_hat = e.velocity;
}

/// The controller's results in a sample: s, ξ, u_ξ, u_d and τ (a ControllerOutput into a LoopSample,
/// a ChainControllerOutput into a ChainSample).
template <class Sample, class Output>
void take_controller_output(Sample& o, const Output& co) {
  o.s = co.s;
  o.xi = co.xi;
  o.u_xi = co.u_xi;
  o.u_d = co.u_d;
  o.tau = co.tau;
}

/// The disturbance force at the end-effector site (on the tip's body) and the target marker at p_wo,
/// for the step to come: the inputs of every plant besides its torques.
void apply_disturbance_and_target(MujocoScene& P, const Vec2& disturbance, const Vec2& p_wo) noexcept;

/// The inputs of the step from s.t: motor torques `tau`, the disturbance s.d at the end-effector
/// point, the target marker at s.p_wo.
void actuate(MujocoModel& P, const LoopSample& s, const Vec2& tau) noexcept;

/// One mj_step of length `dt` and what it raised; counts the steps in `steps`. take() after the
/// step's sample is recorded.
class Stepper {
 public:
  Stepper(mjModel* m, mjData* d, AssumptionMonitor& watcher, MujocoWarningReport& info, std::uint64_t& steps)
      : m_(m), d_(d), watcher_(watcher), info_(info), steps_(steps) {}
  void step(double dt);
  /// MuJoCo's warnings of the last step as events at `t_end` (each kind once) and counts in info;
  /// false, with a mujoco_state_reset failure, when the step reset the state.
  bool take(double t_end);

 private:
  mjModel* m_;
  mjData* d_;
  AssumptionMonitor& watcher_;
  MujocoWarningReport& info_;
  std::uint64_t& steps_;
  std::array<int, mjNWARNING> seen_{};
  double time_before_ = 0;
};

/// The loop from MuJoCo's current state at t = 0, at each step end t:
/// - continuous (run_continuous): `loop.measure(t)` (the sample at MuJoCo's state and its torque;
///   false when not finite) and `loop.accumulate()`; then `loop.actuate()` and one mj_step of at most
///   h, shortened to land on the next output sample, segment end and `loop.limit_stop(stop)`;
/// - sampled (run_sampled): `loop.measure(t)`, `loop.act(t)` (the frames and the tick due at t; false
///   stops the run), `loop.fill()` (the held torque and the tick's columns), `loop.finite()` and
///   `loop.accumulate()`; then `loop.actuate()` and one mj_step to the next point of the grid i·h,
///   or to the next tick, output sample or segment end when nearer; after it `loop.rates_bounded(t)`
///   (false: the run diverged).
/// Either way `loop.before_step(t, next)` comes just before the step, and `loop.record()` records the
/// sample at t once the step has given its acceleration. Returns false when the run failed.
template <bool Sampled, class Loop>
bool continue_loop(Loop& loop, const SimulationOptions& o, const std::vector<double>& ends, double h,
                   const mjModel* m, mjData* d, Stepper& stepper, AssumptionMonitor& watcher,
                   const std::uint64_t& steps) {
  const double eps = 1e-12 * std::max(1.0, o.duration);
  const std::size_t n = output_sample_count(o);
  std::size_t k = 0;  // next output sample
  auto sample_time = [&](std::size_t i) { return static_cast<double>(i) / o.output_rate; };
  const char* const non_finite = "a state, torque, error or storage value became non-finite";
  double t = 0.0;
  for (const double b : ends) {
    while (true) {
      if constexpr (Sampled) {
        loop.measure(t);
        if (!loop.act(t)) return false;
        loop.fill();
        if (!loop.finite()) {
          watcher.fail(t, EventKind::non_finite, non_finite);
          return false;
        }
      } else if (!loop.measure(t)) {
        watcher.fail(t, EventKind::non_finite, non_finite);
        return false;
      }
      loop.accumulate();
      const bool on_sample = k < n && t >= sample_time(k) - eps;
      if (t >= b - eps) {
        // The end of this segment: its sample (if any) is recorded at the start of the next one,
        // where the target and the disturbance take their new values; at the end of the run, here.
        if (b == ends.back() && on_sample) {
          loop.record();
          ++k;
        }
        break;
      }

      loop.actuate();
      // The step, without slivers (1e-6 h): continuous, h or less to the next sample, breakpoint or
      // observer frame; sampled, to the next point of the grid i·h (ticks are multiples of h·P, on
      // it), or to the next tick, sample or breakpoint when nearer.
      const double to_sample = k < n ? sample_time(k + (on_sample ? 1 : 0)) : b;
      double stop = 0, next = 0;
      if constexpr (Sampled) {
        stop = std::min({b, to_sample, loop.next_tick_time()});
        next = h * (std::floor(t / h + 1e-6) + 1.0);
      } else {
        stop = loop.limit_stop(std::min(b, to_sample));
        next = t + h;
      }
      if (next >= stop - 1e-6 * h) next = stop;
      loop.before_step(t, next);
      stepper.step(next - t);
      if (on_sample) {
        loop.record();  // with the acceleration of this step, at t
        ++k;
      }
      if (!stepper.take(next)) return false;
      t = next;
      mj_forward(m, d);  // contact and kinematics at the new state, for its measurement
      if constexpr (Sampled) {
        if (!loop.rates_bounded(t)) return false;
      }
      if (steps >= o.max_steps) {
        watcher.fail(t, EventKind::integrator_failure, "more than " + std::to_string(o.max_steps) + " steps");
        return false;
      }
    }
  }
  return true;
}

/// The run from MuJoCo's reset data at t = 0, whatever the scenario: the model's compile warnings, the
/// initial state, then the loop's schedule (continue_loop) with MuJoCo time step `h` over the segments
/// ending at `ends`; the model's time step restored at the end.
template <bool Sampled, class Loop, class SetInitialState>
bool run_segments(Loop& loop, MujocoScene& P, const SimulationOptions& o, double h, const std::vector<double>& ends,
                  AssumptionMonitor& watcher, MujocoWarningReport& info, std::uint64_t& steps,
                  const SetInitialState& set_initial_state) {
  for (const std::string& w : P.warnings()) watcher.note(0.0, EventKind::mujoco_warning, w);
  mjModel* m = P.model();
  mjData* d = P.data();
  mj_resetData(m, d);
  set_initial_state();
  d->time = 0.0;
  mj_forward(m, d);
  Stepper stepper(m, d, watcher, info, steps);
  const bool ok = continue_loop<Sampled>(loop, o, ends, h, m, d, stepper, watcher, steps);
  m->opt.timestep = h;
  return ok;
}

// A planar scenario's run (run_segments) with its time step and segments.
template <bool Sampled, class Loop, class SetInitialState>
bool run_from_start(Loop& loop, MujocoScene& P, const Scenario& sc, AssumptionMonitor& watcher,
                    MujocoWarningReport& info, std::uint64_t& steps, const SetInitialState& set_initial_state) {
  return run_segments<Sampled>(loop, P, sc.simulation, sc.mujoco.timestep, segment_ends(sc.plant, sc.simulation.duration),
                               watcher, info, steps, set_initial_state);
}

/// The continuous loop's schedule (continue_loop), whatever the arm, from MuJoCo's reset data with
/// `set_initial_state()` (qpos, qvel) at t = 0: the model's compile warnings are noted first, MuJoCo's
/// warnings of every step counted in `info`, the steps in `steps`; the model's time step is restored
/// at the end. Returns false when the run failed (the event is noted).
template <class Loop, class SetInitialState>
bool run_continuous(Loop& loop, MujocoScene& P, const Scenario& sc, AssumptionMonitor& watcher, MujocoWarningReport& info,
                    std::uint64_t& steps, const SetInitialState& set_initial_state) {
  return run_from_start<false>(loop, P, sc, watcher, info, steps, set_initial_state);
}

/// The same with the sampled loop's schedule (continue_loop).
template <class Loop, class SetInitialState>
bool run_sampled(Loop& loop, MujocoScene& P, const Scenario& sc, AssumptionMonitor& watcher, MujocoWarningReport& info,
                 std::uint64_t& steps, const SetInitialState& set_initial_state) {
  return run_from_start<true>(loop, P, sc, watcher, info, steps, set_initial_state);
}

/// Sets the result's final time and state (q, q̇ from MuJoCo, the integrals) and info.final_sample:
/// the last recorded sample after a failure, else `last`.
void finish(SimulationResult& r, MujocoRunInfo& info, const LoopSample& last, bool failed, const LoopState& integrals);

/// The sampled loop of `sensing` on the MuJoCo plant (docs/mujoco-plant.md). Throws
/// std::invalid_argument for invalid sensing options or a time step that does not divide the
/// control period.
SimulationResult simulate_sampled(const Scenario& sc, MujocoModel& P, const PassivityController& controller,
                                  MujocoRunInfo& info, FrameSource* source);

}  // namespace visforce::mujoco_detail
