// Reading run folders back (load_run): the estimate's columns are found when trajectory.csv has
// them and absent otherwise, a file with only some of them is refused naming the others, and the
// controller's loop and image come from the resolved scenario.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "visforce/io/output.hpp"
#include "visforce/io/run_data.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace {

using namespace visforce;

// A run folder as `visforce run` writes it, of camera_30hz over 0.1 s with `overrides`.
std::filesystem::path write_run(const std::string& name, const std::vector<std::string>& overrides) {
  std::vector<std::string> sets = overrides;
  sets.push_back("simulation.duration=0.1");
  const Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/camera_30hz.yaml", sets);
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult r = simulate(sc, loop);
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::create_directories(dir);
  write_trajectory_csv(dir / "trajectory.csv", r);
  write_file_atomically(dir / "summary.json", run_summary(sc, loop, r).dump(2));
  return dir;
}

TEST(RunData, EstimateColumnsWhenTheRunHasThem) {
  const RunData run = load_run(write_run("estimated", {"controller.target_velocity=estimated", "controller.image=predicted"}));
  EXPECT_EQ(run.target_velocity, "estimated");
  EXPECT_EQ(run.image, "predicted");
  ASSERT_TRUE(run.estimate.has_value());
  const CsvTable& t = run.trajectory;
  EXPECT_EQ(t.header[run.estimate->xo_hat], "xo_hat");
  EXPECT_EQ(t.header[run.estimate->yo_hat], "yo_hat");
  EXPECT_EQ(t.header[run.estimate->vxo_hat], "vxo_hat");
  EXPECT_EQ(t.header[run.estimate->vyo_hat], "vyo_hat");
  // The first sample's estimate is frame 0's measurement, the exact target position (no camera
  // noise; the measurement model is the image model inverted, so equal to rounding: 1e-12 m).
  const auto xo = t.number(0, t.column("xo")), xo_hat = t.number(0, run.estimate->xo_hat);
  ASSERT_TRUE(xo && xo_hat);
  EXPECT_NEAR(*xo_hat, *xo, 1e-12);
}

TEST(RunData, NoEstimateForTheOtherLoops) {
  for (const char* loop : {"known", "unknown"}) {
    const RunData run = load_run(write_run(std::string("loop_") + loop, {std::string("controller.target_velocity=") + loop}));
    EXPECT_EQ(run.target_velocity, loop);
    EXPECT_EQ(run.image, "frame");  // not in the resolved scenario: the default
    EXPECT_FALSE(run.estimate.has_value()) << loop;
    EXPECT_FALSE(run.trajectory.find_column("xo_hat").has_value());
  }
}

TEST(RunData, IncompleteEstimateColumnsAreRefused) {
  const std::filesystem::path dir = write_run("incomplete", {"controller.target_velocity=estimated"});
  // Drop vxo_hat and vyo_hat, the last two cells of every line.
  std::ifstream in(dir / "trajectory.csv");
  std::string text, line;
  while (std::getline(in, line)) {
    for (int i = 0; i < 2; ++i) line.erase(line.rfind(','));
    text += line + "\n";
  }
  in.close();
  write_file_atomically(dir / "trajectory.csv", text);
  try {
    load_run(dir);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("trajectory.csv: the estimate's columns are incomplete (no vxo_hat, vyo_hat)"), std::string::npos)
        << what;
  }
}

// Found by fuzz/fuzz_run_folder.cpp (fuzz/regressions/run_folder/): a folder whose files are not as
// visforce wrote them is bad input (std::invalid_argument, exit 2), named, not an internal error.
TEST(RunData, RefusesFilesNotAsVisforceWroteThem) {
  const struct {
    const char* name;
    const char* summary;
    const char* trajectory;
    const char* expected;  // in the message
  } cases[] = {
      {"summary_an_array", "[]", "t\n0\n", "summary.json: not as visforce run writes it"},
      {"resolved_a_number", R"({"resolved_scenario": 3})", "t\n0\n", "summary.json: not as visforce run writes it"},
      {"loop_a_number", R"({"resolved_scenario": {"controller": {"target_velocity": 5}}})", "t\n0\n",
       "summary.json: not as visforce run writes it"},
      {"not_json", R"({"resolved_scenario": {)", "t\n0\n", "summary.json: [json.exception.parse_error"},
      {"row_short", R"({"resolved_scenario": {"controller": {}}})", "t,a\n0\n", "trajectory.csv: line 2 has 1 cells"},
      {"empty_csv", R"({"resolved_scenario": {"controller": {}}})", "", "trajectory.csv: empty"},
  };
  for (const auto& c : cases) {
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "refused" / c.name;
    std::filesystem::create_directories(dir);
    write_file_atomically(dir / "summary.json", c.summary);
    write_file_atomically(dir / "trajectory.csv", c.trajectory);
    try {
      load_run(dir);
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << c.name << ": " << e.what();
    }
  }
  CsvTable t;
  t.header = {"t"};
  EXPECT_THROW(t.column("xi1"), std::invalid_argument);
}

}  // namespace
