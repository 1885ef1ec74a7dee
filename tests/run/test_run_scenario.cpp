// run_scenario: each scenario runs on the plant it names, and nothing else.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "visforce/config.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/run/run_scenario.hpp"

namespace {

using namespace visforce;

// Gain A for 0.2 s: long enough for a few hundred MuJoCo steps, short enough to be cheap.
Scenario gain_a(const std::string& plant) {
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml",
                            {"simulation.duration=0.2", "simulation.plant=" + plant});
}

TEST(RunScenario, TheAnalyticPlantIsTheClosedLoopIntegrated) {
  const Scenario sc = gain_a("analytic");
  const RunResult r = run_scenario(sc);
  // The same integration done by hand, through the sim layer alone.
  const SimulationResult direct = simulate(make_closed_loop(sc), initial_state(sc), sc.simulation);
  EXPECT_FALSE(r.analytic.has_value());
  EXPECT_EQ(r.simulation.steps, direct.steps);
  ASSERT_EQ(r.simulation.samples.size(), direct.samples.size());
  EXPECT_EQ(r.simulation.final_state, direct.final_state);
  EXPECT_FALSE(r.summary.contains("plant"));
  EXPECT_EQ(r.summary["steps"].get<std::uint64_t>(), direct.steps);
}

TEST(RunScenario, TheMujocoPlantIsMujoco) {
  if (!VISFORCE_HAS_MUJOCO) GTEST_SKIP() << "built without the mujoco layer (test_availability checks the refusal)";
  const Scenario sc = gain_a("mujoco");
  const RunResult r = run_scenario(sc);
  // MuJoCo takes one step per time step: 0.2 s / 1e-4 s, the output grid and the target's
  // breakpoints (none inside 0.2 s here) falling on whole steps.
  const auto expected_steps = static_cast<std::uint64_t>(std::llround(sc.simulation.duration / sc.mujoco.timestep));
  EXPECT_EQ(r.simulation.steps, expected_steps);
  EXPECT_EQ(r.summary["plant"], "mujoco");
  EXPECT_TRUE(r.summary.contains("comparison_with_analytic"));
  // The analytic run it is compared with is the analytic plant's own run of the same scenario.
  ASSERT_TRUE(r.analytic.has_value());
  const RunResult analytic = run_scenario(gain_a("analytic"));
  EXPECT_EQ(r.analytic->steps, analytic.simulation.steps);
  EXPECT_EQ(r.analytic->final_state, analytic.simulation.final_state);
  EXPECT_NE(r.simulation.steps, analytic.simulation.steps);
  // Both plants end near the same state (docs/mujoco-plant.md: |Δq| ~ 1e-5 rad on Gain A).
  ASSERT_EQ(r.simulation.samples.size(), analytic.simulation.samples.size());
  const Vec2 dq = r.simulation.samples.back().q - analytic.simulation.samples.back().q;
  EXPECT_LT(dq.cwiseAbs().maxCoeff(), 1e-3);
}

TEST(RunScenario, AWallTheMujocoPlantCannotBuildIsRefused) {
  if (!VISFORCE_HAS_MUJOCO) GTEST_SKIP() << "built without the mujoco layer (test_availability checks the refusal)";
  Scenario sc = gain_a("mujoco");
  sc.plant.wall.stiffness[1] = 100.0;  // a tangential stiffness: no frictionless contact gives it
  try {
    run_scenario(sc);
    FAIL() << "a MuJoCo wall with k_ey != 0 ran";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wall.stiffness[1]"), std::string::npos) << e.what();
  }
}

}  // namespace
