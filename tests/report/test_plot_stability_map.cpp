// stability_map from margins folders and a sweep written here by hand: the heat map's cells with
// their edges, the cells not computed, the ρ = 1 contour, the delay margin on the grid, the
// operating point and the exact margin, the simulated cells of the same scenario and mode only, the
// colour range centred on ρ = 1; and `visforce plot` telling a margins folder from the others.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "reproduction_fixture.hpp"
#include "text_files.hpp"
#include "visforce/report/plot.hpp"

namespace visforce {
namespace {

namespace fs = std::filesystem;
using test::fresh_test_folder;
using test::read_text;
using test::write_text;

// Rates 10, 40, 160 Hz × latencies 0, 50, 100 ms, rates outer. At 10 Hz only the first cell is
// stable; at 40 Hz the first two, the third not computed; at 160 Hz every cell.
const char* kMapA =
    "camera_rate,latency,rho\n"
    "10,0,0.1\n10,0.05,10\n10,0.1,1000\n"
    "40,0,0.1\n40,0.05,0.5\n40,0.1,\n"
    "160,0,0.5\n160,0.05,0.5\n160,0.1,0.5\n";

nlohmann::json margins_json(const std::string& scenario, const std::string& loop, const nlohmann::json& delay_margin) {
  nlohmann::json camera = {{"rate", 30}, {"latency", 0.033}, {"delay_margin", delay_margin}};
  camera["delay_margin_frames"] = delay_margin.is_number() ? nlohmann::json(30 * delay_margin.get<double>()) : nlohmann::json();
  if (delay_margin.is_null()) camera["reason"] = "unstable at zero latency";
  return {{"scenario", scenario},
          {"visforce_version", "test"},
          {"rho", 0.98},
          {"period", 0.1},
          {"decay_rate", 0.2},
          {"camera", camera},
          {"control_rate", 1000},
          {"resolved_scenario", {{"name", scenario}, {"controller", {{"target_velocity", loop}}}}}};
}

void write_margins(const fs::path& dir, const nlohmann::json& j, const std::string& map) {
  fs::create_directories(dir);
  write_text(dir / "margins.json", j.dump(2));
  write_text(dir / "margins_map.csv", map);
}

/// gain_a (camera_30hz, known, exact margin 45 ms), gain_b (paper_l2_gain_b, unknown, no margin),
/// and a sweep of camera_30hz over both modes.
struct Folders {
  fs::path dir = fresh_test_folder("visforce_stability_map");
  Folders() {
    write_margins(dir / "gain_a", margins_json("camera_30hz", "known", 0.045), kMapA);
    write_margins(dir / "gain_b", margins_json("paper_l2_gain_b", "unknown", nullptr),
                  "camera_rate,latency,rho\n30,0,1.02\n30,0.05,0.99\n");
    fs::create_directories(dir / "sweep");
    write_text(dir / "sweep" / "sweep.json", R"({"base": "../scenarios/camera_30hz.yaml"})");
    write_text(dir / "sweep" / "sweep.csv",
               "index,controller.target_velocity,sensing.camera.rate,sensing.camera.latency,status,empirical_l2_gain,"
               "message\n"
               "0,known,30,0,ok,1.8,\n"
               "1,known,30,0.05,failed,40,diverged\n"
               "2,known,60,0.01,assumption_violated,2,\"min_Fx, at t = 1\"\n"
               "3,unknown,30,0,failed,,diverged\n"
               "4,unknown,60,0,ok,2.5,\n");
  }
  ~Folders() { fs::remove_all(dir); }
  PlotOptions options() const {
    PlotOptions o;
    o.out_dir = dir / "figs";
    o.formats = {FigureFormat::png};
    o.figures = {"stability_map"};
    return o;
  }
};

/// The rows of a data file as numbers (up to the first word), comments left out; a blank line,
/// which separates curves, as an empty row.
std::vector<std::vector<double>> stability_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    if (!line.empty() && line[0] == '#') continue;
    std::istringstream ls(line);
    std::vector<double> row;
    double v;
    while (ls >> v) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

/// The edges are geometric midpoints (sqrt(10 · 40) = 20 exactly) and latency midpoints, the
/// contour a linear interpolation: 1e-12 is a few roundings of numbers of order 100.
void expect_stability_rows(const std::vector<std::vector<double>>& got, const std::vector<std::vector<double>>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(got[i].size(), want[i].size()) << "row " << i;
    for (std::size_t k = 0; k < want[i].size(); ++k) EXPECT_NEAR(got[i][k], want[i][k], 1e-12) << "row " << i << " column " << k;
  }
}

std::vector<MarginsData> both(const Folders& f) { return {load_margins(f.dir / "gain_a"), load_margins(f.dir / "gain_b")}; }

TEST(StabilityMap, TheHeatMapHoldsEveryComputedCellWithItsEdgesAndLogRho) {
  Folders f;
  plot_runs({}, f.options(), {}, both(f));
  const fs::path g = f.dir / "figs" / "gnuplot";
  // Rate edges 5 | 20 | 80 | 320 (geometric), latency edges -25 | 25 | 75 | 125 ms.
  // Columns: rate, latency, rate_lo, rate_hi, latency_lo, latency_hi, ρ, log10 ρ.
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_a.dat")),
              {{10, 0, 5, 20, -0.025, 0.025, 0.1, -1},
               {10, 0.05, 5, 20, 0.025, 0.075, 10, 1},
               {10, 0.1, 5, 20, 0.075, 0.125, 1000, 3},
               {40, 0, 20, 80, -0.025, 0.025, 0.1, -1},
               {40, 0.05, 20, 80, 0.025, 0.075, 0.5, std::log10(0.5)},
               {160, 0, 80, 320, -0.025, 0.025, 0.5, std::log10(0.5)},
               {160, 0.05, 80, 320, 0.025, 0.075, 0.5, std::log10(0.5)},
               {160, 0.1, 80, 320, 0.075, 0.125, 0.5, std::log10(0.5)}});
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_a__not_computed.dat")), {{40, 0.1, 20, 80, 0.075, 0.125}});
  const std::string script = read_text(g / "stability_map.gp");
  EXPECT_NE(script.find("not computed (1 cells)"), std::string::npos) << script;
  const auto [w, h] = testing::png_size(read_text(f.dir / "figs" / "stability_map.png"));
  EXPECT_EQ(w, 1520u);  // two panels of 760 px, as src/report/plot_stability_map.cpp sets
  EXPECT_EQ(h, 940u);
}

