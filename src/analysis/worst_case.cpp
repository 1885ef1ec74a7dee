#include "visforce/analysis/worst_case.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

#include "analysis/progress_counter.hpp"
#include "core/tsan.hpp"
#include "visforce/config.hpp"
#include "visforce/sim/sampled_simulation.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/chain/chain_scenario.hpp"
#include "visforce/chain/chain_sampled_simulation.hpp"
#include "visforce/chain/chain_simulation.hpp"
#endif

namespace visforce {

namespace {

const char* kChannels[] = {"target_y", "force_x", "force_y"};

Scenario probe_scenario(const Scenario& eq, double f, int channel, const WorstCaseOptions& o) {
  Scenario sc = eq;
  const double duration = std::max(o.min_duration, o.cycles / f);
  sc.simulation.duration = duration;
  // Only the integrals matter; a few samples a second still watch for events.
  sc.simulation.output_rate = 10.0;
  if (channel == 0) {
    TargetMotion& t = sc.plant.target;
    t.kind = TargetMotionKind::sine;
    t.amplitude = Vec2(0.0, o.target_amplitude);
    t.frequency = f;
  } else {
    Disturbance& d = sc.plant.disturbance;
    d.force = channel == 1 ? Vec2(o.force_amplitude, 0.0) : Vec2(0.0, o.force_amplitude);
    d.frequency = f;
    d.interval = {0.0, duration};
    sc.has_disturbance = true;
  }
  sc.controller.target = sc.plant.target;
  return sc;
}

}  // namespace

Scenario at_equilibrium(const Scenario& in) {
  Scenario sc = in;
  const TwoLinkArm arm(sc.plant.arm);
  const Vec2 p = arm.end_effector(sc.q0);
  sc.dq0 = Vec2::Zero();
  WallParameters& w = sc.plant.wall;
  w.rest_point = Vec2(p[0] + sc.controller.desired_force / w.stiffness[0], p[1]);
  const double scale = sc.plant.camera.focal_length / sc.plant.camera.depth;
  // c_y = (λ/z_wo)(y_wo − y) = c_dy.
  sc.plant.target = TargetMotion{};
  sc.plant.target.position = Vec2(p[0], p[1] + sc.controller.desired_image / scale);
  sc.plant.disturbance = Disturbance{};
  sc.has_disturbance = false;
  sc.controller.k_ex = w.stiffness[0];
  sc.controller.target = sc.plant.target;
  return sc;
}

std::vector<double> worst_case_frequencies(const WorstCaseOptions& o) {
  std::vector<double> f(static_cast<std::size_t>(o.frequencies));
  const double lo = std::log10(o.frequency_range[0]), hi = std::log10(o.frequency_range[1]);
  for (int i = 0; i < o.frequencies; ++i) {
    f[static_cast<std::size_t>(i)] =
        o.frequencies == 1 ? o.frequency_range[0] : std::pow(10.0, lo + (hi - lo) * i / (o.frequencies - 1));
  }
  return f;
}

namespace {

// What a probe's run gives the search.
struct ProbeOutcome {
  RunStatus status = RunStatus::ok;
  double z_energy = 0, w_energy = 0;  // ∫‖z‖² dt, ∫‖w‖² dt
};

// The family on `eq` (its loop set), each probe run by `run`, in parallel.
template <class Run>
WorstCaseResult search(const Scenario& eq, const WorstCaseOptions& o, const Run& run, const ProgressCallback& progress) {
  const std::vector<double> freqs = worst_case_frequencies(o);
  WorstCaseResult r;
  r.probes.resize(freqs.size() * 3);
  analysis_detail::ProgressCounter counter(progress, r.probes.size());
  const auto probe = [&](std::size_t i) {
    const double f = freqs[i / 3];
    const int channel = static_cast<int>(i % 3);
    const ProbeOutcome out = run(probe_scenario(eq, f, channel, o));
    WorstCaseProbe& p = r.probes[i];
    p.frequency = f;
    p.channel = kChannels[channel];
    p.status = out.status;
    const double w = out.w_energy;
    p.gain = (out.status != RunStatus::failed && w > 0) ? std::sqrt(out.z_energy / w) : 0.0;
    counter.tick();
  };
  detail::tsan_ordered_loop(probe, [&](const auto& task) { tbb::parallel_for(std::size_t{0}, r.probes.size(), task); });
  for (const WorstCaseProbe& p : r.probes) {
    if (p.status != RunStatus::failed && p.gain > r.lower_bound) {
      r.lower_bound = p.gain;
      r.frequency = p.frequency;
      r.channel = p.channel;
    }
  }
  return r;
}

}  // namespace

WorstCaseResult worst_case_search(const Scenario& scenario, TargetVelocity loop, const WorstCaseOptions& o,
                                  const ProgressCallback& progress) {
  require_analytic_plant(scenario, "the worst-case search");
  if (scenario.urdf_arm) {
#if VISFORCE_HAS_URDF
    Scenario eq = chain_at_equilibrium(scenario);
    eq.controller.target_velocity = loop;
    const auto run = [loop](const Scenario& sc) {
      const ChainClosedLoop loop_model = make_chain_loop(sc);
      const ChainState x0 = chain_initial_state(sc, loop_model);
      const ChainSimulationResult r = loop == TargetVelocity::estimated ? simulate_observed(loop_model, x0, sc.simulation)
                                                                        : simulate(loop_model, x0, sc.simulation);
      const std::size_t n = static_cast<std::size_t>(loop_model.dof());
      return ProbeOutcome{r.status, r.final_state[2 * n + 1], r.final_state[2 * n + 2]};
    };
    return search(eq, o, run, progress);
#else
    require_closed_form_arm(scenario, "the worst-case search");
#endif
  }
  Scenario eq = at_equilibrium(scenario);
  eq.controller.target_velocity = loop;
  const auto run = [loop](const Scenario& sc) {
    const ClosedLoop loop_model = make_closed_loop(sc);
    // The continuous loop; the estimated one with its observer on the exact image (simulate_observed).
    const SimulationResult r = loop == TargetVelocity::estimated
                                   ? simulate_observed(loop_model, initial_state(sc), sc.simulation)
                                   : simulate(loop_model, initial_state(sc), sc.simulation);
    return ProbeOutcome{r.status, r.final_state[kZEnergy], r.final_state[kWEnergy]};
  };
  return search(eq, o, run, progress);
}

}  // namespace visforce
