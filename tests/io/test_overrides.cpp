// --set KEY=VALUE overrides of a scenario, tested through load_scenario_text / load_scenario_file.
// The rejected forms are cases of the bad-input table in test_scenario.cpp.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/scenario_texts.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using visforce::load_scenario_file;
using visforce::load_scenario_text;
using visforce::Scenario;
using visforce::ScenarioError;
using namespace visforce::test;

// --- overrides -------------------------------------------------------------------------------

TEST(ScenarioOverrides, ReplaceAListAndAnElement) {
  const Scenario sc = load_scenario_text(kMinimal, {"controller.K_p=[5,2.5]", "arm.masses[1]=2"});
  EXPECT_EQ(sc.controller.K_p, visforce::Vec2(5.0, 2.5));
  EXPECT_EQ(sc.plant.arm.masses[0], 2.0);  // untouched element
  EXPECT_EQ(sc.plant.arm.masses[1], 2.0);
  // Overrides are applied before the defaults are derived: inertia follows the new mass.
  EXPECT_DOUBLE_EQ(sc.plant.arm.inertia[1], 2.0 * 0.2 * 0.2 / 12.0);
  EXPECT_EQ(sc.controller.arm.masses[1], 2.0);
}

TEST(ScenarioOverrides, CreateAnOptionalSection) {
  const Scenario base = load_scenario_text(kMinimal);
  ASSERT_FALSE(base.has_disturbance);
  const Scenario sc = load_scenario_text(kMinimal, {"disturbance.force=[1,0]"});
  EXPECT_TRUE(sc.has_disturbance);
  EXPECT_EQ(sc.plant.disturbance.force, visforce::Vec2(1.0, 0.0));
  EXPECT_EQ(sc.plant.disturbance.interval[1], 3.0);
  // A deeper new path: camera is absent from kMinimal.
  const Scenario cam = load_scenario_text(kMinimal, {"camera.image_size=[64,48]"});
  ASSERT_TRUE(cam.plant.camera.image_size.has_value());
  EXPECT_EQ((*cam.plant.camera.image_size)[1], 48.0);
}

TEST(ScenarioOverrides, DurationMovesTheDefaultInterval) {
  const Scenario sc = load_scenario_text(kMinimal, {"simulation.duration=1.5"});
  EXPECT_EQ(sc.simulation.duration, 1.5);
  EXPECT_EQ(sc.plant.target.interval[1], 1.5);
}

TEST(ScenarioOverrides, LaterOverrideWins) {
  const Scenario sc = load_scenario_text(kMinimal, {"controller.desired_force=5", "controller.desired_force=7"});
  EXPECT_EQ(sc.controller.desired_force, 7.0);
}

TEST(ScenarioOverrides, ScalarStringValuesAndEnums) {
  const Scenario sc = load_scenario_text(kMinimal, {"name=renamed", "wall.contact=unilateral", "simulation.integrator=rk4"});
  EXPECT_EQ(sc.name, "renamed");
  EXPECT_EQ(sc.plant.wall.contact, visforce::ContactModel::unilateral);
  EXPECT_EQ(sc.simulation.integrator, visforce::Integrator::rk4);
}

TEST(ScenarioOverrides, ApplyToFiles) {
  const std::string path = source_dir() + "/scenarios/paper_l2_gain_a.yaml";
  const Scenario file = load_scenario_file(path);
  const Scenario sc = load_scenario_file(path, {"controller.K_p=[5,2.5]", "simulation.duration=0.25"});
  EXPECT_EQ(file.controller.K_p, visforce::Vec2(80.0, 40.0));
  EXPECT_EQ(sc.controller.K_p, visforce::Vec2(5.0, 2.5));
  EXPECT_EQ(sc.simulation.duration, 0.25);
  EXPECT_EQ(sc.controller.K_xi, file.controller.K_xi);
}

TEST(ScenarioOverrides, BadValuesFailNamingTheKey) {
  // The same validation as the file: a value that is fine in type but breaks a rule, and errors
  // from several overrides reported together.
  const auto problems = problems_of(kMinimal, {"arm.masses[1]=-1", "controller.K_Fc=[1, .inf]", "wall.contact=sticky"});
  EXPECT_TRUE(has_problem(problems, "arm.masses[1] = -1", "must be > 0")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "controller.K_Fc[1] = .inf", "must be finite")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "wall.contact = sticky", "must be one of")) << joined(problems);
  EXPECT_EQ(problems.size(), 3u) << joined(problems);
}

TEST(ScenarioOverrides, OverridesOfSeveralBadPathsAreAllReported) {
  const auto problems = problems_of(kMinimal, {"arm.masses[7]=1", "a..b=1", "noequals"});
  EXPECT_TRUE(has_problem(problems, "--set arm.masses[7]", "no element 7")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "--set a..b", "not a key path")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "--set noequals", "KEY=VALUE")) << joined(problems);
  EXPECT_EQ(problems.size(), 3u) << joined(problems);
}

}  // namespace
