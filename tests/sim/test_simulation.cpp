// simulate(): the output grid, agreement of the two integrators, restarts at breakpoints, the
// integrals carried in the state, the events, failure handling and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/simulation.hpp"

namespace {

using namespace visforce;

Scenario scenario_with(const char* name, const std::vector<std::string>& overrides = {}) {
  return load_scenario_file(std::string(VISFORCE_SOURCE_DIR "/scenarios/") + name + ".yaml", overrides);
}

SimulationResult run(const Scenario& sc) { return simulate(make_closed_loop(sc), initial_state(sc), sc.simulation); }

bool has_event(const SimulationResult& r, EventKind kind) {
  return std::any_of(r.events.begin(), r.events.end(), [&](const Event& e) { return e.kind == kind; });
}

const Event& first_event(const SimulationResult& r, EventKind kind) {
  return *std::find_if(r.events.begin(), r.events.end(), [&](const Event& e) { return e.kind == kind; });
}

double max_state_difference(const LoopSample& a, const LoopSample& b) {
  return std::max((a.q - b.q).cwiseAbs().maxCoeff(), (a.dq - b.dq).cwiseAbs().maxCoeff());
}

TEST(SimulationGrid, SamplesAtExactMultiplesOfThePeriod) {
  // 1/300 s is not a multiple of the rk4 step 1e-4 s: steps must be shortened to land on it.
  for (const char* integrator : {"dopri5", "rk4"}) {
    SCOPED_TRACE(integrator);
    const Scenario sc = scenario_with("paper_stability", {"simulation.duration=1", "simulation.output_rate=300",
                                                     std::string("simulation.integrator=") + integrator});
    const SimulationResult r = run(sc);
    ASSERT_EQ(r.status, RunStatus::ok);
    ASSERT_EQ(r.samples.size(), 301u);
    ASSERT_EQ(output_sample_count(sc.simulation), 301u);
    for (std::size_t k = 0; k < r.samples.size(); ++k) EXPECT_EQ(r.samples[k].t, static_cast<double>(k) / 300.0);
    EXPECT_EQ(r.final_time, 1.0);
  }
  EXPECT_EQ(run(scenario_with("paper_stability", {"simulation.duration=2"})).samples.size(), 2001u);
}

TEST(SimulationIntegrators, Dopri5AndRk4Agree) {
  const Scenario sc = scenario_with("paper_stability");
  Scenario sc4 = sc;
  sc4.simulation.integrator = Integrator::rk4;
  sc4.simulation.step = 1e-4;
  const SimulationResult a = run(sc), b = run(sc4);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  double worst = 0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(a.samples[k].t, b.samples[k].t);
    worst = std::max(worst, max_state_difference(a.samples[k], b.samples[k]));
  }
  // Against a dopri5 reference at rtol 1e-12, the global errors on q [rad] and q̇ [rad/s] measure
  // 4e-8 (dopri5, rtol 1e-9) and 1e-8 (rk4, h = 1e-4; Richardson h vs 2h: 1.4e-7 / 15). 1e-6 is a
  // factor 20 above their sum, while recording an rk4 sample one step early or late would be off by
  // |q̈| h ≈ 1e-2 rad/s in the transient (|q̈| ~ 100 rad/s²).
  EXPECT_LE(worst, 1e-6);
  // ∫uᵀν ≈ −V(0) = −159: both within their relative accuracies.
  EXPECT_NEAR(a.final_state[kSupplyIntegral], b.final_state[kSupplyIntegral], 1e-8 * a.samples[0].V);
  std::printf("[ measured ] max |x_dopri5 − x_rk4| over the samples = %.3g\n", worst);
}

