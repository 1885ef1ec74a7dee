#include "visforce/spatial/spatial_sampled_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <boost/numeric/odeint.hpp>

#include "sim/integrate.hpp"
#include "sim/integrate_held.hpp"
#include "visforce/sim/monitor.hpp"
#include "visforce/sim/sampled_events.hpp"
#include "visforce/spatial/spatial_sampled_controller.hpp"

namespace visforce {
namespace odeint = boost::numeric::odeint;
namespace {

// The plant under a held torque on one interval [a, b): the last stages of a step that ends at b
// are evaluated at b⁻.
struct SpatialHeldSegment {
  const SpatialClosedLoop& loop;
  SpatialLoopWorkspace& w;
  double last;  // the largest double below b
  const Eigen::VectorXd& tau;

  void operator()(const SpatialState& x, SpatialState& dxdt, double t) const noexcept {
    loop.rhs(x, dxdt, std::min(t, last), tau, w);
  }
};

// One sampled run: integrates between breakpoints, captures frames and ticks the controller at them,
// and records the samples, as the planar chain's ChainSampledRun.
class SpatialSampledRun {
 public:
  SpatialSampledRun(const SpatialClosedLoop& loop, const SpatialState& x0, const SimulationOptions& o,
                    const SensingOptions& sensing, const Eigen::VectorXd& limit, SpatialSimulationResult& r,
                    FrameSource* source)
      : loop_(loop),
        source_(source),
        o_(o),
        r_(r),
        w_(loop.make_workspace()),
        sampled_(loop.controller(), sensing, limit, o.duration),
        monitor_(o.singular_det, 0.0, "the wall", r.events, r.status, "n^T(p_w - p_t)"),
        events_(sensing, limit, monitor_),
        ends_(segment_ends(loop.parameters(), o.duration)),
        n_samples_(output_sample_count(o)),
        x_(x0),
        xs_(x0),
        tau_(Eigen::VectorXd::Zero(loop.dof())) {
    r_.samples.reserve(n_samples_);
    if (source_) r_.camera_frames.reserve(sampled_.sensors().frame_capacity());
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
    r_.sensing = sampled_.sensors().report();
    r_.estimated = sampled_.observer().has_value();
    SampledEventWatch::finish(r_.events, r_.sensing);
  }

  // What the interval integrators (sim/integrate_held.hpp) call.
  bool has_sample() const { return k_ < n_samples_; }
  double sample_time() const { return static_cast<double>(k_) / o_.output_rate; }

  bool record(double t, const SpatialState& x) {
    if (!integrate::all_finite(x)) return fail(t, EventKind::non_finite, "the state became non-finite");
    SpatialSample s;
    loop_.evaluate(t, x, tau_, w_, s);
    s.s_used = sampled_.last_tick().s;
    s.frame_age = sampled_.last_tick().frame_age;
    sampled_.estimate_in_world(s.p_o_hat, s.v_o_hat);
    if (!(s.q.allFinite() && s.dq.allFinite() && s.ddq.allFinite() && s.s.allFinite() && std::isfinite(s.V) &&
          std::isfinite(s.uv) && std::isfinite(s.z_norm))) {
      return fail(t, EventKind::non_finite, "a torque, error or storage value became non-finite");
    }
    monitor_.watch(t, s.manipulability, "sqrt det(J_y J_y^T)", s.in_contact, -w_.plant.penetration,
                   w_.plant.image_depth > 0, Vec2(s.image[0], s.image[1]));
    r_.samples.push_back(std::move(s));
    last_recorded_ = x;
    ++k_;
    return true;
  }

  bool step_checks(double t, const SpatialState& x) {
    return integrate::held_step_checks(t, x, loop_.dof(), r_.steps, o_.max_steps, events_,
                                       [this](double at, EventKind kind, std::string detail) { return fail(at, kind, std::move(detail)); });
  }

  // What integrate::held_schedule calls.
  bool integrate(double b) {
    const SpatialHeldSegment segment{loop_, w_, std::nextafter(b, t_), tau_};
    return o_.integrator == Integrator::dopri5 ? integrate::held_dopri5(dense_, segment, x_, xs_, t_, b, h_, o_, *this)
                                               : integrate::held_rk4(rk4_, segment, x_, t_, b, o_, *this);
  }
  void interval_done(double, double) {}
  double next_tick_time() const { return sampled_.sensors().tick_time(sampled_.sensors().next_tick()); }
  double next_capture_time() const { return sampled_.sensors().capture_time(sampled_.sensors().next_frame()); }

  // Captures due at t (t_j <= t + tol), then the tick due at t, from the true state at t.
  bool act(double t) {
    const double tol = kScheduleTolerance;
    const bool capture = next_capture_time() <= t + tol;
    const bool tick = next_tick_time() <= t + tol;
    if (!capture && !tick) return true;
    loop_.evaluate(t, x_, tau_, w_, now_);
    while (next_capture_time() <= t + tol) take_frame();
    if (!tick) return true;
    const SpatialTickResult& k = sampled_.tick(now_.q, now_.dq, now_.F, now_.v_o);
    tau_ = k.tau;
    events_.watch(k, k.controller.tau);
    return true;
  }

  // Frame j: the model's image, or the source's capture from the state now.
  void take_frame() {
    if (source_) {
      sampled_.capture_from(*source_, now_.q, target_coordinates(loop_.plant().parameters(), now_.p_o), now_.image,
                            r_.camera_frames);
    } else {
      sampled_.capture(now_.image, now_.q);
    }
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

  const SpatialClosedLoop& loop_;
  FrameSource* source_;
  const SimulationOptions& o_;
  SpatialSimulationResult& r_;
  SpatialLoopWorkspace w_;
  SpatialSampledController sampled_;
  AssumptionMonitor monitor_;
  SampledEventWatch events_;
  std::vector<double> ends_;
  std::size_t n_samples_, k_ = 0;
  SpatialState x_, xs_, last_recorded_;
  SpatialSample now_;  // the true state at a tick or capture
  double t_ = 0;
  double h_ = 1e-4;  // the first interval's first step, as the continuous loop's
  Eigen::VectorXd tau_;
  odeint::dense_output_runge_kutta<odeint::controlled_runge_kutta<odeint::runge_kutta_dopri5<SpatialState>>> dense_ =
      odeint::make_dense_output(o_.atol, o_.rtol, odeint::runge_kutta_dopri5<SpatialState>());
  odeint::runge_kutta4<SpatialState> rk4_;
};

}  // namespace

SpatialSimulationResult simulate_sampled(const SpatialClosedLoop& loop, const SpatialState& x0,
                                         const SimulationOptions& o, const SensingOptions& sensing,
                                         const Eigen::VectorXd& torque_limit, FrameSource* source) {
  check(o);
  check(sensing);
  if (x0.size() != static_cast<std::size_t>(2 * loop.dof() + 4)) {
    throw std::invalid_argument("the initial state has " + std::to_string(x0.size()) + " entries: the loop's has " +
                                std::to_string(2 * loop.dof() + 4) + " (q, dq and the four integrals)");
  }
  SpatialSimulationResult r;
  r.final_state = x0;
  {
    SpatialSampledRun run(loop, x0, o, sensing, torque_limit, r, source);
    integrate::run_to_end(run, r);
  }
  return r;
}

}  // namespace visforce
