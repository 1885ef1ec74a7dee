// End-to-end tests of the visforce command line, through the real binary.
// Each test works in a fresh temporary folder: the binary runs with work/ as its current
// directory, its stdout and stderr go to files beside work/, so "writes nothing" means that
// work/ holds exactly what the test put there.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"
#include "visforce/config.hpp"

namespace {

using namespace visforce::cli_test;
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// --- every shipped scenario ------------------------------------------------------------------

class CliScenario : public CliTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(CliScenario, RunsAndWritesCompleteOutput) {
  const std::string name = GetParam();
  const std::string file = scenario_path(name);
  const CliResult r = run({"run", file, "--out", "res"});
  if (!VISFORCE_HAS_VISION && visforce::load_scenario_file(file).vision.source == visforce::CameraSource::rendered) {
    // A build without the vision layer refuses a rendered camera and writes nothing.
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("camera.source = rendered: needs visforce built with VISFORCE_WITH_VISION=ON"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(work() / "res"));
    return;
  }
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path dir = work() / "res";
  ASSERT_TRUE(fs::exists(dir / "trajectory.csv"));
  ASSERT_TRUE(fs::exists(dir / "summary.json"));
  expect_no_temporary_files(dir);

  const Json s = read_summary(dir / "summary.json");
  expect_summary_fields(s);
  EXPECT_EQ(s.value("scenario", ""), name);
  EXPECT_EQ(s.value("status", ""), "ok");
  EXPECT_TRUE(s.value("events", Json::array()).empty()) << s["events"].dump();
  // The resolved scenario is the file with its defaults, exactly as the library resolves it.
  const visforce::Scenario sc = visforce::load_scenario_file(file);
  EXPECT_EQ(s["resolved_scenario"], visforce::scenario_to_json(sc));
  EXPECT_DOUBLE_EQ(s["final"].value("t", -1.0), sc.simulation.duration);

