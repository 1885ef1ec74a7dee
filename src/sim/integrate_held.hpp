#pragma once
// One interval [t, b) of a sampled loop, between two of its breakpoints (ticks, captures, ends of
// the target's segments), under the torque held over it: dopri5 with dense output, or RK4 in equal
// steps. The two-link arm's sampled run (sim/sampled_simulation.cpp) and the planar chain's
// (chain/chain_sampled_simulation.cpp) share it.
//
// A Run has has_sample() and sample_time() (the next output sample's), record(t, x) and
// step_checks(t, x), each false when the run stops.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sim/integrate.hpp"
#include "visforce/sim/events.hpp"
#include "visforce/sim/sensing.hpp"
#include "visforce/sim/simulation.hpp"

namespace visforce::integrate {

// dopri5 with dense output from t to b: steps end exactly at b, and the samples strictly inside
// come from the dense output. `h` is the step the last interval ended with, and this one's on return;
// `xs` a scratch state.
template <class State, class Dense, class Segment, class Run>
bool held_dopri5(Dense& dense, const Segment& segment, State& x, State& xs, double t, double b, double& h,
                 const SimulationOptions& o, Run& run) {
  const double tol = kScheduleTolerance;
  // 1e-12 of the run's time scale: the rounding of t + (b − t), as in the continuous loop.
  const double eps = 1e-12 * std::max(1.0, o.duration);
  dense.initialize(x, t, std::min(h, b - t));
  while (dense.current_time() < b - eps) {
    if (dense.current_time() + dense.current_time_step() > b - eps) {
      dense.initialize(dense.current_state(), dense.current_time(), b - dense.current_time());
    }
    const double t_new = dense.do_step(std::cref(segment)).second;
    if (!run.step_checks(t_new, dense.current_state())) return false;
    h = dense.current_time_step();
    while (run.has_sample() && run.sample_time() < b - tol && run.sample_time() <= t_new) {
      const double ts = run.sample_time();
      dense.calc_state(ts, xs);
      if (!run.record(ts, xs)) return false;
    }
  }
  x = dense.current_state();
  return true;
}

// Classical RK4 from t to b in equal steps no longer than simulation.step that divide each interval
// between output samples.
template <class State, class Stepper, class Segment, class Run>
bool held_rk4(Stepper& stepper, const Segment& segment, State& x, double t, double b, const SimulationOptions& o,
              Run& run) {
  const double tol = kScheduleTolerance;
  double a = t;
  while (a < b) {
    const bool sample_inside = run.has_sample() && run.sample_time() < b - tol;
    const double c = sample_inside ? run.sample_time() : b;
    // 1e-9: an interval meant to be a whole number of steps is not given one more.
    const auto n = static_cast<std::uint64_t>(std::max(1.0, std::ceil((c - a) / o.step - 1e-9)));
    const double dt = (c - a) / static_cast<double>(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      const double ti = i + 1 == n ? c : a + static_cast<double>(i + 1) * dt;
      stepper.do_step(std::cref(segment), x, a + static_cast<double>(i) * dt, dt);
      if (!run.step_checks(ti, x)) return false;
    }
    if (sample_inside && !run.record(c, x)) return false;
    a = c;
  }
  return true;
}

// A sampled run's schedule from t = 0, whatever the arm: run.act(0) (frame 0 and tick 0) and the
// samples due at 0 (run.record_due), then interval after interval up to `duration`, each ending at
// the next of `ends` (the target's and the disturbance's breakpoints), run.next_tick_time() and
// run.next_capture_time(): run.integrate(b) takes the state from `t` to b under the held torque,
// run.interval_done(t, b) follows it, then act(b) and the samples due at b. Each call returns false
// when the run stops; so does this, and true when the run reached the duration (t is then it).
template <class Run>
bool held_schedule(Run& run, const std::vector<double>& ends, double duration, double& t) {
  if (!run.act(0.0)) return false;
  if (!run.record_due(0.0)) return false;
  const double tol = kScheduleTolerance;
  std::size_t end = 0;
  while (t < duration) {
    while (end + 1 < ends.size() && ends[end] <= t + tol) ++end;
    double b = std::min({ends[end], run.next_tick_time(), run.next_capture_time()});
    if (b > duration - tol) b = duration;
    if (!run.integrate(b)) return false;
    run.interval_done(t, b);
    t = b;
    if (!run.act(b)) return false;
    if (!run.record_due(b)) return false;
  }
  return true;
}

// What a sampled run checks after each step of its interval integrator: the step counted in
// `steps`, the state finite, the joint rates (q̇ the n entries after q in x) within the divergence
// bound of `events` (SampledEventWatch), at most max_steps steps; `fail(t, kind, detail)` records
// the failure. False when the run stops.
template <class State, class Events, class Fail>
bool held_step_checks(double t, const State& x, int n, std::uint64_t& steps, std::uint64_t max_steps, Events& events,
                      Fail fail) {
  ++steps;
  if (!all_finite(x)) return fail(t, EventKind::non_finite, "the state became non-finite");
  if (!events.rates_bounded(t, Eigen::Map<const Eigen::VectorXd>(x.data() + n, n))) return false;
  if (steps >= max_steps) return fail(t, EventKind::integrator_failure, "more than " + std::to_string(max_steps) + " steps");
  return true;
}

// A whole sampled run: run.run(), an exception turned into a failed run's integrator_failure event
// at its last sample, then run.finish().
template <class Run, class Result>
void run_to_end(Run& run, Result& r) {
  try {
    run.run();
  } catch (const std::exception& e) {
    r.events.push_back({r.samples.empty() ? 0.0 : r.samples.back().t, EventKind::integrator_failure, e.what()});
    r.status = RunStatus::failed;
  }
  run.finish();
}

}  // namespace visforce::integrate
