#include "visforce/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include <boost/numeric/odeint.hpp>

#include "visforce/sim/monitor.hpp"

namespace visforce {
namespace odeint = boost::numeric::odeint;
namespace {

bool all_finite(const LoopState& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

// Records the samples, watches the assumptions of the analysis, and owns the result.
class Recorder {
 public:
  Recorder(const ClosedLoop& loop, const SimulationOptions& o, SimulationResult& r)
      : loop_(loop), o_(o), r_(r), monitor_(o.singular_det, loop.plant().parameters().wall.rest_point[0], "the wall", r),
        n_(output_sample_count(o)) {
    r_.samples.reserve(n_);
  }

  const LoopState& last_recorded_state() const { return last_; }
  bool done() const { return k_ >= n_; }
  double next_time() const { return static_cast<double>(k_) / o_.output_rate; }

  // Records the sample at next_time() from the state there; false when it is not finite.
  bool record(const LoopState& x) {
    const double t = next_time();
    if (!all_finite(x)) return fail(t, EventKind::non_finite, "the state became non-finite");
    LoopSample s;
    loop_.evaluate(t, x, s);
    if (!sample_finite(s)) return fail(t, EventKind::non_finite, "a torque, error or storage value became non-finite");
    monitor_.watch(s);
    r_.samples.push_back(s);
    last_ = x;
    ++k_;
    return true;
  }

  bool fail(double t, EventKind kind, std::string detail) {
    monitor_.fail(t, kind, std::move(detail));
    return false;
  }

 private:
  const ClosedLoop& loop_;
  const SimulationOptions& o_;
  SimulationResult& r_;
  AssumptionMonitor monitor_;
  std::size_t n_;
  std::size_t k_ = 0;
  LoopState last_{};
};

// The loop on one segment [a, b) between breakpoints: the last stages of a step that ends at b are
// evaluated at b⁻, so that they see this segment's target motion and disturbance, not the next one's.
struct Segment {
  const ClosedLoop& loop;
  double last;  // the largest double below b

  void operator()(const LoopState& x, LoopState& dxdt, double t) const noexcept { loop(x, dxdt, std::min(t, last)); }
};

// Tolerance for "this time is that time", relative to the time scale of the run.
double time_tolerance(const SimulationOptions& o) { return 1e-12 * std::max(1.0, o.duration); }

// Controlled dopri5 with dense output; each segment ends exactly at its breakpoint.
void run_dopri5(const ClosedLoop& loop, LoopState x, const SimulationOptions& o, const std::vector<double>& ends,
                Recorder& rec, SimulationResult& r) {
  using Stepper = odeint::runge_kutta_dopri5<LoopState>;
  auto dense = odeint::make_dense_output(o.atol, o.rtol, Stepper());
  const double eps = time_tolerance(o);
  double t = 0.0;
  LoopState xs;
  for (const double b : ends) {
    const Segment segment{loop, std::nextafter(b, t)};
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
void run_rk4(const ClosedLoop& loop, LoopState x, const SimulationOptions& o, const std::vector<double>& ends,
             Recorder& rec, SimulationResult& r) {
  odeint::runge_kutta4<LoopState> stepper;
  const double h = o.step;
  double t = 0.0;
  for (const double b : ends) {
    const Segment segment{loop, std::nextafter(b, t)};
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

}  // namespace

std::size_t output_sample_count(const SimulationOptions& o) {
  check(o);
  // 1e-9 absorbs the rounding of duration · rate when it is meant to be a whole number.
  return static_cast<std::size_t>(std::floor(o.duration * o.output_rate + 1e-9)) + 1;
}

SimulationResult simulate(const ClosedLoop& loop, const LoopState& x0, const SimulationOptions& o) {
  check(o);
  SimulationResult r;
  Recorder rec(loop, o, r);
  const std::uint64_t evaluations_before = loop.rhs_evaluations();
  r.final_state = x0;
  if (rec.record(x0)) {
    const std::vector<double> ends = segment_ends(loop.plant().parameters(), o.duration);
    try {
      if (o.integrator == Integrator::dopri5) {
        run_dopri5(loop, x0, o, ends, rec, r);
      } else {
        run_rk4(loop, x0, o, ends, rec, r);
      }
    } catch (const std::exception& e) {
      rec.fail(r.samples.empty() ? 0.0 : r.samples.back().t, EventKind::integrator_failure, e.what());
    }
  }
  if (r.status == RunStatus::failed && !r.samples.empty()) {
    r.final_time = r.samples.back().t;
    r.final_state = rec.last_recorded_state();
  }
  r.rhs_evaluations = loop.rhs_evaluations() - evaluations_before;
  return r;
}

}  // namespace visforce
