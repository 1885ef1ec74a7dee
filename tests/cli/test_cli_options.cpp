// The options every command shares, through the real binary: `--set` before and after the
// scenario's path, one KEY=VALUE per occurrence.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"

namespace {

using namespace visforce::cli_test;
namespace fs = std::filesystem;

// Data rows of a CSV file (its lines without the header and the empty string after the last newline).
std::size_t data_rows(const fs::path& csv) {
  const auto lines = split(read_text(csv), '\n');
  return lines.size() < 2 ? 0 : lines.size() - 2;
}

// 0.1 s at 50 Hz: 6 samples, t = 0, 0.02, …, 0.1; the shipped scenario has 1001 or more.
TEST_F(CliTest, SetWorksBeforeAndAfterTheScenarioForRun) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"run", "--set", "simulation.duration=0.1", "--set", "simulation.output_rate=50", scenario_path("paper_stability"), "--out", "before"},
           {"run", scenario_path("paper_stability"), "--set", "simulation.duration=0.1", "--set", "simulation.output_rate=50", "--out", "after"},
           {"run", "--set", "simulation.duration=0.1", scenario_path("paper_stability"), "--set", "simulation.output_rate=50", "--out", "both"}}) {
    const CliResult r = run(args);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(data_rows(work() / args.back() / "trajectory.csv"), 6u) << args.back();
  }
}

// The map has n_rates x n_latencies cells, one row each.
TEST_F(CliTest, SetWorksBeforeAndAfterTheScenarioForMargins) {
  const CliResult before = run({"margins", "--set", "analysis.margins.n_rates=2", "--set", "analysis.margins.n_latencies=3",
                                scenario_path("camera_30hz"), "--out", "before"});
  ASSERT_EQ(before.status, 0) << before.err;
  EXPECT_EQ(data_rows(work() / "before" / "margins_map.csv"), 6u);
  const CliResult after = run({"margins", scenario_path("camera_30hz"), "--out", "after", "--set",
                               "analysis.margins.n_rates=2", "--set", "analysis.margins.n_latencies=3"});
  ASSERT_EQ(after.status, 0) << after.err;
  EXPECT_EQ(read_text(work() / "after" / "margins_map.csv"), read_text(work() / "before" / "margins_map.csv"));
}

// One KEY=VALUE per --set: a second word is the next positional argument, not a second override.
TEST_F(CliTest, SetTakesOneOverridePerOccurrence) {
  const CliResult r = run({"validate", "--set", "simulation.duration=0.1", "simulation.output_rate=50",
                           scenario_path("paper_stability")});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(listing().empty());
  // The override is applied: a bad value given before the path is refused naming the key.
  const CliResult bad = run({"validate", "--set", "simulation.duration=-1", scenario_path("paper_stability")});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("simulation.duration"), std::string::npos) << bad.err;
}

}  // namespace
