#include "visforce/sim/sampled_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include <boost/numeric/odeint.hpp>

#include "core/format.hpp"
#include "sim/integrate_held.hpp"
#include "sim/rendered_frames.hpp"
#include "visforce/sim/monitor.hpp"
#include "visforce/sim/scenario.hpp"
#include "visforce/sim/sampled_events.hpp"

namespace visforce {
namespace odeint = boost::numeric::odeint;
namespace {

bool state_finite(const LoopState& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

// The plant under a held torque on one interval [a, b): the last stages of a step that ends at b
// are evaluated at b⁻, as in the continuous loop's segments.
struct HeldSegment {
  const ClosedLoop& loop;
  double last;  // the largest double below b
  Vec2 tau;
  const TargetObserver* observer;  // the continuous estimated loop: the controller runs with it

  void operator()(const LoopState& x, LoopState& dxdt, double t) const noexcept {
    if (observer) {
      loop.derivative(x, dxdt, std::min(t, last), *observer);
    } else {
      loop.derivative(x, dxdt, std::min(t, last), tau);
    }
  }
};

// One sampled run: integrates between breakpoints, captures frames and ticks the controller at
// them, and records the samples. Everything is allocated in the constructor; a tick allocates
// nothing (events, which are rare, aside). Without `sensing` it is the continuous estimated loop:
// no ticks, the controller runs continuously, and the observer takes the exact image at
// t_j = j / observer.rate.
class SampledRun {
 public:
  SampledRun(const ClosedLoop& loop, const LoopState& x0, const SimulationOptions& o, const SensingOptions* sensing,
             FrameSource* source, SimulationResult& r)
      : loop_(loop),
        o_(o),
        r_(r),
        monitor_(o.singular_det, loop.plant().parameters().wall.rest_point[0], "the wall", r),
        // The continuous estimated loop watches the joint rates with the default divergence_rate.
        events_(sensing ? *sensing : SensingOptions{}, monitor_),
        ends_(segment_ends(loop.plant().parameters(), o.duration)),
        n_samples_(output_sample_count(o)),
        x_(x0) {
    r_.samples.reserve(n_samples_);
    const ControllerParameters& p = loop.controller().parameters();
    if (sensing) {
      sampled_.emplace(loop.controller(), *sensing, o.duration);
      if (source) rendered_.emplace(*source, r_.camera_frames, sampled_->frame_capacity(), CameraFrameRecord{});
    } else {
      observer_.emplace(p.observer, measurement_noise_of(p.observer, loop.controller().camera_scale(), 0.0, 0.0));
    }
    if (p.target_velocity == TargetVelocity::estimated) r_.observer.emplace();
  }

  void run() {
    if (!integrate::held_schedule(*this, ends_, o_.duration, t_)) return;
    r_.final_state = x_;
    r_.final_time = t_;
  }

  void finish() {
    if (r_.status == RunStatus::failed && !r_.samples.empty()) {
      r_.final_time = r_.samples.back().t;
      r_.final_state = last_recorded_;
    }
    if (sampled_) r_.sensing = sampled_->report();
    if (rendered_) rendered_->finish();
    SampledEventWatch::finish(r_);
    if (r_.observer && observer()) r_.observer->updates = observer()->updates();
  }

 // What integrate::held_schedule calls, and what they need.
  double sample_time(std::size_t k) const { return static_cast<double>(k) / o_.output_rate; }

  double next_tick_time() const {
    return sampled_ ? sampled_->tick_time(sampled_->next_tick()) : std::numeric_limits<double>::infinity();
  }
  double next_capture_time() const {
    return sampled_ ? sampled_->capture_time(sampled_->next_frame())
                    : static_cast<double>(frames_) / observer_->parameters().rate;
  }
  // The observer whose estimate the samples report: the sampled controller's or the continuous
  // loop's own; none without target_velocity: estimated.
  const TargetObserver* observer() const {
    if (!sampled_) return &*observer_;
    return sampled_->observer() ? &*sampled_->observer() : nullptr;
  }

  // The continuous estimated loop's frames due at t: the exact image at t_j, the encoders at t_j.
  void act_continuous(double t) {
    const double tol = kScheduleTolerance;
    if (next_capture_time() > t + tol) return;
    loop_.evaluate(t, x_, *observer_, now_);
    while (next_capture_time() <= t + tol) {
      observer_->update(next_capture_time(), loop_.controller().target_measurement(now_.q, now_.f));
      ++frames_;
    }
  }

  // ∫‖ṗ_wo − ṗ̂_wo‖² dt over [a, b], where the estimate is one prediction.
  void accumulate_velocity_error(double a, double b) {
    const TargetObserver* obs = observer();
    if (!r_.observer || !obs || !obs->initialised()) return;
    r_.observer->add_velocity_error(loop_.plant().parameters().target, *obs, a, b);
  }

  // Captures due at t (t_j <= t + tol), then the tick due at t, from the true state at t. False
  // when the run stops: a rendered frame 0 without the target.
  bool act(double t) {
    if (!sampled_) {
      act_continuous(t);
      return true;
    }
    const double tol = kScheduleTolerance;
    const bool capture = sampled_->capture_time(sampled_->next_frame()) <= t + tol;
    const bool tick = sampled_->tick_time(sampled_->next_tick()) <= t + tol;
    if (!capture && !tick) return true;
    loop_.evaluate(t, x_, tau_, now_);
    while (sampled_->capture_time(sampled_->next_frame()) <= t + tol) {
      if (!rendered_) {
        sampled_->capture(now_.f, now_.q);
        continue;
      }
      if (!capture_rendered()) return false;
    }
    if (!tick) return true;
    const TickResult& k = sampled_->tick(now_.q, now_.dq, now_.F);
    tau_ = k.tau;
    events_.watch(k);
    return true;
  }

  // Frame j from the FrameSource, posed from the true state in now_; recorded for camera.csv.
  bool capture_rendered() {
    const std::uint64_t j = sampled_->next_frame();
    const CameraFrameRecord& fr = rendered_->capture(j, sampled_->capture_time(j), now_.q, now_.theta, now_.p_wo, now_.f);
    sampled_->capture(fr.capture.f, now_.q, fr.capture.found);
    return events_.frame_found(fr);
  }

  // Records the output samples at or before t + tol that are due: the state at t with the torque
  // held from the tick at t.
  bool record_due(double t) {
    while (k_ < n_samples_ && sample_time(k_) <= t + kScheduleTolerance) {
      if (!record(sample_time(k_), x_)) return false;
    }
    return true;
  }

  bool integrate(double b) {
    const HeldSegment segment{loop_, std::nextafter(b, t_), tau_, sampled_ ? nullptr : &*observer_};
    return o_.integrator == Integrator::dopri5 ? integrate::held_dopri5(dense_, segment, x_, xs_, t_, b, h_, o_, *this)
                                               : integrate::held_rk4(rk4_, segment, x_, t_, b, o_, *this);
  }
  void interval_done(double a, double b) { accumulate_velocity_error(a, b); }

  bool fail(double t, EventKind kind, std::string detail) {
    monitor_.fail(t, kind, std::move(detail));
    return false;
  }

  // What the interval integrators (sim/integrate_held.hpp) call.
  bool has_sample() const { return k_ < n_samples_; }
  double sample_time() const { return sample_time(k_); }

  bool record(double t, const LoopState& x) {
    if (!state_finite(x)) return fail(t, EventKind::non_finite, "the state became non-finite");
    LoopSample s;
    if (!sampled_) {
      loop_.evaluate(t, x, *observer_, s);
    } else {
      loop_.evaluate(t, x, tau_, s);
      s.s_used = sampled_->last_tick().s_used;
      s.frame_age = sampled_->last_tick().frame_age;
    }
    if (const TargetObserver* obs = observer(); obs && obs->initialised()) {
      const TargetEstimate e = obs->predict(t);
      s.p_wo_hat = e.position;
      s.dp_wo_hat = e.velocity;
      r_.observer->max_position_error = std::max(r_.observer->max_position_error, (s.p_wo - e.position).norm());
    }
    if (!sample_finite(s)) return fail(t, EventKind::non_finite, "a torque, error or storage value became non-finite");
    monitor_.watch(s);
    r_.samples.push_back(s);
    last_recorded_ = x;
    ++k_;
    return true;
  }

  bool step_checks(double t, const LoopState& x) {
    ++r_.steps;
    if (!state_finite(x)) return fail(t, EventKind::non_finite, "the state became non-finite");
    if (!events_.rates_bounded(t, Vec2(x[kDq1], x[kDq2]))) return false;
    if (r_.steps >= o_.max_steps) {
      return fail(t, EventKind::integrator_failure, "more than " + std::to_string(o_.max_steps) + " steps");
    }
    return true;
  }

 private:
  const ClosedLoop& loop_;
  const SimulationOptions& o_;
  SimulationResult& r_;
  std::optional<SampledController> sampled_;  // none: the continuous estimated loop
  std::optional<TargetObserver> observer_;    // the continuous estimated loop's
  std::uint64_t frames_ = 0;                 // its frames so far
  std::optional<sim_detail::RenderedFrames<CameraFrameRecord>> rendered_;  // none: the model's image
  AssumptionMonitor monitor_;
  SampledEventWatch events_;
  std::vector<double> ends_;
  std::size_t n_samples_, k_ = 0;
  LoopState x_, last_recorded_{}, xs_{};
  double t_ = 0;
  double h_ = 1e-4;  // the first interval's first step, as the continuous loop's
  Vec2 tau_{0, 0};
  LoopSample now_;
  odeint::dense_output_runge_kutta<odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<LoopState>>> dense_ =
      odeint::make_dense_output(o_.atol, o_.rtol, odeint::runge_kutta_dopri5<LoopState>());
  odeint::runge_kutta4<LoopState> rk4_;
};

}  // namespace

namespace {

SimulationResult simulate_hybrid(const ClosedLoop& loop, const LoopState& x0, const SimulationOptions& o,
                                 const SensingOptions* sensing, FrameSource* source) {
  SimulationResult r;
  const std::uint64_t evaluations_before = loop.rhs_evaluations();
  r.final_state = x0;
  {
    SampledRun run(loop, x0, o, sensing, source, r);
    integrate::run_to_end(run, r);
  }
  r.rhs_evaluations = loop.rhs_evaluations() - evaluations_before;
  return r;
}

}  // namespace

void ObserverReport::add_velocity_error(const TargetMotion& target, const TargetObserver& observer, double a,
                                        double b) noexcept {
  // Nodes and weights on [−1, 1]: exact for polynomials up to degree 9.
  constexpr std::array<double, 5> nodes{-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                        0.9061798459386640};
  constexpr std::array<double, 5> weights{0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                          0.4786286704993665, 0.2369268850561891};
  if (!(b > a)) return;
  double sum = 0, sum_y = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const double t = 0.5 * (a + b) + 0.5 * (b - a) * nodes[i];
    const Vec2 e = target.velocity_at(t) - observer.predict(t).velocity;
    sum += weights[i] * e.squaredNorm();
    sum_y += weights[i] * e[1] * e[1];
  }
  velocity_error_energy += 0.5 * (b - a) * sum;
  velocity_error_energy_y += 0.5 * (b - a) * sum_y;
}

SimulationResult simulate_sampled(const ClosedLoop& loop, const LoopState& x0, const SimulationOptions& o,
                                  const SensingOptions& sensing, FrameSource* source) {
  check(o);
  check(sensing);
  return simulate_hybrid(loop, x0, o, &sensing, source);
}

SimulationResult simulate_observed(const ClosedLoop& loop, const LoopState& x0, const SimulationOptions& o) {
  check(o);
  if (loop.controller().parameters().target_velocity != TargetVelocity::estimated) {
    throw std::invalid_argument("simulate_observed: controller.target_velocity must be estimated");
  }
  return simulate_hybrid(loop, x0, o, nullptr, nullptr);
}

SimulationResult simulate(const Scenario& sc, const ClosedLoop& loop, FrameSource* source) {
  if (sc.sensing) return simulate_sampled(loop, initial_state(sc), sc.simulation, *sc.sensing, source);
  if (sc.controller.target_velocity == TargetVelocity::estimated) {
    return simulate_observed(loop, initial_state(sc), sc.simulation);
  }
  return simulate(loop, initial_state(sc), sc.simulation);
}

}  // namespace visforce
