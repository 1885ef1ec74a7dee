#include "visforce/chain/chain_sampled_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include <boost/numeric/odeint.hpp>

#include "sim/integrate.hpp"
#include "sim/integrate_held.hpp"
#include "sim/rendered_frames.hpp"
#include "visforce/chain/chain_sampled_controller.hpp"
#include "visforce/sim/monitor.hpp"
#include "visforce/sim/sampled_events.hpp"

namespace visforce {
namespace odeint = boost::numeric::odeint;
namespace {

// The plant under a held torque on one interval [a, b): the last stages of a step that ends at b
// are evaluated at b⁻.
struct ChainHeldSegment {
  const ChainClosedLoop& loop;
  ChainLoopWorkspace& w;
  double last;  // the largest double below b
  const Eigen::VectorXd& tau;
  const TargetObserver* observer;  // the continuous estimated loop: the controller runs with it

  void operator()(const ChainState& x, ChainState& dxdt, double t) const noexcept {
    if (observer) {
      loop.rhs(x, dxdt, std::min(t, last), *observer, w);
    } else {
      loop.rhs(x, dxdt, std::min(t, last), tau, w);
    }
  }
};

// One sampled run: integrates between breakpoints, captures frames and ticks the controller at
// them, and records the samples, as the two-link arm's SampledRun (sim/sampled_simulation.cpp).
class ChainSampledRun {
 public:
  // Without `sensing` it is the continuous estimated loop: no ticks, the controller runs
  // continuously, and the observer takes the exact image at t_j = j / observer.rate.
  ChainSampledRun(const ChainClosedLoop& loop, const ChainState& x0, const SimulationOptions& o,
                  const SensingOptions* sensing, const Eigen::VectorXd& limit, FrameSource* source,
                  ChainSimulationResult& r)
      : loop_(loop),
        o_(o),
        r_(r),
        w_(loop.make_workspace()),
        monitor_(o.singular_det, loop.plant().wall.rest_point[0], "the wall", r.events, r.status),
        // The continuous estimated loop watches the joint rates with the default divergence_rate.
        events_(sensing ? *sensing : SensingOptions{}, limit, monitor_),
        n_samples_(output_sample_count(o)),
        x_(x0),
        xs_(x0),
        tau_(Eigen::VectorXd::Zero(loop.dof())),
        scratch_(loop.controller().arm().make_data()) {
    PlantParameters breaks;  // segment_ends() reads the target motion and the disturbance alone
    breaks.target = loop.plant().target;
    breaks.disturbance = loop.plant().disturbance;
    ends_ = segment_ends(breaks, o.duration);
    r_.samples.reserve(n_samples_);
    const ChainControllerParameters& p = loop.controller().parameters();
    if (sensing) {
      sampled_.emplace(loop.controller(), *sensing, limit, o.duration);
      if (source) {
        ChainCameraFrameRecord blank;
        blank.q = Eigen::VectorXd::Zero(loop.dof());
        rendered_.emplace(*source, r_.camera_frames, sampled_->sensors().frame_capacity(), blank);
      }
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
    if (sampled_) r_.sensing = sampled_->sensors().report();
    if (rendered_) rendered_->finish();
    SampledEventWatch::finish(r_.events, r_.sensing);
    if (r_.observer && observer()) r_.observer->updates = observer()->updates();
  }

  // What the interval integrators (sim/integrate_held.hpp) call.
  bool has_sample() const { return k_ < n_samples_; }
  double sample_time() const { return static_cast<double>(k_) / o_.output_rate; }

  bool record(double t, const ChainState& x) {
    if (!integrate::all_finite(x)) return fail(t, EventKind::non_finite, "the state became non-finite");
    ChainSample s;
    if (!sampled_) {
      loop_.evaluate(t, x, *observer_, w_, s);
    } else {
      loop_.evaluate(t, x, tau_, w_, s);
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
    monitor_.watch(t, s.manipulability, "sqrt det(J_y J_y^T)", s.in_contact, s.p_tool[0], s.in_image, s.f);
    r_.samples.push_back(std::move(s));
    last_recorded_ = x;
    ++k_;
    return true;
  }

  bool step_checks(double t, const ChainState& x) {
    return integrate::held_step_checks(t, x, loop_.dof(), r_.steps, o_.max_steps, events_,
                                       [this](double at, EventKind kind, std::string detail) { return fail(at, kind, std::move(detail)); });
  }

  // What integrate::held_schedule calls.
  bool integrate(double b) {
    const ChainHeldSegment segment{loop_, w_, std::nextafter(b, t_), tau_, sampled_ ? nullptr : &*observer_};
    return o_.integrator == Integrator::dopri5 ? integrate::held_dopri5(dense_, segment, x_, xs_, t_, b, h_, o_, *this)
                                               : integrate::held_rk4(rk4_, segment, x_, t_, b, o_, *this);
  }
  void interval_done(double a, double b) { accumulate_velocity_error(a, b); }
  double next_tick_time() const {
    return sampled_ ? sampled_->sensors().tick_time(sampled_->sensors().next_tick())
                    : std::numeric_limits<double>::infinity();
  }
  double next_capture_time() const {
    return sampled_ ? sampled_->sensors().capture_time(sampled_->sensors().next_frame())
                    : static_cast<double>(frames_) / observer_->parameters().rate;
  }

  // The observer whose estimate the samples report: the sampled controller's or the continuous
  // loop's own; none without target_velocity: estimated.
  const TargetObserver* observer() const {
    if (!sampled_) return &*observer_;
    return sampled_->observer() ? &*sampled_->observer() : nullptr;
  }

  // ∫‖ṗ_wo − ṗ̂_wo‖² dt over [a, b], where the estimate is one prediction.
  void accumulate_velocity_error(double a, double b) {
    const TargetObserver* obs = observer();
    if (!r_.observer || !obs || !obs->initialised()) return;
    r_.observer->add_velocity_error(loop_.plant().target, *obs, a, b);
  }

  // The continuous estimated loop's frames due at t: the exact image at t_j, the encoders at t_j.
  void act_continuous(double t) {
    const double tol = kScheduleTolerance;
    if (next_capture_time() > t + tol) return;
    loop_.measure(t, x_, w_);
    while (next_capture_time() <= t + tol) {
      observer_->update(next_capture_time(), loop_.controller().target_measurement(w_.q, w_.f, scratch_));
      ++frames_;
    }
  }

  // Captures due at t (t_j <= t + tol), then the tick due at t, from the true state at t. False
  // when the run stops: a rendered frame 0 without the target.
  bool act(double t) {
    if (!sampled_) {
      act_continuous(t);
      return true;
    }
    const double tol = kScheduleTolerance;
    const bool capture = next_capture_time() <= t + tol;
    const bool tick = next_tick_time() <= t + tol;
    if (!capture && !tick) return true;
    loop_.measure(t, x_, w_);
    const double theta = std::atan2(w_.plant.sin_theta, w_.plant.cos_theta);
    while (next_capture_time() <= t + tol) {
      if (!rendered_) {
        sampled_->capture(w_.f, theta, w_.q);
        continue;
      }
      // Frame j from the FrameSource, posed from the true state at t; recorded for camera.csv.
      const std::uint64_t j = sampled_->sensors().next_frame();
      const ChainCameraFrameRecord& fr = rendered_->capture(j, next_capture_time(), w_.q, theta, w_.p_wo, w_.f);
      sampled_->capture(fr.capture.f, theta, w_.q, fr.capture.found);
      if (!events_.frame_found(fr)) return false;
    }
    if (!tick) return true;
    const ChainTickResult& k = sampled_->tick(w_.q, w_.dq, w_.F);
    tau_ = k.tau;
    events_.watch(k, k.controller.tau);
    return true;
  }

  bool record_due(double t) {
    while (has_sample() && sample_time() <= t + kScheduleTolerance) {
      if (!record(sample_time(), x_)) return false;
    }
    return true;
  }

 private:
  bool fail(double t, EventKind kind, std::string detail) {
    monitor_.fail(t, kind, std::move(detail));
    return false;
  }

  const ChainClosedLoop& loop_;
  const SimulationOptions& o_;
  ChainSimulationResult& r_;
  ChainLoopWorkspace w_;
  std::optional<ChainSampledController> sampled_;  // none: the continuous estimated loop
  std::optional<TargetObserver> observer_;         // the continuous estimated loop's
  std::uint64_t frames_ = 0;                       // its frames so far
  std::optional<sim_detail::RenderedFrames<ChainCameraFrameRecord>> rendered_;  // none: the model's image
  AssumptionMonitor monitor_;
  SampledEventWatch events_;
  std::vector<double> ends_;
  std::size_t n_samples_, k_ = 0;
  ChainState x_, xs_, last_recorded_;
  double t_ = 0;
  double h_ = 1e-4;  // the first interval's first step, as the continuous loop's
  Eigen::VectorXd tau_;
  PlanarChainData scratch_;  // the controller's model at a frame of the continuous estimated loop
  odeint::dense_output_runge_kutta<odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<ChainState>>> dense_ =
      odeint::make_dense_output(o_.atol, o_.rtol, odeint::runge_kutta_dopri5<ChainState>());
  odeint::runge_kutta4<ChainState> rk4_;
};

}  // namespace

namespace {

ChainSimulationResult simulate_hybrid(const ChainClosedLoop& loop, const ChainState& x0, const SimulationOptions& o,
                                      const SensingOptions* sensing, const Eigen::VectorXd& torque_limit,
                                      FrameSource* source) {
  check_initial_state(loop, x0);
  ChainSimulationResult r;
  const std::uint64_t evaluations_before = loop.rhs_evaluations();
  r.final_state = x0;
  {
    ChainSampledRun run(loop, x0, o, sensing, torque_limit, source, r);
    integrate::run_to_end(run, r);
  }
  r.rhs_evaluations = loop.rhs_evaluations() - evaluations_before;
  return r;
}

}  // namespace

ChainSimulationResult simulate_sampled(const ChainClosedLoop& loop, const ChainState& x0, const SimulationOptions& o,
                                       const SensingOptions& sensing, const Eigen::VectorXd& torque_limit,
                                       FrameSource* source) {
  check(o);
  check(sensing);
  return simulate_hybrid(loop, x0, o, &sensing, torque_limit, source);
}

ChainSimulationResult simulate_observed(const ChainClosedLoop& loop, const ChainState& x0, const SimulationOptions& o) {
  check(o);
  if (loop.controller().parameters().target_velocity != TargetVelocity::estimated) {
    throw std::invalid_argument("simulate_observed: controller.target_velocity must be estimated");
  }
  return simulate_hybrid(loop, x0, o, nullptr, Eigen::VectorXd::Constant(loop.dof(), INFINITY), nullptr);
}

}  // namespace visforce