TEST(SimulationBreakpoints, SampleAtTargetStopMatchesRestartedReference) {
  // paper_l2_gain_a: the target moves during [0, 2) and stops at t = 2.
  const Scenario sc = scenario_with("paper_l2_gain_a");
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult r = simulate(loop, initial_state(sc), sc.simulation);
  ASSERT_EQ(r.status, RunStatus::ok);
  const LoopSample& at2 = r.samples[2000];
  ASSERT_EQ(at2.t, 2.0);
  // Reference: integrate each smooth piece separately, [0, 2] then [2, 5], with tighter tolerances.
  namespace odeint = boost::numeric::odeint;
  LoopState x = initial_state(sc);
  auto stepper = [] { return odeint::make_controlled<odeint::runge_kutta_dopri5<LoopState>>(1e-13, 1e-12); };
  odeint::integrate_adaptive(stepper(), std::cref(loop), x, 0.0, 2.0, 1e-4);
  LoopSample ref;
  loop.evaluate(2.0, x, ref);
  // Both are accurate to ~1e-9 (rtol 1e-9 and 1e-13 on q, q̇ of order 1); they differ by 3e-10.
  // 1e-8 is 30x that, and far below the O(1e-3) error of sampling a step too early or late.
  const double diff2 = max_state_difference(at2, ref);
  EXPECT_LE(diff2, 1e-8);
  EXPECT_NEAR(at2.p_wo[1], 0.4, 1e-15);     // p_wo(2) = (0.3, 0.3) + (0, 0.05) · 2
  EXPECT_EQ(at2.dp_wo, Vec2::Zero());        // the right-hand limit: stopped
  EXPECT_EQ(r.samples[1999].dp_wo, Vec2(0.0, 0.05));
  odeint::integrate_adaptive(stepper(), std::cref(loop), x, 2.0, 5.0, 1e-4);
  loop.evaluate(5.0, x, ref);
  const double diff5 = max_state_difference(r.samples.back(), ref);
  EXPECT_LE(diff5, 1e-8);
  EXPECT_NEAR(r.final_state[kSupplyIntegral], x[4], 1e-9);  // ∫uᵀν ~ 1e-2 here
  std::printf("[ measured ] sample at t = 2 vs reference: %.3g; at t = 5: %.3g\n", diff2, diff5);
}

TEST(SimulationBreakpoints, Rk4SampleAtTargetStopMatchesDopri5) {
  // Regression: within a segment [a, b) the last RK stage of a step ending at b is evaluated at b⁻,
  // so it sees this segment's target velocity. Evaluated at b itself it saw the next segment's, an
  // O(h) state error at every breakpoint for rk4: 6e-4 rad/s at t = 2 with h = 1e-4.
  const Scenario sc = scenario_with("paper_l2_gain_a", {"simulation.duration=2.5"});
  Scenario sc4 = sc;
  sc4.simulation.integrator = Integrator::rk4;
  const SimulationResult a = run(sc), b = run(sc4);
  // Up to the breakpoint RK4 with h = 1e-4 has a global error ~1e-11 (measured at t = 1 and 1.999),
  // dopri5 ~3e-10 (see above): 1e-8 is far above both and far below the O(h) error of the bug.
  for (const std::size_t k : {1000u, 1999u, 2000u}) {
    EXPECT_LE(max_state_difference(a.samples[k], b.samples[k]), 1e-8) << "t = " << a.samples[k].t;
  }
  // Right after the target stops, u̇_d jumps and a fast transient follows, which RK4 at h = 1e-4
  // resolves to ~5e-8 (measured; rk4 at h = 1e-5 agrees with dopri5 to 1e-11): 1e-6 leaves margin
  // and still fails the 6e-4 of the bug.
  for (const std::size_t k : {2001u, 2500u}) {
    EXPECT_LE(max_state_difference(a.samples[k], b.samples[k]), 1e-6) << "t = " << a.samples[k].t;
  }
}

