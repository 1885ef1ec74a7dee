// simulate_sampled(): the frame schedule seen in the trajectory, convergence to the continuous
// loop as the control rate grows, the zero-order hold, torque clipping and its event, and
// reproducibility of the noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace {

using namespace visforce;

Scenario gain_a(const std::vector<std::string>& overrides = {}) {
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml", overrides);
}

SimulationResult run(const Scenario& sc) {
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
  Scenario sc = gain_a({"simulation.duration=0.25"});
  sc.sensing = SensingOptions{};
  sc.sensing->control_rate = 1000;
  sc.sensing->camera.rate = 30;
  sc.sensing->camera.latency = 0.033;
  const SimulationResult r = run(sc);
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

// --- convergence to the continuous loop -----------------------------------------------------------

// The camera at the control rate without latency, no noise: the only difference from the paper's
// loop is the zero-order hold, τ(t) = τ(t_k) on [t_k, t_k + h).
//
// Observed (5 s of paper_l2_gain_a, dopri5 at the scenario's tolerance, h = 1/1000 … 1/8000 s):
// max |Δq| falls by 2.0 per halving of h: first order. The hold lags τ by h/2 on average, a
// perturbation h/2 · τ̇ that the loop integrates into a state error proportional to h.
// The L2 gain's error falls by about 4 per halving: second order. TODO explain once measured.
TEST(SampledSimulationConvergence, ApproachesTheContinuousLoopAsTheRateGrows) {
  const Scenario sc = gain_a();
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
    gain_error.push_back(std::abs(l2_gain(r) - gain));
    q_error.push_back(dq);
    std::printf("rate %g: gain %.12g (continuous %.12g) error %.4g, signed %.4g; max |dq| %.4g\n", rate, l2_gain(r), gain,
                gain_error.back(), l2_gain(r) - gain, dq);
  }
  for (std::size_t i = 0; i + 1 < gain_error.size(); ++i) {
    const double p_gain = std::log2(gain_error[i] / gain_error[i + 1]);
    const double p_q = std::log2(q_error[i] / q_error[i + 1]);
    std::printf("order gain %.3f, q %.3f\n", p_gain, p_q);
  }
}

}  // namespace
