// simulate_sampled(): the frame schedule seen in the trajectory, convergence to the continuous
// loop as the control rate grows, the zero-order hold, torque clipping and its event, stale
// frames and their event, and reproducibility of the noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace {

using namespace visforce;

Scenario gain_a_with(const std::vector<std::string>& overrides = {}) {
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml", overrides);
}

SimulationResult run_sampled(const Scenario& sc) {
  return simulate_sampled(make_closed_loop(sc), initial_state(sc), sc.simulation, *sc.sensing);
}

double l2_gain(const SimulationResult& r) { return std::sqrt(r.final_state[kZEnergy] / r.final_state[kWEnergy]); }

std::size_t count_events(const SimulationResult& r, EventKind kind) {
  return static_cast<std::size_t>(
      std::count_if(r.events.begin(), r.events.end(), [&](const Event& e) { return e.kind == kind; }));
}

// --- the frame schedule in the trajectory --------------------------------------------------------

// 1000 Hz / 30 Hz / 0.033 s as in test_sampled_controller.cpp: the sample at t = k / 1000 s is at
// tick k, whose frame is the largest j with 1000 j + 990 <= 30 k (in units of 1/30000 s), frame 0
// before any has arrived; its frame_age is (30 k − 1000 j) / 30000 s.
TEST(SampledSimulationSchedule, FrameAgeColumnMatchesTheIntegerTable) {
  Scenario sc = gain_a_with({"simulation.duration=0.25"});
  sc.sensing = SensingOptions{};
  sc.sensing->control_rate = 1000;
  sc.sensing->camera.rate = 30;
  sc.sensing->camera.latency = 0.033;
  const SimulationResult r = run_sampled(sc);
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_GE(r.samples.size(), 200u);
  for (std::uint64_t k = 0; k < 200; ++k) {
    std::uint64_t j = 0;
    while (1000 * (j + 1) + 990 <= 30 * k) ++j;
    const LoopSample& s = r.samples[k];
    EXPECT_EQ(s.t, static_cast<double>(k) / 1000.0);
    // Two quotients, each rounded once: a few 1e-17 s apart from the exact age.
    EXPECT_NEAR(s.frame_age, static_cast<double>(30 * k - 1000 * j) / 30000.0, 1e-15) << "tick " << k;
  }
  ASSERT_TRUE(r.sensing.has_value());
  EXPECT_EQ(r.sensing->ticks, 251u);            // t_k = 0 … 0.25 s
  EXPECT_EQ(r.sensing->frames_captured, 8u);    // t_j = j / 30 <= 0.25 s: j = 0 … 7
  EXPECT_EQ(r.sensing->frames_lost, 0u);
  EXPECT_EQ(r.sensing->frames_used, 7u);        // frame 6 arrives at 0.233 s, frame 7 at 0.2663 s
}

// A duration just below a capture time: 4/15 s − 1e-9 s, where duration · rate rounds below 4 but
// 4/15 <= duration + 1e-9 s in floating point, so the driver captures frame 4 at the end. The
// frames reserved for the run must count it (it once had no room, and the run never ended).
TEST(SampledSimulationSchedule, LastCaptureWithinTheToleranceOfTheEnd) {
  const double duration = 4.0 / 15.0 - 1e-9;
  Scenario sc = gain_a_with();
  sc.simulation.duration = duration;
  sc.sensing = SensingOptions{};
  sc.sensing->camera.rate = 15;
  const SimulationResult r = run_sampled(sc);
  ASSERT_EQ(r.status, RunStatus::ok);
  std::uint64_t due = 0;
  while (static_cast<double>(due) / 15.0 <= duration + kScheduleTolerance) ++due;
  ASSERT_TRUE(r.sensing.has_value());
  EXPECT_EQ(r.sensing->frames_captured, due);
}

// --- convergence to the continuous loop -----------------------------------------------------------

