// The estimated loop (target_velocity: estimated): the observer's time stamps in the sampled
// controller, and the loop with the predicted image against the continuous loop's equilibrium and
// the continuous known loop, each computed independently of the observer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_controller.hpp"
#include "visforce/sim/sampled_simulation.hpp"
#include "visforce/sim/scenario.hpp"

namespace {

using namespace visforce;

Scenario gain_a() { return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml"); }

Scenario estimated(Scenario sc, ImageSource image) {
  sc.controller.target_velocity = TargetVelocity::estimated;
  sc.controller.image = image;
  return sc;
}

Vec2 final_q(const SimulationResult& r) { return {r.final_state[kQ1], r.final_state[kQ2]}; }

TEST(ObservedSampledController, DelayedFramesGiveTheEstimateOfUndelayedFramesPredictedForward) {
  // The same frames, once with a 100 ms latency (3 frames and a bit) and once without. At each tick
  // the delayed controller's estimate must be, to the bit, that of an observer fed undelayed every
  // frame that has arrived by then, predicted to the tick.
  Scenario sc = estimated(gain_a(), ImageSource::predicted);
  SensingOptions o;
  o.camera.rate = 30;
  o.camera.latency = 0.1;
  o.camera.noise = 0.5;  // noise on: the frames differ from one another and from the truth
  SampledController delayed(PassivityController(sc.controller), o, 1.0);
  const TargetObserver& obs = *delayed.observer();
  TargetObserver undelayed(obs.parameters(), obs.measurement_std());
  std::size_t fed = 0;
  const Vec2 dq(0.01, -0.02), F(18, 0);
  int checked = 0;
  for (std::uint64_t k = 0; k <= 1000; ++k) {
    const double t = delayed.tick_time(k);
    const Vec2 q(1.57 + 0.01 * t, -1.57 + 0.02 * t);  // a moving camera: the encoders matter
    while (delayed.capture_time(delayed.next_frame()) <= t + kScheduleTolerance) {
      const double tj = delayed.capture_time(delayed.next_frame());
      delayed.capture(Vec2(10 * std::sin(3 * tj), 20 * tj), q);
    }
    const TickResult& r = delayed.tick(q, dq, F);
    // Frames that have arrived: t_j + latency <= t_k (+ the schedule's tolerance); frame 0 always.
    std::size_t arrived = 1;
    while (arrived < delayed.next_frame() && delayed.frame(arrived).t + o.camera.latency <= t + kScheduleTolerance) ++arrived;
    for (; fed < arrived; ++fed) undelayed.update(delayed.frame(fed).t, delayed.frame(fed).p_wo);
    const TargetEstimate e = undelayed.predict(t);
    ASSERT_EQ(r.estimate.position, e.position) << "tick " << k;
    ASSERT_EQ(r.estimate.velocity, e.velocity) << "tick " << k;
    ++checked;
  }
  EXPECT_GT(fed, 25u);  // frames 0 … 27 arrive within the second
  EXPECT_EQ(checked, 1001);
}

TEST(ObservedSampledController, AFrameMeasuresTheTargetWhereverTheCameraIs) {
  // The measurement p_wc(q_j) + (ẑ/λ) R(θ_j) f_j inverts the image (4): with the true depth it
  // gives the target's position for any pose of the arm.
  const Scenario sc = estimated(gain_a(), ImageSource::frame);
  const PassivityController controller(sc.controller);
  const Camera camera(sc.plant.camera);
  const TwoLinkArm arm(sc.plant.arm);
  const Vec2 p_wo(0.31, 0.27);
  for (const Vec2& q : {Vec2(1.5, -1.4), Vec2(1.2, -0.9), Vec2(1.7, -1.6)}) {
    ArmData a;
    arm.compute(q, Vec2::Zero(), a);
    const Vec2 f = camera.image(a.theta, a.p_wc, p_wo);
    // Two rotations and a scale: rounding of a few ulps of 0.3 m.
    EXPECT_NEAR((controller.target_measurement(q, f) - p_wo).norm(), 0.0, 1e-15);
  }
}

// A static target off the start: the arm must move to centre it.
Scenario static_target() {
  Scenario sc = gain_a();
  sc.plant.target.kind = TargetMotionKind::static_target;
  sc.plant.target.position = Vec2(0.3, 0.31);
  sc.controller.target = sc.plant.target;
  sc.simulation.duration = 12.0;
  sc.simulation.output_rate = 10;
  return sc;
}

TEST(ObservedSimulation, PredictedLoopReachesTheContinuousLoopsEquilibriumOnAStaticTarget) {
  const Scenario known = static_target();
  const SimulationResult reference = simulate(known, make_closed_loop(known));
  ASSERT_EQ(reference.status, RunStatus::ok);

  // The continuous estimated loop and the sampled one (1 kHz, 30 Hz camera, 33 ms late).
  Scenario continuous = estimated(known, ImageSource::predicted);
  Scenario sampled = continuous;
  SensingOptions o;
  o.camera.latency = 0.033;
  sampled.sensing = o;
  for (const Scenario* sc : {&continuous, &sampled}) {
    const SimulationResult r = simulate(*sc, make_closed_loop(*sc));
    ASSERT_EQ(r.status, RunStatus::ok);
    ASSERT_TRUE(r.observer.has_value());
    // Both loops settle exponentially at the same point (s = 0, q̇ = 0): after 12 s the remaining
    // transient of either is below 1e-10 rad, and the equilibrium does not depend on the sampling
    // or on the observer (a static target is estimated exactly once the prior is forgotten).
    EXPECT_NEAR((final_q(r) - final_q(reference)).norm(), 0.0, 1e-9) << (sc->sensing ? "sampled" : "continuous");
    EXPECT_NEAR(std::abs(r.final_state[kDq1]) + std::abs(r.final_state[kDq2]), 0.0, 1e-9);
  }
}

TEST(ObservedSimulation, PredictedContinuousLoopBecomesTheKnownLoopOnAConstantVelocityTarget) {
  // A target moving at constant velocity for the whole run: the cv model is exact, its estimate
  // converges to the truth, and the estimated loop to the known loop's trajectory.
  Scenario known = gain_a();
  known.plant.target.kind = TargetMotionKind::line;
  known.plant.target.velocity = Vec2(0.0, 0.01);
  known.plant.target.interval = {0.0, 100.0};
  known.controller.target = known.plant.target;
  known.simulation.duration = 12.0;
  known.simulation.output_rate = 10;
  known.simulation.rtol = 1e-12;  // both runs integrated well below the 1e-9 compared
  known.simulation.atol = 1e-14;
  const SimulationResult reference = simulate(known, make_closed_loop(known));
  const Scenario sc = estimated(known, ImageSource::predicted);
  const SimulationResult r = simulate(sc, make_closed_loop(sc));
  ASSERT_EQ(reference.status, RunStatus::ok);
  ASSERT_EQ(r.status, RunStatus::ok);
  // The velocity error decays with the filter (time constant a few frames) and the loop's
  // response to it with the loop's slowest mode; after 12 s both are far below 1e-9.
  EXPECT_NEAR((final_q(r) - final_q(reference)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(r.final_state[kDq1] - reference.final_state[kDq1]) +
                  std::abs(r.final_state[kDq2] - reference.final_state[kDq2]),
              0.0, 1e-9);
  // The estimate itself: the last sample's ṗ̂_wo is the target's velocity.
  EXPECT_NEAR((r.samples.back().dp_wo_hat - Vec2(0.0, 0.01)).norm(), 0.0, 1e-9);
}

TEST(ObservedSimulation, NothingOfTheTargetsVelocityReachesTheTorqueBeforeTheSecondFrameArrives) {
  // The sine target of observer_sine_30hz and its mirror (amplitude negated) start at the same
  // point at full speed in opposite directions. Frame 0 (t = 0) measures the same point for both;
  // the velocity is first seen in frame 1, captured at 1/30 s and in use from 1/30 + 0.033 s. Until
  // then every causal controller must give the two runs the same torques: this is why the run's
  // ∫‖z‖² up to then is a floor no estimator can go under (docs/observer.md, "The sine's floor").
  Scenario plus = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/observer_sine_30hz.yaml");
  plus.simulation.duration = 0.2;
  Scenario minus = plus;
  minus.plant.target.amplitude = -plus.plant.target.amplitude;
  minus.controller.target = minus.plant.target;
  const SimulationResult a = simulate(plus, make_closed_loop(plus)), b = simulate(minus, make_closed_loop(minus));
  ASSERT_EQ(a.status, RunStatus::ok);
  ASSERT_EQ(b.status, RunStatus::ok);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  const double seen = 1.0 / 30 + 0.033;
  double before = 0, after = 0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const double d = (a.samples[i].tau - b.samples[i].tau).norm();
    // A sample at t holds the torque of the tick at or before t; the ticks are 1 ms apart.
    double& worst = a.samples[i].t < seen - 1e-9 ? before : after;
    worst = std::max(worst, d);
  }
  // The same arithmetic on the same numbers: bit for bit equal before, and a torque difference of
  // whole N m once the velocity is known (the feedforward of 0.063 m/s through K_o and K_p).
  EXPECT_EQ(before, 0.0);
  EXPECT_GT(after, 0.1);
  // The arm has not moved before then: with the same torques from rest, the response to the
  // target alone is what ∫‖z‖² holds up to there.
  for (const LoopSample& x : a.samples) {
    if (x.t < seen - 1e-9) {
      EXPECT_LT(x.dq.norm(), 1e-12) << x.t;
    }
  }
}

TEST(ObservedSimulation, ReportsTheObserversErrorsAndUpdates) {
  Scenario sc = estimated(gain_a(), ImageSource::predicted);
  sc.simulation.duration = 1.0;
  const SimulationResult r = simulate(sc, make_closed_loop(sc));
  ASSERT_TRUE(r.observer.has_value());
  EXPECT_EQ(r.observer->updates, 31u);  // frames j / 30 for j = 0 … 30 within [0, 1] s
  // The target starts at 0.05 m/s with the observer's prior at rest: the error energy is at
  // least that of the first frame interval, 0.05² · (1/30) m²/s, and the position error positive.
  EXPECT_GT(r.observer->velocity_error_energy, 0.05 * 0.05 / 30 * 0.5);
  EXPECT_GT(r.observer->max_position_error, 0.0);
  // Known and unknown loops have no observer.
  Scenario known = gain_a();
  known.simulation.duration = 0.1;
  EXPECT_FALSE(simulate(known, make_closed_loop(known)).observer.has_value());
}

}  // namespace