TEST(StabilityMap, TheContourRunsWhereLogRhoInterpolatesToZero) {
  Folders f;
  plot_runs({}, f.options(), {}, both(f));
  // Only the square of the cells (10 | 40 Hz) × (0 | 50 ms) is complete and changes sign; the
  // others have a cell not computed or no change. Its left side (10 Hz) goes from log ρ = -1 to +1:
  // zero halfway, at 25 ms; its top (50 ms) from log10 0.5 at 40 Hz to +1 at 10 Hz: zero at the
  // fraction s = log10 2 / log10 20 of the way in log rate, 40 · 4^-s Hz.
  const double s = std::log10(2.0) / std::log10(20.0);
  expect_stability_rows(stability_rows(read_text(f.dir / "figs" / "gnuplot" / "stability_map__gain_a__contour.dat")),
              {{40 * std::pow(4.0, -s), 0.05}, {10, 0.025}, {}});
  // gain_b: one rate, so no square and no contour.
  expect_stability_rows(stability_rows(read_text(f.dir / "figs" / "gnuplot" / "stability_map__gain_b__contour.dat")), {});
}

TEST(StabilityMap, TheGridMarginIsTheLastLatencyOfAnUnbrokenStableRun) {
  Folders f;
  plot_runs({}, f.options(), {}, both(f));
  const fs::path g = f.dir / "figs" / "gnuplot";
  // 10 Hz: stable at 0 only; 40 Hz: up to 50 ms (100 ms not computed stops the run); 160 Hz: the
  // whole column, so the margin lies above the map.
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_a__grid_margin.dat")), {{10, 0}, {40, 0.05}, {160, 0.1}});
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_a__grid_margin_beyond.dat")), {{160, 0.1}});
  // gain_b: unstable (ρ = 1.02) at zero latency, so no margin at all, even though 50 ms is stable.
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_b__grid_margin.dat")), {{}});
  EXPECT_NE(read_text(g / "stability_map.gp").find("delay margin on the map's grid (per rate, every cell stable up to it)"), std::string::npos);
}

TEST(StabilityMap, TheOperatingPointAndTheExactMarginComeFromMarginsJson) {
  Folders f;
  plot_runs({}, f.options(), {}, both(f));
  const fs::path g = f.dir / "figs" / "gnuplot";
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_a__operating_point.dat")), {{30, 0.033}});
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_a__exact_margin.dat")), {{30, 0.045}});
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_b__exact_margin.dat")), {});
  const std::string script = read_text(g / "stability_map.gp");
  EXPECT_NE(script.find("exact delay margin at 30 Hz: 45 ms"), std::string::npos) << script;
  EXPECT_NE(script.find("no delay margin at 30 Hz: unstable at zero latency"), std::string::npos) << script;
  EXPECT_NE(script.find("operating point: 30 Hz, 33 ms"), std::string::npos);
}

