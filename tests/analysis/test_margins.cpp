// The sampled loop's monodromy and margins (analysis/margins.hpp) against the simulation of the
// nonlinear sampled loop (sim/sampled_simulation.hpp), the continuous loop's eigenvalues and
// independent computations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <tbb/global_control.h>

#include "visforce/analysis/margins.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"
#include "margin_runs.hpp"

namespace {

using namespace visforce;
using visforce::test::energy;
using visforce::test::perturbed;

Scenario camera_30hz() { return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/camera_30hz.yaml"); }

TEST(Equilibrium, HasZeroErrorAndRestsOnTheWall) {
  const Scenario sc = camera_30hz();
  const Equilibrium e = equilibrium(sc);
  const TwoLinkArm arm(sc.plant.arm);
  // Forward kinematics of the inverse: rounding of atan2/acos only.
  EXPECT_NEAR((arm.end_effector(e.q) - e.p_wc).norm(), 0.0, 1e-14);
  EXPECT_NEAR(e.p_wc[0], 0.39 - 18.0 / 200.0, 1e-15);
  // The target of Gain A stops at (0.3, 0.3 + 0.05 · 2) m.
  EXPECT_NEAR(e.p_wo[1], 0.4, 1e-15);
  EXPECT_LT(e.q[1], 0.0) << "the elbow branch of q(0) = (pi/2, -pi/2)";
}

TEST(Equilibrium, OutOfReachIsRefused) {
  Scenario sc = camera_30hz();
  sc.plant.target.position = Vec2(0.3, 0.9);  // y_wo* = 1.0 m: beyond l1 + l2 = 0.6 m
  EXPECT_THROW(equilibrium(sc), std::invalid_argument);
}

// The sampled loop started at x* stays there: x* is a fixed point of the exact (nonlinear) map.
TEST(Monodromy, EquilibriumIsAFixedPointOfTheSampledLoop) {
  const Scenario sc = perturbed(camera_30hz(), 0.033, 0.0, 1.0);
  const SimulationResult r = simulate_sampled(make_closed_loop(sc), initial_state(sc), sc.simulation, *sc.sensing);
  ASSERT_EQ(r.status, RunStatus::ok);
  double worst = 0;
  for (const LoopSample& s : r.samples) worst = std::max({worst, (s.q - sc.q0).cwiseAbs().maxCoeff(), s.dq.cwiseAbs().maxCoeff()});
  // 1e-12: the equilibrium's s is zero to the rounding of p_wc* (1e-16 m · k_ex, · λ/z_wo), which the
  // gains turn into torques of about 1e-13 N m.
  EXPECT_LT(worst, 1e-12);
}

// Central differences with a step ten times larger: truncation grows a hundredfold, to about 1e-10
// relative, so the two Φ agree to 1e-8 while each is far more accurate than the margins need.
TEST(Monodromy, FiniteDifferenceStepDoesNotMatter) {
  const Scenario sc = camera_30hz();
  const Monodromy a = monodromy(linearise_sampled_loop(sc, 1e-6), *sc.sensing);
  const Monodromy b = monodromy(linearise_sampled_loop(sc, 1e-5), *sc.sensing);
  ASSERT_EQ(a.Phi.rows(), b.Phi.rows());
  EXPECT_LT((a.Phi - b.Phi).cwiseAbs().maxCoeff(), 1e-8 * std::max(1.0, a.Phi.cwiseAbs().maxCoeff()));
  EXPECT_NEAR(a.rho, b.rho, 1e-8);
}

TEST(SamplingPeriod, LeastCommonMultipleOfTheRates) {
  SensingOptions s;
  s.control_rate = 1000;
  s.camera.rate = 30;  // 1000 / 30 = 100 / 3: three frames in 100 ticks
  SamplingPeriod p = sampling_period(s);
  EXPECT_EQ(p.ticks, 100u);
  EXPECT_EQ(p.frames, 3u);
  EXPECT_DOUBLE_EQ(p.period, 0.1);
  s.camera.rate = 240;  // 1000 / 240 = 25 / 6
  p = sampling_period(s);
  EXPECT_EQ(p.ticks, 25u);
  EXPECT_EQ(p.frames, 6u);
  s.camera.rate = 1000.0 / 3.0 * (1 + 1e-7);  // not commensurate within 1 s
  EXPECT_THROW(sampling_period(s), std::invalid_argument);
}

// Simulation of the nonlinear sampled loop 1e-4 rad off x*, with a latency just inside the last
// stable interval and just inside the first unstable one: the deviation's exponential rate is
// ln ρ / P within 1 %. Measured: −0.04029 against −0.04006 1/s, 0.018991 against 0.018934 1/s.
TEST(Monodromy, PredictsTheSimulatedGrowthAtTheDelayMargin) {
  const Scenario base = camera_30hz();
  const SampledLinearisation lin = linearise_sampled_loop(base);
  const Margin margin = camera_delay_margin(lin, *base.sensing, 0.5);
  ASSERT_TRUE(margin.value) << margin.reason;
  // The crossings of 1 kHz ticks and 30 Hz frames are 1/3000 s apart: 1e-4 s inside either side.
  for (const double latency : {*margin.value - 1e-4, *margin.value + 1e-4}) {
    SensingOptions s = *base.sensing;
    s.camera.latency = latency;
    const Monodromy m = monodromy(lin, s);
    const double predicted = std::log(m.rho) / m.period.period;
    const Scenario sc = perturbed(base, latency, 1e-4, 24.0);
    const SimulationResult r = simulate_sampled(make_closed_loop(sc), initial_state(sc), sc.simulation, *sc.sensing);
    ASSERT_EQ(r.status, RunStatus::ok) << latency;
    // Windows of 2 s (20 periods, about 7 turns of the pair) ending on whole periods, after the
    // start-up (frame 0 in use until the first arrival) has died out.
    const double window = 2.0, t1 = 6.0, t2 = 24.0;
    const Vec2 q_star = sc.q0 - Vec2(1e-4, 0);
    const double measured =
        std::log(energy(r, q_star, t2, window) / energy(r, q_star, t1, window)) / (2 * (t2 - t1));
    EXPECT_EQ(latency < *margin.value, m.rho < 1.0);
    EXPECT_NEAR(measured, predicted, 0.01 * std::abs(predicted)) << "latency " << latency << ", rho " << m.rho;
  }
}

// With the camera at the control rate and no latency, the sampled loop tends to the continuous one:
// its decay rate to −Re of the slowest continuous eigenvalue, the error falling with the period.
TEST(Monodromy, DecayRateTendsToTheContinuousLoopsAsTheRateGrows) {
  Scenario sc = camera_30hz();
  const std::vector<std::complex<double>> lambda = continuous_eigenvalues(sc);
  const double slowest = -lambda.front().real();
  ASSERT_GT(slowest, 0.0);
  const SampledLinearisation lin = linearise_sampled_loop(sc);
  double previous_error = INFINITY;
  for (const double rate : {1000.0, 4000.0, 16000.0}) {
    SensingOptions s = *sc.sensing;
    s.control_rate = rate;
    s.camera.rate = rate;
    s.camera.latency = 0;
    const Monodromy m = monodromy(lin, s);
    const double error = std::abs(m.decay_rate - slowest);
    EXPECT_LT(error, previous_error) << rate;
    previous_error = error;
  }
  // At 16 kHz the hold's effective delay (half a period, 31 µs) moves the slowest mode by about
  // that delay times its rate squared: well under 1 %.
  EXPECT_LT(previous_error, 0.01 * slowest);
}

TEST(Margins, DeterministicWhateverTheThreadCount) {
  const Scenario sc = camera_30hz();
  const SampledLinearisation lin = linearise_sampled_loop(sc);
  MarginsOptions o;
  o.n_rates = 6;
  o.n_latencies = 5;
  std::string one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = margins_map_csv(margins_map(lin, *sc.sensing, o));
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = margins_map_csv(margins_map(lin, *sc.sensing, o));
  }
  EXPECT_EQ(one, two);
  EXPECT_NE(one.find("camera_rate,latency,rho\n"), std::string::npos);
}

// The force sensor's margin is a whole number of control periods, and just above it ρ >= 1.
TEST(Margins, ForceSensorMarginIsTheLastStableWholeTick) {
  const Scenario sc = camera_30hz();
  const SampledLinearisation lin = linearise_sampled_loop(sc);
  const Margin m = force_delay_margin(lin, *sc.sensing, 0.5);
  ASSERT_TRUE(m.value) << m.reason;
  const double ticks = *m.value * sc.sensing->control_rate;
  EXPECT_NEAR(ticks, std::round(ticks), 1e-9);
  SensingOptions s = *sc.sensing;
  s.force_sensor.latency = *m.value;
  EXPECT_LT(monodromy(lin, s).rho, 1.0);
  s.force_sensor.latency = *m.value + 1.0 / s.control_rate;
  EXPECT_GE(monodromy(lin, s).rho, 1.0);
}

TEST(Margins, NeedsASensingSection) {
  const Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml");
  EXPECT_THROW(margins(sc), std::invalid_argument);
}

}  // namespace