// The camera at the control rate without latency, no noise: the only difference from the paper's
// loop is the zero-order hold, τ(t) = τ(t_k) on [t_k, t_k + h). Measured on 5 s of paper_l2_gain_a
// at h = 1/1000 … 1/8000 s, against simulate() on the same 1 kHz output grid:
//
// - max |Δq| = 2.57e-5, 1.30e-5, 6.51e-6, 3.26e-6 rad: first order (observed 0.99, 1.00, 1.00). The
//   hold lags the torque by h/2 on average, a perturbation −(h/2) τ̇ that the loop integrates into a
//   state error proportional to h.
// - the L2 gain's error = 0.0158, 0.0039, 9.2e-4, 2.1e-4 (the sampled gain always larger): second
//   order (observed 2.03, 2.07, 2.15), although z itself is off by O(h) (max |Δz| 0.064 … 0.0047,
//   halving with h). Exactly, ∫‖z_h‖² − ∫‖z‖² = 2∫ z·Δz + ∫‖Δz‖². Δz lives in ξ, in the fast
//   transients of the ξ loop (K_ξ = 5 N m s against link inertias of 0.0075 kg m²) just after the target starts
//   and stops (t = 0 and 2 s: 95 % of the difference comes from 50 ms after each), where the
//   continuous loop's z is nearly orthogonal to it: measured at 16 kHz output, the first-order cross
//   term 2∫ z·Δz is −1.1e-6 at 1 kHz (halving with h, about −1.1e-3 · h), the second-order ∫‖Δz‖²
//   is 5.5e-5 (about 55 · h²), 50 times larger. The two are equal near h = 2e-5 s: only above
//   50 kHz would the gain's error turn first order. The small negative cross term is why the
//   observed order creeps above 2 as h falls.
//
// The bands: ±0.2 about 1 for q (the higher-order terms move the observed order by 0.01 here) and
// [1.8, 2.4] for the gain (the cross term and the curvature of √ move it by up to 0.15).
TEST(SampledSimulationConvergence, ApproachesTheContinuousLoopAsTheRateGrows) {
  const Scenario sc = gain_a_with();
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult continuous = simulate(loop, initial_state(sc), sc.simulation);
  ASSERT_EQ(continuous.status, RunStatus::ok);
  const double gain = l2_gain(continuous);
  std::vector<double> gain_error, q_error;
  for (double rate : {1000.0, 2000.0, 4000.0, 8000.0}) {
    SensingOptions o;
    o.control_rate = rate;
    o.camera.rate = rate;
    const SimulationResult r = simulate_sampled(loop, initial_state(sc), sc.simulation, o);
    ASSERT_EQ(r.status, RunStatus::ok) << rate;
    ASSERT_EQ(r.samples.size(), continuous.samples.size());
    double dq = 0;
    for (std::size_t k = 0; k < r.samples.size(); ++k) {
      dq = std::max(dq, (r.samples[k].q - continuous.samples[k].q).cwiseAbs().maxCoeff());
    }
    EXPECT_GT(l2_gain(r), gain) << rate << " Hz";
    gain_error.push_back(std::abs(l2_gain(r) - gain));
    q_error.push_back(dq);
  }
  for (std::size_t i = 0; i + 1 < gain_error.size(); ++i) {
    const double p_gain = std::log2(gain_error[i] / gain_error[i + 1]);
    const double p_q = std::log2(q_error[i] / q_error[i + 1]);
    EXPECT_NEAR(p_q, 1.0, 0.2) << "max |Δq|, halving " << i;
    EXPECT_GE(p_gain, 1.8) << "L2 gain, halving " << i;
    EXPECT_LE(p_gain, 2.4) << "L2 gain, halving " << i;
  }
  // 8 kHz: within 0.1 % of the continuous gain, 3e-6 rad of its path (a tenth of a millidegree).
  EXPECT_LT(gain_error.back(), 1e-3 * gain);
  EXPECT_LT(q_error.back(), 1e-5);
}

// --- the zero-order hold ----------------------------------------------------------------------