TEST(SimulationIntegrals, IntegratedWithTheState) {
  const Scenario sc = scenario_with("paper_l2_gain_a");
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult r = simulate(loop, initial_state(sc), sc.simulation);
  const nlohmann::ordered_json summary = run_summary(sc, loop, r);
  // ‖w‖² = ‖ṗ_wo‖² = 0.05² on [0, 2), 0 after: piecewise constant, and integrated exactly by every
  // Runge-Kutta step of a segment that does not straddle t = 2. 1e-9 relative: rounding only.
  const double w_energy = summary["w_energy"].get<double>();
  EXPECT_NEAR(w_energy, 0.05 * 0.05 * 2.0, 1e-9 * 0.005);
  EXPECT_EQ(w_energy, r.final_state[kWEnergy]);
  // ∫‖z‖² against the trapezoid rule on the 1 ms samples: only approximately equal. The trapezoid
  // error is (Δt²/12) ∫|(‖z‖²)''| dt, plus O(Δt²) from the one interval where ‖z‖² has a kink
  // (t = 2); it measures 6e-6 relative. 1e-4 relative leaves a factor 15.
  double trapezoid = 0;
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    const double z0 = r.samples[k - 1].z_norm, z1 = r.samples[k].z_norm;
    trapezoid += 0.5 * (z0 * z0 + z1 * z1) * (r.samples[k].t - r.samples[k - 1].t);
  }
  const double z_energy = summary["z_energy"].get<double>();
  ASSERT_GT(z_energy, 0.0);
  EXPECT_NEAR(trapezoid, z_energy, 1e-4 * z_energy);
  EXPECT_NE(trapezoid, z_energy);  // a different quadrature: the state's integral is not this sum
  std::printf("[ measured ] ∫‖w‖² = %.17g, ∫‖z‖² = %.9g, trapezoid = %.9g (rel diff %.3g)\n", w_energy, z_energy,
              trapezoid, (trapezoid - z_energy) / z_energy);
}

TEST(SimulationEvents, UnilateralWallLosesContact) {
  // F_dx = −5 N asks the wall to pull: a unilateral wall cannot, the arm leaves it.
  const SimulationResult r = run(scenario_with(
      "paper_stability", {"wall.contact=unilateral", "controller.desired_force=-5", "simulation.duration=2"}));
  ASSERT_TRUE(has_event(r, EventKind::contact_lost));
  EXPECT_EQ(r.status, RunStatus::assumption_violated);
  const Event& e = first_event(r, EventKind::contact_lost);
  std::printf("[ measured ] contact_lost at t = %g: %s\n", e.t, e.detail.c_str());
  const auto k = static_cast<std::size_t>(std::lround(e.t * 1000));
  EXPECT_FALSE(r.samples[k].in_contact);
  EXPECT_EQ(r.samples[k].F, Vec2::Zero());
  for (std::size_t i = 0; i < k; ++i) EXPECT_TRUE(r.samples[i].in_contact);  // the first loss is reported
}

TEST(SimulationEvents, TargetLeavesSmallImage) {
  // f(0) = (0, −310) px fits a 2000 × 1000 image; the transient drives the target past its border
  // (|c_ey| ≈ 1000 px at t ≈ 0.1 s).
  const SimulationResult r =
      run(scenario_with("paper_stability", {"camera.image_size=[2000, 1000]", "simulation.duration=1"}));
  ASSERT_TRUE(has_event(r, EventKind::target_outside_image));
  EXPECT_EQ(r.status, RunStatus::assumption_violated);
  EXPECT_TRUE(r.samples.front().in_image);
  const Event& e = first_event(r, EventKind::target_outside_image);
  std::printf("[ measured ] target_outside_image at t = %g: %s\n", e.t, e.detail.c_str());
  EXPECT_GT(e.t, 0.0);
  const Vec2 f = r.samples[static_cast<std::size_t>(std::lround(e.t * 1000))].f;
  EXPECT_TRUE(std::abs(f[0]) > 1000.0 || std::abs(f[1]) > 500.0) << f.transpose();
  // Without an image size, nothing is reported.
  EXPECT_EQ(run(scenario_with("paper_stability", {"simulation.duration=1"})).status, RunStatus::ok);
}

