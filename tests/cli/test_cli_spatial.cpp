// A three-dimensional scenario through the real binary (docs/three-d.md): run writes its two files and
// gates on the run's status; validate names it; the commands that do not take one yet refuse it with
// exit 2, writing nothing.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"
#include "visforce/config.hpp"

namespace {

using namespace visforce::cli_test;

class CliSpatial : public CliTest {
 protected:
  void SetUp() override {
    if (!VISFORCE_HAS_URDF) GTEST_SKIP() << "a three-dimensional scenario needs the robot layer (VISFORCE_WITH_URDF)";
    CliTest::SetUp();
  }
};

TEST_F(CliSpatial, ThePandaScenarioIsShippedAndRuns) {
  ASSERT_EQ(shipped_scenarios(false, true), (std::vector<std::string>{"panda_wall"}));
  const CliResult r = run({"run", scenario_path("panda_wall"), "--set", "simulation.duration=1", "--out", "pw"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json s = Json::parse(read_text(work() / "pw" / "summary.json"));
  EXPECT_EQ(s.value("status", ""), "ok");
  EXPECT_EQ(s["final"]["s"].size(), 6u);
  EXPECT_EQ(s["arm"].value("dof", 0), 7);
  const std::string csv = read_text(work() / "pw" / "trajectory.csv");
  // 1 s at 200 Hz: 201 rows and the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 202);
  expect_no_temporary_files(work() / "pw");
}

TEST_F(CliSpatial, ALostContactIsExitThreeWithItsEvent) {
  // Pulled off the wall by a disturbance larger than the force: the unilateral contact opens.
  const CliResult r = run({"run", scenario_path("panda_wall"), "--set", "simulation.duration=1", "--set",
                           "disturbance={force: [-60, 0, 0], interval: [0.2, 0.6]}", "--out", "pw"});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("contact_lost: penetration n^T(p_w - p_t) = "), std::string::npos) << r.err;
  const Json s = Json::parse(read_text(work() / "pw" / "summary.json"));
  EXPECT_EQ(s.value("status", ""), "assumption_violated");
}

TEST_F(CliSpatial, ValidateNamesItAndTheOtherCommandsRefuseIt) {
  const CliResult v = run({"validate", scenario_path("panda_wall")});
  EXPECT_EQ(v.status, 0) << v.err;
  EXPECT_NE(v.out.find("valid (panda_wall, three-dimensional)"), std::string::npos) << v.out;
  const CliResult bad = run({"validate", scenario_path("panda_wall"), "--set", "task.wall.stiffness=-5"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("task.wall.stiffness = -5: must be > 0"), std::string::npos) << bad.err;
  for (const char* command : {"certify", "margins", "tune"}) {
    const CliResult r = run({command, scenario_path("panda_wall"), "--out", "x"});
    EXPECT_EQ(r.status, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find("task: a three-dimensional scenario"), std::string::npos) << command << ": " << r.err;
  }
  EXPECT_TRUE(listing().empty());
}

}  // namespace
