#pragma once
// The integration of a continuous loop over its segments, for any state type and system: Boost.Odeint's
// controlled dopri5 with dense output, or fixed-step RK4, with the output grid's samples handed to a
// recorder. The closed-form loop (sim/simulation.cpp), the planar chain's (chain/chain_simulation.cpp)
// and the three-dimensional loop (spatial/spatial_loop.cpp) share it.
//
// A System is called as sys(x, dxdt, t). A Recorder has done(), next_time(), record(x) (false stops
// the run) and fail(t, kind, detail); a Result has steps, final_state and final_time.
#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <utility>
#include <string>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "visforce/sim/events.hpp"
#include "visforce/sim/monitor.hpp"
#include "visforce/sim/simulation.hpp"

namespace visforce::integrate {

template <class State>
bool all_finite(const State& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

// The loop on one segment [a, b) between breakpoints: the last stages of a step that ends at b are
// evaluated at b⁻, so that they see this segment's target motion and disturbance, not the next one's.
template <class System>
struct Segment {
  const System& system;
  double last;  // the largest double below b

  template <class State>
  void operator()(const State& x, State& dxdt, double t) const noexcept {
    system(x, dxdt, std::min(t, last));
  }
};

// Tolerance for "this time is that time", relative to the time scale of the run.
inline double time_tolerance(const SimulationOptions& o) { return 1e-12 * std::max(1.0, o.duration); }

// Controlled dopri5 with dense output; each segment ends exactly at its breakpoint.
template <class State, class System, class Recorder, class Result>
void run_dopri5(const System& system, State x, const SimulationOptions& o, const std::vector<double>& ends,
                Recorder& rec, Result& r) {
  namespace odeint = boost::numeric::odeint;
  using Stepper = odeint::runge_kutta_dopri5<State>;
  auto dense = odeint::make_dense_output(o.atol, o.rtol, Stepper());
  const double eps = time_tolerance(o);
  double t = 0.0;
  State xs = x;
  for (const double b : ends) {
    const Segment<System> segment{system, std::nextafter(b, t)};
    dense.initialize(x, t, std::min(1e-4, b - t));
    while (t < b - eps) {
      if (dense.current_time() + dense.current_time_step() > b) {
        dense.initialize(dense.current_state(), dense.current_time(), b - dense.current_time());
      }
      const auto [t_old, t_new] = dense.do_step(std::cref(segment));
      ++r.steps;
      t = t_new;
      if (!all_finite(dense.current_state())) {
        rec.fail(t, EventKind::non_finite, "the state became non-finite");
        return;
      }
      while (!rec.done() && rec.next_time() <= std::min(t_new, b) + eps) {
        dense.calc_state(std::min(rec.next_time(), t_new), xs);
        if (!rec.record(xs)) return;
      }
      if (r.steps >= o.max_steps) {
        rec.fail(t, EventKind::integrator_failure, "more than " + std::to_string(o.max_steps) + " steps");
        return;
      }
      (void)t_old;
    }
    x = dense.current_state();
    t = b;
  }
  r.final_state = x;
  r.final_time = t;
}

// Fixed-step classical RK4; steps are shortened to land on every sample time and breakpoint.
template <class State, class System, class Recorder, class Result>
void run_rk4(const System& system, State x, const SimulationOptions& o, const std::vector<double>& ends,
             Recorder& rec, Result& r) {
  boost::numeric::odeint::runge_kutta4<State> stepper;
  const double h = o.step;
  double t = 0.0;
  for (const double b : ends) {
    const Segment<System> segment{system, std::nextafter(b, t)};
    while (t < b - time_tolerance(o)) {
      const double stop = rec.done() ? b : std::min(b, rec.next_time());
      double next = t + h;
      if (next >= stop - 1e-6 * h) next = stop;  // no sliver steps from rounding
      stepper.do_step(std::cref(segment), x, t, next - t);
      ++r.steps;
      t = next;
      if (!all_finite(x)) {
        rec.fail(t, EventKind::non_finite, "the state became non-finite");
        return;
      }
      if (!rec.done() && t >= rec.next_time() - time_tolerance(o)) {
        if (!rec.record(x)) return;
      }
      if (r.steps >= o.max_steps) {
        rec.fail(t, EventKind::integrator_failure, "more than " + std::to_string(o.max_steps) + " steps");
        return;
      }
    }
    t = b;
  }
  r.final_state = x;
  r.final_time = t;
}

// The Recorder of a run on the output grid t_k = k / output_rate: at each t_k it fills a sample
// from the state (fill(t, x, sample)), stops the run when the state or the sample (finite(sample))
// is not finite, lets the monitor watch it (watch(monitor, sample)) and keeps it in r.samples. Every
// loop's simulate() uses it: the closed-form arm's, the planar chain's and the spatial loop's.
template <class State, class Sample, class Result, class Fill, class Finite, class Watch>
class GridRecorder {
 public:
  GridRecorder(const SimulationOptions& o, Result& r, AssumptionMonitor monitor, Fill fill, Finite finite, Watch watch)
      : o_(o), r_(r), monitor_(std::move(monitor)), fill_(std::move(fill)), finite_(std::move(finite)),
        watch_(std::move(watch)), n_(output_sample_count(o)) {
    r_.samples.reserve(n_);
  }

  const State& last_recorded_state() const { return last_; }
  bool done() const { return k_ >= n_; }
  double next_time() const { return static_cast<double>(k_) / o_.output_rate; }

  // Records the sample at next_time() from the state there; false when it is not finite.
  bool record(const State& x) {
    const double t = next_time();
    if (!all_finite(x)) return fail(t, EventKind::non_finite, "the state became non-finite");
    Sample s;
    fill_(t, x, s);
    if (!finite_(s)) return fail(t, EventKind::non_finite, "a torque, error or storage value became non-finite");
    watch_(monitor_, s);
    r_.samples.push_back(std::move(s));
    last_ = x;
    ++k_;
    return true;
  }

  bool fail(double t, EventKind kind, std::string detail) {
    monitor_.fail(t, kind, std::move(detail));
    return false;
  }

 private:
  const SimulationOptions& o_;
  Result& r_;
  AssumptionMonitor monitor_;
  Fill fill_;
  Finite finite_;
  Watch watch_;
  std::size_t n_;
  std::size_t k_ = 0;
  State last_{};
};

template <class State, class Sample, class Result, class Fill, class Finite, class Watch>
GridRecorder<State, Sample, Result, Fill, Finite, Watch> grid_recorder(const SimulationOptions& o, Result& r,
                                                                        AssumptionMonitor monitor, Fill fill,
                                                                        Finite finite, Watch watch) {
  return {o, r, std::move(monitor), std::move(fill), std::move(finite), std::move(watch)};
}

// A whole run from x0: records x0, integrates over the segments ending at `ends` with the options'
// integrator, turns an exception into an event, and leaves a failed run's final state at its last
// recorded sample. A Result here also has samples (with .t) and status; the Recorder,
// last_recorded_state().
template <class State, class System, class Recorder, class Result>
void run(const System& system, const State& x0, const SimulationOptions& o, const std::vector<double>& ends,
         Recorder& rec, Result& r) {
  r.final_state = x0;
  if (rec.record(x0)) {
    try {
      if (o.integrator == Integrator::dopri5) {
        run_dopri5(system, x0, o, ends, rec, r);
      } else {
        run_rk4(system, x0, o, ends, rec, r);
      }
    } catch (const std::exception& e) {
      rec.fail(r.samples.empty() ? 0.0 : r.samples.back().t, EventKind::integrator_failure, e.what());
    }
  }
  if (r.status == RunStatus::failed && !r.samples.empty()) {
    r.final_time = r.samples.back().t;
    r.final_state = rec.last_recorded_state();
  }
}

}  // namespace visforce::integrate