// The plant stopped by an arm inertia of 10⁹ kg m² (the controller keeps the true model, so its
// torques stay those of paper_l2_gain_a, tens of N m, and q̈ ~ 1e-8 rad/s²); the target still
// moves, so τ changes from tick to tick. 100 Hz ticks, 1 kHz samples: the tau column is constant
// on each [t_k, t_{k+1}) and equals, at t_k, the continuous law at the state of t_k (the camera at
// the control rate without latency sees exactly that state).
TEST(SampledSimulationHold, TorqueIsPiecewiseConstantOnTheTickGrid) {
  const Scenario sc = gain_a_with({"simulation.duration=0.5"});
  PlantParameters heavy = sc.plant;
  heavy.arm.inertia = {1e9, 1e9};
  const ClosedLoop loop(Plant(heavy), PassivityController(sc.controller), sc.weights);
  SensingOptions o;
  o.control_rate = 100;
  o.camera.rate = 100;
  const SimulationResult r = simulate_sampled(loop, initial_state(sc), sc.simulation, o);
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_EQ(r.samples.size(), 501u);
  EXPECT_LT((r.samples.back().q - sc.q0).cwiseAbs().maxCoeff(), 1e-6);  // stopped
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const LoopSample& s = r.samples[k];
    const LoopSample& tick = r.samples[k - k % 10];  // the sample at the last t_i <= t
    if (k % 10 != 0) {
      EXPECT_EQ(s.tau, tick.tau) << "sample " << k << " between ticks";
      continue;
    }
    const LoopState x{s.q[0], s.q[1], s.dq[0], s.dq[1], 0, 0, 0};
    LoopSample continuous;
    loop.evaluate(s.t, x, continuous);
    // The tick forms c_y from its frame, the continuous law from the same f and θ: roundings only.
    EXPECT_NEAR(s.tau[0], continuous.tau[0], 1e-9 * (1 + std::abs(continuous.tau[0]))) << "tick at sample " << k;
    EXPECT_NEAR(s.tau[1], continuous.tau[1], 1e-9 * (1 + std::abs(continuous.tau[1]))) << "tick at sample " << k;
    if (k > 0) {
      EXPECT_NE(s.tau, r.samples[k - 1].tau) << "tick at sample " << k << " left τ unchanged";
    }
  }
}

// --- clipping ------------------------------------------------------------------------------------

// Limits of 1 N m, below the 5.4 N m (l_1 · 18 N) that −J_pᵀ F needs against the wall at tick 0:
// tick 0 clips. With one tick per sample (1 kHz), the clipped ticks are the samples whose torque
// sits exactly on a limit (an unclipped τ equal to ±1 to the last bit aside); none exceeds it; and
// torque_saturated is noted once, at t = 0.
TEST(SampledSimulationClipping, TorqueLimitClipsAndIsReported) {
  Scenario sc = gain_a_with({"simulation.duration=0.3"});
  sc.sensing = SensingOptions{};
  sc.sensing->control_rate = 1000;
  sc.sensing->camera.rate = 1000;
  sc.sensing->torque_limit = Vec2(1.0, 1.0);
  const SimulationResult r = run_sampled(sc);
  ASSERT_FALSE(r.samples.empty());
  std::uint64_t on_limit = 0;
  for (const LoopSample& s : r.samples) {
    EXPECT_LE(s.tau.cwiseAbs().maxCoeff(), 1.0) << s.t;
    on_limit += s.tau.cwiseAbs().maxCoeff() == 1.0;
  }
  ASSERT_TRUE(r.sensing.has_value());
  EXPECT_EQ(r.sensing->saturated_ticks, on_limit);
  EXPECT_EQ(r.samples.front().tau[0], 1.0);
  ASSERT_EQ(count_events(r, EventKind::torque_saturated), 1u);
  const Event& e = *std::find_if(r.events.begin(), r.events.end(),
                                 [](const Event& ev) { return ev.kind == EventKind::torque_saturated; });
  EXPECT_EQ(e.t, 0.0);
  EXPECT_NE(e.detail.find("(1, 1)"), std::string::npos) << e.detail;
}

// --- stale frames -------------------------------------------------------------------------------

