// The sampled loop (`sensing`) on the MuJoCo plant: both plants agree on the sampled L2-gain run,
// the time step must divide the control period, frames are captured at the first MuJoCo step at or
// after their time, the torque is held on the tick grid, and the estimated loop's observer gets
// each frame's measurement.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "visforce/io/scenario_file.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/monitor.hpp"

namespace {

using namespace visforce;

std::string sampled_scenario_path(const std::string& name) { return VISFORCE_SOURCE_DIR "/scenarios/" + name + ".yaml"; }

// paper_l2_gain_a with a 1 kHz controller and a 30 Hz camera of the given latency, on MuJoCo.
Scenario camera_30hz(const std::string& latency, std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {"simulation.plant=mujoco", "sensing.control_rate=1000", "sensing.camera.rate=30",
                                   "sensing.camera.latency=" + latency};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_scenario_file(sampled_scenario_path("paper_l2_gain_a"), sets);
}

double l2_gain(const SimulationResult& r) { return std::sqrt(r.final_state[kZEnergy] / r.final_state[kWEnergy]); }

// --- both plants ---------------------------------------------------------------------------------

struct SampledCase {
  const char* latency;
  // Bounds on the differences between the plants (justified at the instantiation below).
  double gain_rel;  // |gain_mj − gain_an| / gain_an
  double max_dq;    // [rad]
};

class SampledOnBothPlants : public ::testing::TestWithParam<SampledCase> {};

TEST_P(SampledOnBothPlants, AgreeOnTheL2Gain) {
  const SampledCase& c = GetParam();
  const Scenario sc = camera_30hz(c.latency);
  const MujocoRun run = run_on_mujoco(sc);
  const SimulationResult &mj = run.result, &an = run.analytic;
  ASSERT_EQ(mj.status, RunStatus::ok);
  ASSERT_EQ(an.status, RunStatus::ok);
  // The comparison run is the sampled one: both report the same schedule.
  ASSERT_TRUE(mj.sensing.has_value());
  ASSERT_TRUE(an.sensing.has_value());
  EXPECT_EQ(mj.sensing->ticks, 5001u);  // t_k = 0, 1 ms, …, 5 s
  EXPECT_EQ(mj.sensing->ticks, an.sensing->ticks);
  EXPECT_EQ(mj.sensing->frames_captured, an.sensing->frames_captured);
  EXPECT_EQ(mj.sensing->frames_used, an.sensing->frames_used);
  ASSERT_EQ(mj.samples.size(), an.samples.size());

  const double g_mj = l2_gain(mj), g_an = l2_gain(an);
  EXPECT_NEAR(g_mj, g_an, c.gain_rel * g_an) << "MuJoCo " << g_mj << ", analytic " << g_an;
  const PlantDifference dif = compare_runs(mj, an);
  EXPECT_LT(dif.max_abs_dq, c.max_dq);

  const auto& sensing = run.summary.at("sensing");
  EXPECT_EQ(sensing.at("frame_capture"), "first MuJoCo step at or after t_j");
  EXPECT_EQ(sensing.at("ticks").get<std::uint64_t>(), mj.sensing->ticks);
  EXPECT_DOUBLE_EQ(run.summary.at("empirical_l2_gain").get<double>(), g_mj);
  EXPECT_DOUBLE_EQ(run.summary.at("comparison_with_analytic").at("max_abs_dq").get<double>(), dif.max_abs_dq);
  std::cout << "latency " << c.latency << " s: L2 gain " << g_mj << " (MuJoCo), " << g_an
            << " (analytic); max |dq| = " << dif.max_abs_dq << " rad\n";
}

// Both plants hold the same 1 kHz torque and see the same frames; what differs:
// - MuJoCo's contact departs from the spring k_ex · pen in motion (docs/mujoco-plant.md), and its
//   semi-implicit Euler at h = 1e-4 s integrates the held torque to first order in h. In the
//   continuous run these two alone move the L2 gain by 1.4 % (0.3377 against 0.3329) and q by
//   max |Δq| = 1e-5 rad; the sampled run's ∫‖z‖² is 30 times larger, so their share of it is smaller.
// - Frames at the first step at or after t_j: up to h late (frame 1 at 0.0334 s, not 1/30 s).
//   The analytic plant with 0.1 ms of latency, the same lateness, moves the gain by 0.08 %.
// The bounds must stay below what a schedule error gives. One control period more of latency on the
// analytic plant moves the gain by 7 % and q by 1.3e-4 rad without latency, by 5 % and 0.02 rad
// at 33 ms. So: 2 % and 3e-5 rad without latency; at 33 ms, where the loop is near its stability
// limit (50 ms diverges) and amplifies every difference, 4 % and 3e-3 rad.
INSTANTIATE_TEST_SUITE_P(Paper, SampledOnBothPlants,
                         ::testing::Values(SampledCase{"0", 0.02, 3e-5}, SampledCase{"0.033", 0.04, 3e-3}),
                         [](const auto& info) { return info.index == 0 ? std::string("NoLatency") : "Latency33ms"; });

// The estimated loop with the predicted image on scenarios/camera_30hz.yaml (1 kHz, 30 Hz, 33 ms):
// the MuJoCo plant's frames carry the encoders at capture, so its observer sees the target as the
// analytic plant's does, and the two runs agree.
TEST(MujocoSampledObserver, EstimatedPredictedAgreesWithTheAnalyticPlant) {
  const Scenario sc = load_scenario_file(sampled_scenario_path("camera_30hz"), {"simulation.plant=mujoco",
                                                                        "controller.target_velocity=estimated",
                                                                        "controller.image=predicted"});
  const MujocoRun run = run_on_mujoco(sc);
  const SimulationResult &mj = run.result, &an = run.analytic;
  ASSERT_EQ(mj.status, RunStatus::ok);
  ASSERT_EQ(an.status, RunStatus::ok);
  ASSERT_TRUE(mj.observer.has_value());
  ASSERT_TRUE(an.observer.has_value());
  // The same frames arrive by the same ticks on both plants.
  EXPECT_EQ(mj.observer->updates, an.observer->updates);
  EXPECT_EQ(mj.sensing->frames_used, an.sensing->frames_used);
  ASSERT_EQ(mj.samples.size(), an.samples.size());

  // The differences of the plants are those of SampledOnBothPlants: the contact's softness and
  // Euler under the held torque (1.4 % of the continuous run's gain) and frames captured up to one
  // step h late. The estimated loop with the prediction takes the latency out of the feedback and
  // is far from its stability limit (unlike the 33 ms frame loop, 4 % there), so it amplifies
  // neither: the bound of the well-damped case, 2 %. A frame without the encoders' measurement
  // (p_wo = 0) or a capture a frame off changes the gain many times over.
  const double g_mj = l2_gain(mj), g_an = l2_gain(an);
  EXPECT_NEAR(g_mj, g_an, 0.02 * g_an) << "MuJoCo " << g_mj << ", analytic " << g_an;
  // Each late frame misplaces the target by at most |ṗ_wo| h = 5e-6 m, 0.15 % of the 1.7 mm it
  // moves per frame, so the velocity estimate is off by about that fraction and its squared error
  // by twice it: 1 % of ∫‖ṗ_wo − ṗ̂_wo‖² leaves a factor 3.
  EXPECT_NEAR(mj.observer->velocity_error_energy, an.observer->velocity_error_energy,
              0.01 * an.observer->velocity_error_energy);
  // The largest position error is the prior's: p̂ stays at frame 0's exact position (zero velocity)
  // until frame 1 arrives at 1/30 s + 33 ms = 66.3 ms, first used by the tick at 67 ms, while the
  // target moves at 0.05 m/s along Y_w: 0.05 · 0.066 m at the sample of 66 ms, to rounding.
  EXPECT_NEAR(mj.observer->max_position_error, 0.05 * 0.066, 1e-12);
  EXPECT_NEAR(an.observer->max_position_error, 0.05 * 0.066, 1e-12);

  const auto& obs = run.summary.at("observer");
  EXPECT_EQ(obs.at("updates").get<std::uint64_t>(), mj.observer->updates);
  EXPECT_EQ(obs.at("velocity_error_energy").get<double>(), mj.observer->velocity_error_energy);
  const auto& cmp = run.summary.at("comparison_with_analytic");
  EXPECT_EQ(cmp.at("analytic_observer").at("velocity_error_energy").get<double>(),
            an.observer->velocity_error_energy);
  EXPECT_EQ(cmp.at("max_dp_wo_hat").get<double>(), compare_runs(mj, an).max_dp_wo_hat);
  std::cout << "estimated + predicted: L2 gain " << g_mj << " (MuJoCo), " << g_an << " (analytic); "
            << "velocity error energy " << mj.observer->velocity_error_energy << ", "
            << an.observer->velocity_error_energy << " m^2/s; max |dp_wo_hat| " << compare_runs(mj, an).max_dp_wo_hat
            << " m\n";
}

// --- the time step -------------------------------------------------------------------------------

std::string problems(const std::vector<std::string>& sets) {
  try {
    load_scenario_file(sampled_scenario_path("paper_l2_gain_a"), sets);
  } catch (const ScenarioError& e) {
    std::string all;
    for (const auto& p : e.problems()) all += p + "\n";
    return all;
  }
  return {};
}

TEST(MujocoSampledScenario, TimeStepMustDivideTheControlPeriod) {
  // 3e-4 s: 1 ms is 3.33 steps.
  EXPECT_NE(problems({"simulation.plant=mujoco", "sensing.control_rate=1000", "simulation.mujoco_timestep=3e-4"})
                .find("simulation.mujoco_timestep = 3e-04: must divide the control period 1/sensing.control_rate = "
                      "0.001 s"),
            std::string::npos);
  // Longer than the period: no whole number of steps per tick either.
  EXPECT_NE(problems({"simulation.plant=mujoco", "sensing.control_rate=1000", "simulation.mujoco_timestep=2e-3"})
                .find("simulation.mujoco_timestep = 0.002: must divide"),
            std::string::npos);
  // Whole numbers of steps: 4, 1, and 3 with h = 1 ms / 3 rounded to a double.
  EXPECT_EQ(problems({"simulation.plant=mujoco", "sensing.control_rate=1000", "simulation.mujoco_timestep=2.5e-4"}), "");
  EXPECT_EQ(problems({"simulation.plant=mujoco", "sensing.control_rate=1000", "simulation.mujoco_timestep=1e-3"}), "");
  EXPECT_EQ(problems({"simulation.plant=mujoco", "sensing.control_rate=1000",
                      "simulation.mujoco_timestep=0.0003333333333333333"}),
            "");
  // The rule is the MuJoCo plant's: the analytic plant and the continuous loop ignore the step.
  EXPECT_EQ(problems({"sensing.control_rate=1000", "simulation.mujoco_timestep=3e-4"}), "");
  EXPECT_EQ(problems({"simulation.plant=mujoco", "simulation.mujoco_timestep=3e-4"}), "");
  // The command line refuses it with exit 2.
  const int rc = std::system((std::string(VISFORCE_CLI) + " run " + sampled_scenario_path("paper_l2_gain_a") +
                              " --set simulation.plant=mujoco --set sensing.control_rate=1000"
                              " --set simulation.mujoco_timestep=3e-4 --out /dev/null/none > /dev/null 2>&1")
                                 .c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
}

// --- the schedule on MuJoCo ------------------------------------------------------------------------

// h = 2.5e-4 s: 1/30 s is 133.3 steps, so frame j is captured at ⌈t_j / h⌉ · h (frame 1 at
// 0.0335 s), except where t_j is a multiple of h (frame 3 at 0.1 s). With no latency the first tick
// at or after t_j (t_k = ⌈1000 t_j⌉ ms) uses it: its s_used[1] = c_{j,y} − c_dy is the true s2 at
// the capture step, from the same formula (7) on the same MuJoCo state, so equal to rounding
// (1e-9 px). The steps before and after differ by more than 1e-6 px (the image moves with the
// target's 0.05 m/s), so a capture one step off fails.
TEST(MujocoSampledSchedule, FramesAreCapturedAtTheFirstStepAtOrAfterTheirTime) {
  const double h = 2.5e-4;
  const Scenario sc = camera_30hz("0", {"simulation.mujoco_timestep=2.5e-4", "simulation.output_rate=4000",
                                        "simulation.duration=0.35"});
  const SimulationResult r = simulate_mujoco(sc);
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_EQ(r.samples.size(), 1401u);  // one per step: sample i at i · h
  auto at = [&](double t) -> const LoopSample& {
    const auto i = static_cast<std::size_t>(std::llround(t / h));
    EXPECT_NEAR(r.samples[i].t, t, 1e-12);
    return r.samples[i];
  };
  for (int j = 1; j <= 10; ++j) {
    const double t_j = j / 30.0;
    const double t_capture = std::ceil(t_j / h - 1e-6) * h;
    const double t_tick = std::ceil(t_j * 1000.0 - 1e-6) / 1000.0;
    const LoopSample& tick = at(t_tick);
    EXPECT_NEAR(tick.frame_age, t_tick - t_j, 1e-12) << "frame " << j;  // time-stamped t_j, not the step's time
    EXPECT_NEAR(tick.s_used[1], at(t_capture).s[1], 1e-9) << "frame " << j;
    EXPECT_GT(std::abs(tick.s_used[1] - at(t_capture - h).s[1]), 1e-6) << "frame " << j;
    EXPECT_GT(std::abs(tick.s_used[1] - at(t_capture + h).s[1]), 1e-6) << "frame " << j;
  }
  ASSERT_TRUE(r.sensing.has_value());
  EXPECT_EQ(r.sensing->frames_captured, 11u);  // t_j = 0 … 1/3 s
}

// The torque column holds on [t_k, t_{k+1}): equal at every sample of a tick interval to the one
// at its tick, bit for bit, and it changes at (nearly) every tick, since the arm moves. At 10 kHz
// a sample falls on every step, so a tick one step off the grid would show; at 3 kHz the samples
// fall between steps, and the steps shortened to reach them must leave the ticks on the grid.
class MujocoSampledHold : public ::testing::TestWithParam<const char*> {};

TEST_P(MujocoSampledHold, TorqueIsPiecewiseConstantOnTheTickGrid) {
  const Scenario sc = camera_30hz("0.033", {std::string("simulation.output_rate=") + GetParam(),
                                            "simulation.duration=0.2"});
  const SimulationResult r = simulate_mujoco(sc);
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_EQ(r.samples.size(), output_sample_count(sc.simulation));
  std::size_t changes = 0, ticks = 0;
  const LoopSample* held = nullptr;
  for (const LoopSample& s : r.samples) {
    // 1e-9 s: the schedule's tolerance; sample times are i / rate, within rounding of the tick.
    const double k = std::round(s.t * 1000.0);
    const bool on_tick = std::abs(s.t - k / 1000.0) < 1e-9;
    if (on_tick) {
      if (held && held->tau != s.tau) ++changes;
      held = &s;
      ++ticks;
      continue;
    }
    ASSERT_NE(held, nullptr);
    EXPECT_EQ(s.tau, held->tau) << "t = " << s.t;
    EXPECT_EQ(s.s_used, held->s_used) << "t = " << s.t;
    EXPECT_EQ(s.frame_age, held->frame_age) << "t = " << s.t;
  }
  EXPECT_EQ(ticks, 201u);
  // 0.9: the arm is moving under a moving target throughout; a held value would show as no change.
  EXPECT_GT(changes, 0.9 * (ticks - 1));
}

INSTANTIATE_TEST_SUITE_P(OutputRates, MujocoSampledHold, ::testing::Values("10000", "3000"),
                         [](const auto& info) { return std::string("At") + info.param + "Hz"; });

// 50 ms of latency destabilises the 30 Hz loop on the analytic plant; on MuJoCo too, and the run
// stops with `diverged` before any non-finite value reaches the samples.
TEST(MujocoSampledDivergence, LongLatencyDiverges) {
  const Scenario sc = camera_30hz("0.05");
  const SimulationResult r = simulate_mujoco(sc);
  EXPECT_EQ(r.status, RunStatus::failed);
  bool diverged = false;
  for (const Event& e : r.events) diverged = diverged || e.kind == EventKind::diverged;
  EXPECT_TRUE(diverged);
  for (const LoopSample& s : r.samples) ASSERT_TRUE(sample_finite(s)) << "t = " << s.t;
}

}  // namespace
