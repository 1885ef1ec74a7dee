// The figure observer and the report's section "Estimating the target", from runs written here by
// `visforce run`: the figure's data against trajectory.csv and the target's motion, each recomputed
// here; the section's table against the runs' summaries.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include "report/plot_detail.hpp"
#include "reproduction_fixture.hpp"
#include "text_files.hpp"
#include "visforce/io/run_data.hpp"
#include "visforce/report/plot.hpp"
#include "visforce/report/report.hpp"

namespace visforce {
namespace {

namespace fs = std::filesystem;
using test::fresh_test_folder;
using test::read_text;

const std::string kObserverScenarios = VISFORCE_SOURCE_DIR "/scenarios/";

// 0.5 s of observer_30hz (line target at 0.05 m/s along Y_w) at 100 samples per second.
int run_observer(const fs::path& cwd, const std::string& out, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"run", kObserverScenarios + "observer_30hz.yaml", "--out", out, "--set",
                                   "simulation.duration=0.5", "--set", "simulation.output_rate=100"};
  args.insert(args.end(), extra.begin(), extra.end());
  return testing::cli(args, cwd);
}

TEST(PlotObserver, TheEstimateAgainstTheTargetsVelocityAndThePositionError) {
  const fs::path dir = fresh_test_folder("visforce_plot_observer");
  ASSERT_EQ(run_observer(dir, "est"), 0);
  PlotOptions o;
  o.out_dir = dir / "figs";
  o.formats = {FigureFormat::png};
  o.figures = {"observer"};
  const RunData run = load_run(dir / "est");
  plot_runs({run}, o, {}, {}, {});
  EXPECT_TRUE(fs::exists(dir / "figs" / "observer.png"));

  std::istringstream data(read_text(dir / "figs" / "gnuplot" / "observer__est.dat"));
  const CsvTable& t = run.trajectory;
  const std::size_t ct = t.column("t"), cx = t.column("xo"), cy = t.column("yo"), cxh = t.column("xo_hat"),
                    cyh = t.column("yo_hat"), cv = t.column("vyo_hat");
  std::size_t k = 0;
  for (std::string line; std::getline(data, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    double time = 0, vyo = 0, vyo_hat = 0, error_mm = 0;
    ls >> time >> vyo >> vyo_hat >> error_mm;
    ASSERT_LT(k, t.rows());
    // Copied or recomputed from 17-digit text: equal to rounding of a few ulps.
    EXPECT_DOUBLE_EQ(time, *t.number(k, ct));
    EXPECT_DOUBLE_EQ(vyo, 0.05) << "the line target moves at 0.05 m/s over [0, 2) s";
    EXPECT_DOUBLE_EQ(vyo_hat, *t.number(k, cv));
    const double e = 1000 * std::hypot(*t.number(k, cx) - *t.number(k, cxh), *t.number(k, cy) - *t.number(k, cyh));
    EXPECT_NEAR(error_mm, e, 1e-12 + 1e-12 * e) << "t = " << time;
    ++k;
  }
  EXPECT_EQ(k, t.rows());
  fs::remove_all(dir);
}

TEST(PlotObserver, RefusesRunsWithoutTheObserver) {
  const fs::path dir = fresh_test_folder("visforce_plot_observer");
  ASSERT_EQ(run_observer(dir, "unknown", {"--set", "controller.target_velocity=unknown", "--set", "controller.image=frame"}), 0);
  PlotOptions o;
  o.out_dir = dir / "figs";
  o.figures = {"observer"};
  try {
    plot_runs({load_run(dir / "unknown")}, o, {}, {}, {});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no run of the estimated loop"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// A summary.json whose sensing section holds an object where a rate stands is not one visforce
// wrote: refused naming the file, as bad input (fuzz/regressions/run_folder/sensing-control-rate-not-a-number).
TEST(PlotObserver, RefusesASensingSectionOfAnotherShape) {
  const fs::path dir = fresh_test_folder("visforce_plot_observer_shape");
  ASSERT_EQ(run_observer(dir, "est"), 0);
  for (const char* pointer : {"/resolved_scenario/sensing/control_rate", "/resolved_scenario/sensing/camera/rate",
                              "/resolved_scenario/sensing"}) {
    RunData run = load_run(dir / "est");
    run.summary[nlohmann::json::json_pointer(pointer)] = nlohmann::json::array({1, 2});
    // The labels of every figure's key, as plot_runs forms them.
    try {
      (void)plot_detail::run_label(run, {&run});
      (void)plot_detail::sensing_label(run);
      ADD_FAILURE() << pointer << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("summary.json: resolved_scenario.sensing"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

TEST(ReportObserver, TheSectionTabulatesTheObserverRuns) {
  const fs::path dir = fresh_test_folder("visforce_report_observer");
  ASSERT_EQ(testing::cli({"run", kObserverScenarios + "paper_stability.yaml", "--out", "paper_stability", "--set",
                          "simulation.duration=0.2"},
                         dir),
            0);
  ASSERT_EQ(run_observer(dir, "observer/line_predicted_33ms"), 0);
  ASSERT_EQ(run_observer(dir, "observer/line_unknown_33ms",
                         {"--set", "controller.target_velocity=unknown", "--set", "controller.image=frame"}),
            0);
  ReportOptions o;
  o.dir = dir;
  write_report(o);
  const std::string md = read_text(dir / "report.md");
  ASSERT_NE(md.find("## Estimating the target"), std::string::npos);
  // The row of the two runs given: their summaries' gains at 4 significant digits, "—" for the
  // estimated loop with the frame, which was not run.
  const auto gain = [&](const char* folder) {
    const RunData r = load_run(dir / "observer" / folder);
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", r.summary.at("empirical_l2_gain").get<double>());
    return std::string(text);
  };
  const std::string row = "| line, 33 ms, analytic | " + gain("line_unknown_33ms") + " | — | " + gain("line_predicted_33ms") + " |";
  EXPECT_NE(md.find(row), std::string::npos) << row << "\n" << md.substr(md.find("## Estimating the target"), 1500);
  fs::remove_all(dir);
}

// The sine's floor: ∫‖z‖² of the run cut at the tick where frame 1 is first in use, over the 5 s
// run's ∫‖w‖², under the square root; computed here from the two summaries. The 5 s run's own gain
// can only be above it, its ∫‖z‖² holding the blind window's and more.
TEST(ReportObserver, TheSinesFloorIsTheBlindWindowAgainstTheWholeRun) {
  const fs::path dir = fresh_test_folder("visforce_report_observer_floor");
  const std::string sine = kObserverScenarios + "observer_sine_30hz.yaml";
  // The report needs a run folder of its own beside observer/.
  ASSERT_EQ(testing::cli({"run", kObserverScenarios + "paper_stability.yaml", "--out", "paper_stability", "--set",
                          "simulation.duration=0.2"},
                         dir),
            0);
  ASSERT_EQ(testing::cli({"run", sine, "--out", "observer/sine_predicted_blind", "--set", "simulation.duration=0.067"}, dir), 0);
  ASSERT_EQ(testing::cli({"run", sine, "--out", "observer/sine_predicted_33ms", "--set", "simulation.output_rate=100"}, dir), 0);
  ReportOptions o;
  o.dir = dir;
  write_report(o);
  const std::string md = read_text(dir / "report.md");
  const RunData blind = load_run(dir / "observer" / "sine_predicted_blind");
  const RunData whole = load_run(dir / "observer" / "sine_predicted_33ms");
  const double floor =
      std::sqrt(blind.summary.at("z_energy").get<double>() / whole.summary.at("w_energy").get<double>());
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", floor);
  EXPECT_NE(md.find(std::string("empirical L2 gain of at least ") + text), std::string::npos) << md;
  EXPECT_LE(floor, whole.summary.at("empirical_l2_gain").get<double>());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace visforce