TEST(SimulationEvents, JacobianNearSingular) {
  // paper_stability starts at |det J_p| = 0.09 m² and passes through min |det J_p| ≈ 0.047 m². A
  // threshold of 0.06 lies between: the start is valid (0.2 would be refused by the scenario's
  // check of q(0)), and the run crosses it.
  const SimulationResult r = run(scenario_with("paper_stability", {"analysis.singular_det=0.06", "simulation.duration=2"}));
  ASSERT_TRUE(has_event(r, EventKind::jacobian_near_singular));
  EXPECT_EQ(r.status, RunStatus::assumption_violated);
  const Event& e = first_event(r, EventKind::jacobian_near_singular);
  std::printf("[ measured ] jacobian_near_singular at t = %g: %s\n", e.t, e.detail.c_str());
  EXPECT_LT(std::abs(r.samples[static_cast<std::size_t>(std::lround(e.t * 1000))].det_J), 0.06);
  EXPECT_GE(std::abs(r.samples.front().det_J), 0.06);
  EXPECT_THROW(scenario_with("paper_stability", {"analysis.singular_det=0.2"}), ScenarioError);  // q(0) refused
}

bool all_finite(const LoopSample& s) {
  const Vec2* v[] = {&s.q, &s.dq, &s.ddq, &s.p_wc, &s.p_wo, &s.dp_wo, &s.d, &s.F, &s.f, &s.c, &s.s, &s.xi, &s.u_xi,
                     &s.u_d, &s.tau};
  return std::all_of(std::begin(v), std::end(v), [](const Vec2* x) { return x->allFinite(); }) &&
         std::isfinite(s.V) && std::isfinite(s.uv) && std::isfinite(s.z_norm) && std::isfinite(s.det_J);
}

TEST(SimulationFailure, BlowUpStopsWithFiniteSamples) {
  // K_ξ = 1e12 makes ξ̇ ≈ −M⁻¹K_ξ ξ decay at ~1e13 /s: RK4 at 1 ms (the grid shortens the 10 ms
  // step) is far outside its stability region and the state overflows within a few steps.
  const Scenario sc = scenario_with("paper_stability", {"controller.K_xi=[1e12, 1e12]", "simulation.integrator=rk4",
                                                   "simulation.step=0.01", "simulation.duration=2"});
  const SimulationResult r = run(sc);
  EXPECT_EQ(r.status, RunStatus::failed);
  EXPECT_TRUE(has_event(r, EventKind::non_finite) || has_event(r, EventKind::integrator_failure));
  ASSERT_FALSE(r.samples.empty());
  EXPECT_LT(r.samples.size(), output_sample_count(sc.simulation));
  for (const LoopSample& s : r.samples) EXPECT_TRUE(all_finite(s)) << "t = " << s.t;
  EXPECT_EQ(r.final_time, r.samples.back().t);
  std::printf("[ measured ] blow-up: %s at t = %g after %zu samples\n", to_string(r.events.back().kind), r.events.back().t,
              r.samples.size());
  EXPECT_TRUE(std::all_of(r.final_state.begin(), r.final_state.end(), [](double v) { return std::isfinite(v); }));
}

TEST(SimulationDeterminism, SameScenarioSameSamples) {
  const Scenario sc = scenario_with("paper_l2_gain_a", {"simulation.duration=3"});
  const SimulationResult a = run(sc), b = run(sc);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const LoopSample &x = a.samples[k], &y = b.samples[k];
    // Bitwise: the same arithmetic in the same order.
    ASSERT_TRUE(x.t == y.t && x.q == y.q && x.dq == y.dq && x.ddq == y.ddq && x.tau == y.tau && x.s == y.s &&
                x.xi == y.xi && x.V == y.V && x.uv == y.uv && x.z_norm == y.z_norm)
        << "k = " << k;
  }
  EXPECT_EQ(a.final_state, b.final_state);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.rhs_evaluations, b.rhs_evaluations);
}

}  // namespace