// Dropouts of 0.7 at 30 Hz leave the controller on old frames: camera_stale is noted at each tick
// where the frame in use becomes older than 3 periods + the latency (0.1 s here) after a tick where
// it was not. One tick per sample (1 kHz), so each event's sample shows the transition.
TEST(SampledSimulationStale, CameraStaleWhenTheFrameInUseGetsTooOld) {
  Scenario sc = gain_a_with({"simulation.duration=2"});
  sc.sensing = SensingOptions{};
  sc.sensing->camera.dropout = 0.7;
  sc.sensing->seed = 3;
  const SimulationResult r = run_sampled(sc);
  ASSERT_NE(r.status, RunStatus::failed);  // finished; the events are reported as assumptions broken
  const double limit = 3.0 / 30.0 + kScheduleTolerance;
  std::size_t starts = 0;
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    starts += r.samples[k].frame_age > limit && r.samples[k - 1].frame_age <= limit;
  }
  EXPECT_GT(starts, 0u);
  EXPECT_EQ(count_events(r, EventKind::camera_stale), starts);
  for (const Event& e : r.events) {
    if (e.kind != EventKind::camera_stale) continue;
    const auto k = static_cast<std::size_t>(std::lround(e.t * 1000));
    ASSERT_LT(k, r.samples.size());
    EXPECT_GT(r.samples[k].frame_age, limit) << e.t;
    EXPECT_LE(r.samples[k - 1].frame_age, limit) << e.t;
  }
}

// --- reproducibility ----------------------------------------------------------------------------

TEST(SampledSimulationNoise, SameSeedSameBytesOtherSeedOtherBytes) {
  const auto csv = [](std::uint64_t seed) {
    Scenario sc = gain_a_with({"simulation.duration=1"});
    sc.sensing = SensingOptions{};
    sc.sensing->camera.noise = 0.5;
    sc.sensing->camera.dropout = 0.2;
    sc.sensing->force_sensor.noise = 0.1;
    sc.sensing->seed = seed;
    const SimulationResult r = run_sampled(sc);
    EXPECT_EQ(r.status, RunStatus::ok);
    return trajectory_csv(r);
  };
  const std::string a = csv(11);
  EXPECT_EQ(a, csv(11));
  EXPECT_NE(a, csv(12));
  EXPECT_NE(a.find("s1_used,s2_used,frame_age"), std::string::npos);
}

}  // namespace

// --- the continuous estimated loop's velocity error ----------------------------------------------

TEST(ObservedSimulation, VelocityErrorEnergySplitsIntoItsComponents) {
  // A sine target along X_w and Y_w: ∫(ẏ_wo − ẏ̂_wo)² and the rest, ∫(ẋ_wo − ẋ̂_wo)², against the
  // trapezoidal rule over the 10 kHz output samples. The estimate jumps at each of the 60 frames, so
  // the rule is off by about h · rate ≈ 3e-3 of each integral: 1e-2.
  Scenario sc = gain_a_with({"controller.target_velocity=estimated", "simulation.duration=2",
                        "simulation.output_rate=10000"});
  sc.plant.target = TargetMotion{};
  sc.plant.target.kind = TargetMotionKind::sine;
  sc.plant.target.position = Vec2(0.3, 0.3);
  sc.plant.target.amplitude = Vec2(0.01, 0.02);
  sc.plant.target.frequency = 0.5;
  const SimulationResult r = simulate_observed(make_closed_loop(sc), initial_state(sc), sc.simulation);
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_TRUE(r.observer.has_value());
  double x = 0, y = 0;
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    const LoopSample& a = r.samples[k - 1];
    const LoopSample& b = r.samples[k];
    const Vec2 ea = a.dp_wo - a.dp_wo_hat, eb = b.dp_wo - b.dp_wo_hat;
    x += 0.5 * (b.t - a.t) * (ea[0] * ea[0] + eb[0] * eb[0]);
    y += 0.5 * (b.t - a.t) * (ea[1] * ea[1] + eb[1] * eb[1]);
  }
  const ObserverReport& o = *r.observer;
  EXPECT_NEAR(o.velocity_error_energy_y, y, 1e-2 * y);
  EXPECT_NEAR(o.velocity_error_energy - o.velocity_error_energy_y, x, 1e-2 * x);
  EXPECT_GT(x, 0.1 * y);  // both components carry error
}