TEST(StabilityMap, MarksTheSimulatedCellsOfTheSameScenarioAndModeOnly) {
  Folders f;
  plot_runs({}, f.options(), {load_sweep(f.dir / "sweep")}, both(f));
  const fs::path g = f.dir / "figs" / "gnuplot";
  // gain_a is camera_30hz with the target velocity known: rows 0-2 of the sweep.
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_a__converged.dat")), {{30, 0}});
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_a__diverged.dat")), {{30, 0.05}});
  EXPECT_NE(read_text(g / "stability_map__gain_a__other_status.dat").find("\n60 0.01 assumption_violated\n"),
            std::string::npos);
  // gain_b is another scenario: the sweep of camera_30hz is not its loop.
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_b__converged.dat")), {});
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_b__diverged.dat")), {});
  const std::string script = read_text(g / "stability_map.gp");
  EXPECT_NE(script.find("simulated (sweep), converged: 1"), std::string::npos) << script;
  EXPECT_NE(script.find("simulated, diverged: 1"), std::string::npos);
  EXPECT_NE(script.find("no simulated sweep of paper\\\\_l2\\\\_gain\\\\_b given"), std::string::npos) << script;

  // The same sweep under the other mode's margins: rows 3 and 4.
  nlohmann::json j = margins_json("camera_30hz", "unknown", 0.045);
  write_margins(f.dir / "gain_a_unknown", j, kMapA);
  plot_runs({}, f.options(), {load_sweep(f.dir / "sweep")}, {load_margins(f.dir / "gain_a_unknown")});
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_a_unknown__converged.dat")), {{60, 0}});
  expect_stability_rows(stability_rows(read_text(g / "stability_map__gain_a_unknown__diverged.dat")), {{30, 0}});
}

/// The numbers of `set cbrange [a:b]` in a script.
std::pair<double, double> cbrange(const std::string& script) {
  const auto at = script.find("set cbrange [");
  if (at == std::string::npos) return {NAN, NAN};
  char* end = nullptr;
  const double a = std::strtod(script.c_str() + at + 13, &end);
  return {a, std::strtod(end + 1, nullptr)};
}

TEST(StabilityMap, TheColourRangeIsCentredOnRhoOneAndClipped) {
  Folders f;
  // gain_a reaches ρ = 1000 (log10 = 3): clipped to a decade either way.
  plot_runs({}, f.options(), {}, both(f));
  auto [lo, hi] = cbrange(read_text(f.dir / "figs" / "gnuplot" / "stability_map.gp"));
  EXPECT_EQ(lo, -1);
  EXPECT_EQ(hi, 1);
  // gain_b alone: ρ in [0.99, 1.02], so ±log10 1.02 (the larger distance from 1); the script holds
  // 17 significant digits, which read back to the same double; within 4 ulps (EXPECT_DOUBLE_EQ), as the
  // compiler may fold std::log10(1.02) here correctly rounded where the library's log10 is not.
  plot_runs({}, f.options(), {}, {load_margins(f.dir / "gain_b")});
  std::tie(lo, hi) = cbrange(read_text(f.dir / "figs" / "gnuplot" / "stability_map.gp"));
  EXPECT_DOUBLE_EQ(hi, std::log10(1.02));
  EXPECT_EQ(lo, -hi);
}

TEST(StabilityMap, RefusesWhatItCannotDraw) {
  Folders f;
  // Asked for without a margins folder.
  EXPECT_THROW(plot_runs({}, f.options(), {load_sweep(f.dir / "sweep")}), std::invalid_argument);
  // Two margins folders of one name would write the same data files.
  fs::create_directories(f.dir / "other");
  fs::copy(f.dir / "gain_a", f.dir / "other" / "gain_a");
  EXPECT_THROW(plot_runs({}, f.options(), {}, {load_margins(f.dir / "gain_a"), load_margins(f.dir / "other" / "gain_a")}),
               std::invalid_argument);
  // A cell given twice: the message names the cell.
  write_text(f.dir / "gain_b" / "margins_map.csv", "camera_rate,latency,rho\n30,0,0.5\n30,0,0.7\n");
  try {
    plot_runs({}, f.options(), {}, {load_margins(f.dir / "gain_b")});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a second row for (30 Hz, 0 s)"), std::string::npos) << e.what();
  }
  // No map beside margins.json.
  fs::remove(f.dir / "gain_b" / "margins_map.csv");
  EXPECT_THROW(load_margins(f.dir / "gain_b"), std::invalid_argument);
  EXPECT_TRUE(is_margins_folder(f.dir / "gain_b"));
  EXPECT_FALSE(is_margins_folder(f.dir / "sweep"));
}

TEST(StabilityMap, PlotCommandTellsAMarginsFolderFromARunAndASweep) {
  Folders f;
  // Given a margins folder and a sweep folder, `plot` draws the map with the sweep's marks; were
  // either read as a run folder, it would stop at the missing summary.json.
  ASSERT_EQ(testing::cli({"plot", "gain_a", "sweep", "--out", "figs", "--figures", "stability_map", "--format", "png"},
                         f.dir),
            0);
  EXPECT_TRUE(fs::exists(f.dir / "figs" / "stability_map.png"));
  expect_stability_rows(stability_rows(read_text(f.dir / "figs" / "gnuplot" / "stability_map__gain_a__diverged.dat")), {{30, 0.05}});
  // By default, every figure with data: from these two folders, sampling_map and stability_map.
  ASSERT_EQ(testing::cli({"plot", "gain_a", "sweep", "--out", "all", "--format", "png"}, f.dir), 0);
  EXPECT_TRUE(fs::exists(f.dir / "all" / "stability_map.png"));
  EXPECT_TRUE(fs::exists(f.dir / "all" / "sampling_map.png"));
  EXPECT_FALSE(fs::exists(f.dir / "all" / "fig4_xi.png"));
}

}  // namespace
}  // namespace visforce