  const double rows = sc.simulation.duration * sc.simulation.output_rate + 1;
  ASSERT_EQ(rows, std::floor(rows)) << "the paper scenarios have a whole number of samples";
  expect_valid_trajectory(read_text(dir / "trajectory.csv"), static_cast<std::size_t>(rows),
                          sc.simulation.output_rate, sc.sensing.has_value(),
                          sc.controller.target_velocity == visforce::TargetVelocity::estimated);
  // A rendered camera's files; a model camera writes none of them.
  const bool rendered = sc.vision.source == visforce::CameraSource::rendered;
  for (const char* f : {"camera.csv", "camera.mp4", "camera.gif"}) EXPECT_EQ(fs::exists(dir / f), rendered) << f;
  EXPECT_EQ(s.contains("camera"), rendered);
}

INSTANTIATE_TEST_SUITE_P(Shipped, CliScenario, ::testing::ValuesIn(shipped_scenarios()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(CliScenarios, ThePaperScenariosAreShipped) {
  const auto names = shipped_scenarios();
  for (const char* n : {"paper_stability", "paper_l2_gain_a", "paper_l2_gain_b"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

TEST_F(CliTest, DefaultOutputFolderIsOutName) {
  const CliResult r = run({"run", scenario_path("paper_stability"), "--set", "simulation.duration=0.05"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(work() / "out" / "paper_stability" / "trajectory.csv"));
  EXPECT_TRUE(fs::exists(work() / "out" / "paper_stability" / "summary.json"));
  // 0.05 s at 1000 Hz: 51 samples.
  expect_valid_trajectory(read_text(work() / "out" / "paper_stability" / "trajectory.csv"), 51, 1000.0);
}

TEST_F(CliTest, NonDefaultOutputRateAndShortDurationGiveTheirGrid) {
  const CliResult r = run({"run", scenario_path("paper_l2_gain_a"), "--out", "a/b", "--set", "simulation.duration=0.3",
                           "--set", "simulation.output_rate=40"});
  ASSERT_EQ(r.status, 0) << r.err;
  // 0.3 s at 40 Hz: 13 samples at t = k / 40.
  expect_valid_trajectory(read_text(work() / "a" / "b" / "trajectory.csv"), 13, 40.0);
  const Json s = read_summary(work() / "a" / "b" / "summary.json");
  expect_summary_fields(s);
  EXPECT_EQ(s["resolved_scenario"]["simulation"].value("duration", 0.0), 0.3);
}

// --- determinism -----------------------------------------------------------------------------

TEST_F(CliTest, SameScenarioTwiceIsByteIdentical) {
  struct Config {
    std::string file;
    std::vector<std::string> sets;
  };
  const Config configs[] = {
      {scenario_path("paper_l2_gain_b"), {"--set", "simulation.duration=1"}},
      {scenario_path("paper_stability"),
       {"--set", "simulation.duration=0.5", "--set", "simulation.integrator=rk4", "--set", "disturbance.force=[0.5,-0.3]",
        "--set", "disturbance.interval=[0.1,0.2]"}},
  };
  int i = 0;
  for (const Config& c : configs) {
    const std::string a = std::string("a") + std::to_string(i), b = std::string("b") + std::to_string(i);
    ++i;
    std::vector<std::string> args_a{"run", c.file, "--out", a}, args_b{"run", c.file, "--out", b};
    args_a.insert(args_a.end(), c.sets.begin(), c.sets.end());
    args_b.insert(args_b.end(), c.sets.begin(), c.sets.end());
    ASSERT_EQ(run(args_a).status, 0) << c.file;
    ASSERT_EQ(run(args_b).status, 0) << c.file;
    const std::string csv_a = read_text(work() / a / "trajectory.csv");
    EXPECT_GT(csv_a.size(), 1000u);
    EXPECT_TRUE(csv_a == read_text(work() / b / "trajectory.csv")) << c.file << ": trajectory.csv differs";
    EXPECT_TRUE(read_text(work() / a / "summary.json") == read_text(work() / b / "summary.json"))
        << c.file << ": summary.json differs";
  }
}

// --- --dump-scenario -------------------------------------------------------------------------

TEST_F(CliTest, DumpScenarioIsValidAndReproducesTheRun) {
  const std::vector<std::string> sets{"--set", "simulation.duration=0.4", "--set", "controller.K_p=[5,2.5]"};
  std::vector<std::string> dump_args{"run", scenario_path("paper_l2_gain_a"), "--out", "res", "--dump-scenario"};
  dump_args.insert(dump_args.end(), sets.begin(), sets.end());
  const CliResult d = run(dump_args);
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_TRUE(listing().empty()) << "--dump-scenario must not run nor write";
  const std::string dump = d.out;
  ASSERT_FALSE(dump.empty());

  // The dump is the resolved scenario, defaults included, with the overrides applied.
  std::vector<std::string> overrides{"simulation.duration=0.4", "controller.K_p=[5,2.5]"};
  const visforce::Scenario expected = visforce::load_scenario_file(scenario_path("paper_l2_gain_a"), overrides);
  EXPECT_EQ(visforce::scenario_to_yaml(expected), dump);
  EXPECT_NE(dump.find("com: [0.15, 0.15]"), std::string::npos) << dump;
  EXPECT_NE(dump.find("K_p: [5, 2.5]"), std::string::npos) << dump;

  const fs::path dumped = root() / "dumped.yaml";  // outside work/
  write_text(dumped, dump);
  const CliResult v = run({"validate", dumped.string()});
  EXPECT_EQ(v.status, 0) << v.err;
  // Dumping the dump changes nothing.
  const CliResult dd = run({"run", dumped.string(), "--dump-scenario"});
  EXPECT_EQ(dd.status, 0) << dd.err;
  EXPECT_EQ(dd.out, dump);

  std::vector<std::string> original{"run", scenario_path("paper_l2_gain_a"), "--out", "from_file"};
  original.insert(original.end(), sets.begin(), sets.end());
  ASSERT_EQ(run(original).status, 0);
  ASSERT_EQ(run({"run", dumped.string(), "--out", "from_dump"}).status, 0);
  const std::string csv = read_text(work() / "from_file" / "trajectory.csv");
  EXPECT_GT(csv.size(), 1000u);
  EXPECT_TRUE(csv == read_text(work() / "from_dump" / "trajectory.csv")) << "trajectory.csv differs";
  EXPECT_TRUE(read_text(work() / "from_file" / "summary.json") == read_text(work() / "from_dump" / "summary.json"))
      << "summary.json differs";
}

// --- runs that break an assumption: exit 3, files written, event listed ----------------------

TEST_F(CliTest, UnilateralWallWithPullingForceLosesContact) {
  // F_dx = -5 N asks the arm to pull on the wall, which a unilateral wall cannot do.
  const CliResult r = run({"run", scenario_path("paper_stability"), "--out", "res/nested", "--set",
                           "wall.contact=unilateral", "--set", "controller.desired_force=-5", "--set",
                           "simulation.duration=0.5"});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("contact_lost"), std::string::npos) << r.err;
  const fs::path dir = work() / "res" / "nested";
  ASSERT_TRUE(fs::exists(dir / "summary.json"));
  ASSERT_TRUE(fs::exists(dir / "trajectory.csv"));
  expect_no_temporary_files(dir);
  const Json s = read_summary(dir / "summary.json");
  expect_summary_fields(s);
  EXPECT_EQ(s.value("status", ""), "assumption_violated");
  EXPECT_TRUE(has_event(s, "contact_lost")) << s["events"].dump();
  for (const Json& e : s["events"]) {
    EXPECT_GE(e.value("t", -1.0), 0.0);
    EXPECT_LE(e.value("t", 1e9), 0.5);
  }
  // The run still finishes: every sample of 0.5 s at 1000 Hz is written.
  expect_valid_trajectory(read_text(dir / "trajectory.csv"), 501, 1000.0);
}

TEST_F(CliTest, UnilateralWallWithPushingForceKeepsContact) {
  // The contrast to the test above: a unilateral wall alone, with the paper's F_dx = 18 N.
  const CliResult r = run({"run", scenario_path("paper_stability"), "--out", "res", "--set", "wall.contact=unilateral",
                           "--set", "simulation.duration=0.5"});
  EXPECT_EQ(r.status, 0) << r.err;
  const Json s = read_summary(work() / "res" / "summary.json");
  EXPECT_EQ(s.value("status", ""), "ok");
  EXPECT_FALSE(has_event(s, "contact_lost")) << s["events"].dump();
}

TEST_F(CliTest, TargetOutsideASmallImage) {
  // c_ey(0) = -310 px (Sec. IV-A) lies outside a 64 x 48 image, whose edge is at |f_y| = 24 px.
  const CliResult r = run({"run", scenario_path("paper_stability"), "--out", "res", "--set", "camera.image_size=[64,48]",
                           "--set", "simulation.duration=0.2"});
  EXPECT_EQ(r.status, 3) << r.err;
  const fs::path dir = work() / "res";
  ASSERT_TRUE(fs::exists(dir / "summary.json"));
  expect_no_temporary_files(dir);
  const Json s = read_summary(dir / "summary.json");
  expect_summary_fields(s);
  EXPECT_EQ(s.value("status", ""), "assumption_violated");
  ASSERT_TRUE(has_event(s, "target_outside_image")) << s["events"].dump();
  EXPECT_EQ(s["events"][0].value("kind", ""), "target_outside_image");
  EXPECT_EQ(s["events"][0].value("t", -1.0), 0.0);  // already outside at the start
  expect_valid_trajectory(read_text(dir / "trajectory.csv"), 201, 1000.0);
}

TEST_F(CliTest, TargetInsideALargeImage) {
  // The contrast: the transient's image stays well inside ±2000 px (it peaks near 520 px).
  const CliResult r = run({"run", scenario_path("paper_stability"), "--out", "res", "--set",
                           "camera.image_size=[4000,4000]", "--set", "simulation.duration=1"});
  EXPECT_EQ(r.status, 0) << r.err;
  const Json s = read_summary(work() / "res" / "summary.json");
  EXPECT_FALSE(has_event(s, "target_outside_image")) << s["events"].dump();
}

}  // namespace
