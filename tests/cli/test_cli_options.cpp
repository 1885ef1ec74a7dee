// The options every command shares, through the real binary: `--set` before and after the
// scenario's path, one KEY=VALUE per occurrence; `--out` and its defaults, out/<scenario name> or
// out/<command>; `--dump-scenario`.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"
#include "visforce/config.hpp"

namespace {

using namespace visforce::cli_test;
namespace fs = std::filesystem;

// Data rows of a CSV file (its lines without the header and the empty string after the last newline).
std::size_t csv_data_rows(const fs::path& csv) {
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
    EXPECT_EQ(csv_data_rows(work() / args.back() / "trajectory.csv"), 6u) << args.back();
  }
}

// The map has n_rates x n_latencies cells, one row each.
TEST_F(CliTest, SetWorksBeforeAndAfterTheScenarioForMargins) {
  const CliResult before = run({"margins", "--set", "analysis.margins.n_rates=2", "--set", "analysis.margins.n_latencies=3",
                                scenario_path("camera_30hz"), "--out", "before"});
  ASSERT_EQ(before.status, 0) << before.err;
  EXPECT_EQ(csv_data_rows(work() / "before" / "margins_map.csv"), 6u);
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

TEST_F(CliTest, MarginsWriteToOutScenarioNameByDefault) {
  const CliResult r = run({"margins", scenario_path("camera_30hz"), "--set", "analysis.margins.n_rates=2", "--set",
                           "analysis.margins.n_latencies=2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(work() / "out" / "camera_30hz" / "margins.json"));
}

TEST_F(CliTest, ExportMjcfWritesOutNameXmlByDefaultAndStandardOutputWithADash) {
  if (!VISFORCE_HAS_MUJOCO) GTEST_SKIP() << "built without the mujoco layer (export-mjcf refuses, tests/cli/test_cli_bad_input.cpp)";
  const CliResult r = run({"export-mjcf", scenario_path("paper_stability")});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string xml = read_text(work() / "out" / "paper_stability" / "paper_stability.xml");
  EXPECT_NE(xml.find("<mujoco"), std::string::npos);
  const CliResult dash = run({"export-mjcf", scenario_path("paper_stability"), "--out", "-"});
  ASSERT_EQ(dash.status, 0) << dash.err;
  EXPECT_EQ(dash.out, xml);
  const CliResult folder = run({"export-mjcf", scenario_path("paper_stability"), "--out", "m"});
  ASSERT_EQ(folder.status, 0) << folder.err;
  EXPECT_EQ(read_text(work() / "m" / "paper_stability.xml"), xml);
}

// The spelling before --out is refused with exit 2, a message that names --out, and nothing written.
TEST_F(CliTest, ExportMjcfOldOutputSpellingsPointToOut) {
  for (const char* old : {"-o", "--output"}) {
    const CliResult r = run({"export-mjcf", scenario_path("paper_stability"), old, "plant.xml"});
    EXPECT_EQ(r.status, 2) << old;
    EXPECT_NE(r.err.find("use --out"), std::string::npos) << r.err;
    EXPECT_TRUE(listing().empty()) << old;
  }
}

TEST_F(CliTest, PlotWritesToOutPlotByDefault) {
  ASSERT_EQ(run({"run", scenario_path("paper_stability"), "--out", "r", "--set", "simulation.duration=0.2"}).status, 0);
  const CliResult r = run({"plot", "r", "--figures", "xi", "--format", "svg"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto files = split(r.out, '\n');
  ASSERT_GE(files.size(), 1u);
  for (const std::string& f : files) {
    if (f.empty()) continue;
    EXPECT_EQ(f.rfind("out/plot/", 0), 0u) << f;
    EXPECT_TRUE(fs::exists(work() / f)) << f;
  }
}

// sweep-merge without --out writes where `visforce sweep` of the same file would: out/<sweep name>.
TEST_F(CliTest, SweepMergeWritesToOutSweepNameByDefault) {
  write_text(work() / "tiny.yaml", "base: " + scenario_path("paper_l2_gain_a") +
                                       "\ngrid:\n  simulation.duration: [0.1, 0.2]\n");
  ASSERT_EQ(run({"sweep", "tiny.yaml", "--out", "one"}).status, 0);
  ASSERT_EQ(run({"sweep", "tiny.yaml", "--shard", "1/2", "--out", "p1"}).status, 0);
  ASSERT_EQ(run({"sweep", "tiny.yaml", "--shard", "2/2", "--out", "p2"}).status, 0);
  const CliResult r = run({"sweep-merge", "p2", "p1"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_text(work() / "out" / "tiny" / "sweep.csv"), read_text(work() / "one" / "sweep.csv"));
}

TEST_F(CliTest, DumpScenarioWritesNothingOnEveryScenarioCommand) {
  const std::string expected = visforce::scenario_to_yaml(visforce::load_scenario_file(scenario_path("camera_30hz")));
  for (const char* command : {"run", "validate", "certify", "margins", "tune", "export-mjcf"}) {
    const CliResult r = run({command, scenario_path("camera_30hz"), "--dump-scenario"});
    EXPECT_EQ(r.status, 0) << command << ": " << r.err;
    EXPECT_EQ(r.out, expected) << command;
    EXPECT_TRUE(listing().empty()) << command;
  }
}

// Every command's --help (and the root's) exits 0 and shows an example, a line "Example: visforce
// <command> ...", and the exit statuses.
TEST_F(CliTest, EveryHelpHasAnExample) {
  const CliResult root = run({"--help"});
  ASSERT_EQ(root.status, 0) << root.err;
  EXPECT_NE(root.out.find("\nExample: visforce run "), std::string::npos) << root.out;
  // The commands, from the root's own list: a command added later is checked too.
  const std::size_t list = root.out.find("Subcommands:");
  ASSERT_NE(list, std::string::npos) << root.out;
  std::vector<std::string> commands;
  for (const std::string& line : split(root.out.substr(list), '\n')) {
    if (line.size() > 2 && line[0] == ' ' && line[1] == ' ' && line[2] != ' ') {
      commands.push_back(line.substr(2, line.find(' ', 2) - 2));
    }
  }
  EXPECT_EQ(commands.size(), 12u) << root.out;
  for (const std::string& c : commands) {
    const CliResult r = run({c, "--help"});
    EXPECT_EQ(r.status, 0) << c << ": " << r.err;
    EXPECT_NE(r.out.find("\nExample: visforce " + c + " "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\nExit status: 0 "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--quiet"), std::string::npos) << c << " takes --quiet";
  }
  EXPECT_TRUE(listing().empty());
}

}  // namespace

namespace {

// visforce view refuses what it cannot show before it listens: a bad --set with the validator's line,
// a three-dimensional scenario, a port in use.
TEST_F(CliTest, ViewRefusesBadInputBeforeItListens) {
  if (!VISFORCE_HAS_VIEW) GTEST_SKIP() << "built without the viewer (VISFORCE_WITH_VIEW)";
  const std::string sc = (kScenarios / "camera_30hz.yaml").string();
  CliResult r = run({"view", sc, "--set", "controller.K_p=[-1,40]"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "error: controller.K_p[0] = -1: must be > 0\n");
  r = run({"view", (kScenarios / "panda_wall.yaml").string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("a three-dimensional scenario: visforce view draws planar scenarios so far"), std::string::npos) << r.err;
  r = run({"view", sc, "--port", "70000"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(listing().empty());
}

}  // namespace
