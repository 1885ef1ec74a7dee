// sampling_map from a sweep.csv written here by hand: its data files hold the right cells with the
// right edges, diverged cells apart, the continuous runs as the reference; Fig. 6 names the rate and
// latency of sampled runs.
#include <gtest/gtest.h>

#include <unistd.h>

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
using test::read_text;
using test::write_text;

// Rates 15 and 60 Hz, latencies 0 and 10 ms, both modes. Known: (60 Hz, 10 ms) failed (it keeps
// the gain it had when it stopped, which must not be drawn); (15 Hz, 0) has two rows (say two
// random draws), the map shows the larger gain. Unknown: (15 Hz, 10 ms) has no gain. The message
// of row 3 holds a quoted comma, as sweep.csv writes one.
const char* kSweepCsv =
    "index,controller.target_velocity,sensing.camera.rate,sensing.camera.latency,status,empirical_l2_gain,message\n"
    "0,known,15,0,ok,1.5,\n"
    "1,known,15,0,ok,1.75,\n"
    "2,known,15,0.01,ok,2.5,\n"
    "3,known,60,0,assumption_violated,1.25,\"min_Fx, at t = 1\"\n"
    "4,known,60,0.01,failed,40,diverged\n"
    "5,unknown,15,0,ok,3,\n"
    "6,unknown,15,0.01,ok,,\n"
    "7,unknown,60,0,ok,2,\n"
    "8,unknown,60,0.01,ok,8,\n";

struct Folder {
  fs::path dir = fs::temp_directory_path() / ("visforce_sampling_map_" + std::to_string(::getpid()));
  Folder() {
    fs::remove_all(dir);
    fs::create_directories(dir / "sweep");
    write_text(dir / "sweep" / "sweep.csv", kSweepCsv);
  }
  ~Folder() { fs::remove_all(dir); }
};

RunData continuous_run(const std::string& folder, const std::string& loop, double gain) {
  RunData r;
  r.folder = folder;
  r.scenario = "paper_l2_gain_a";
  r.target_velocity = loop;
  r.summary = {{"resolved_scenario", {{"controller", {{"target_velocity", loop}}}}}, {"empirical_l2_gain", gain}};
  return r;
}

/// The rows of a data file as numbers, comments left out.
std::vector<std::vector<double>> sampling_rows(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::vector<double> row;
    double v;
    while (ls >> v) row.push_back(v);
    rows.push_back(row);
  }
  return rows;
}

/// Compares cell rows with expected ones. The edges are midpoints computed in floating point
/// (sqrt(15 · 60) = 30 exactly, 0.01 / 2 exactly, 2 · 0.01 − 0.005 to one rounding): 1e-12 is
/// a few roundings of numbers of order 100.
void expect_sampling_rows(const std::vector<std::vector<double>>& got, const std::vector<std::vector<double>>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    ASSERT_EQ(got[i].size(), want[i].size()) << "row " << i;
    for (std::size_t k = 0; k < want[i].size(); ++k) EXPECT_NEAR(got[i][k], want[i][k], 1e-12) << "row " << i << " column " << k;
  }
}

TEST(SamplingMap, DataFilesHoldEachCellWithItsEdgesAndTheDivergedOnesApart) {
  Folder f;
  PlotOptions o;
  o.out_dir = f.dir;
  o.formats = {FigureFormat::png};
  o.figures = {"sampling_map"};
  const std::vector<RunData> runs = {continuous_run("cont_known", "known", 0.333),
                                     continuous_run("cont_unknown", "unknown", 0.5)};
  plot_runs(runs, o, {load_sweep(f.dir / "sweep")});
  const fs::path g = f.dir / "gnuplot";
  // Rate edges: the geometric midpoint 30 Hz, and 7.5 and 120 Hz outside (as far out on a log axis);
  // latency edges: 5 ms between, -5 and 15 ms outside.
  // Columns: rate, latency, rate_lo, rate_hi, latency_lo, latency_hi, gain.
  expect_sampling_rows(sampling_rows(read_text(g / "sampling_map__sweep__known.dat")),
              {{15, 0, 7.5, 30, -0.005, 0.005, 1.75}, {15, 0.01, 7.5, 30, 0.005, 0.015, 2.5},
               {60, 0, 30, 120, -0.005, 0.005, 1.25}});
  expect_sampling_rows(sampling_rows(read_text(g / "sampling_map__sweep__known__diverged.dat")), {{60, 0.01, 30, 120, 0.005, 0.015}});
  expect_sampling_rows(sampling_rows(read_text(g / "sampling_map__sweep__unknown.dat")),
              {{15, 0, 7.5, 30, -0.005, 0.005, 3}, {60, 0, 30, 120, -0.005, 0.005, 2},
               {60, 0.01, 30, 120, 0.005, 0.015, 8}});
  expect_sampling_rows(sampling_rows(read_text(g / "sampling_map__sweep__unknown__diverged.dat")), {{15, 0.01, 7.5, 30, 0.005, 0.015}});

  const std::string script = read_text(g / "sampling_map.gp");
  // One log colour range over both panels and the references: from the known loop's 0.333 to 8.
  EXPECT_NE(script.find("set logscale cb\n"), std::string::npos);
  // The numbers after `prefix` in the script, read back (they are written to 17 digits).
  auto numbers_after = [&](const std::string& prefix) {
    std::vector<double> v;
    const auto at = script.find(prefix);
    if (at == std::string::npos) return v;
    const char* p = script.c_str() + at + prefix.size();
    for (char* end = nullptr;; p = end + 1) {
      v.push_back(std::strtod(p, &end));
      if (*end != ':') break;
    }
    return v;
  };
  EXPECT_EQ(numbers_after("set cbrange ["), (std::vector<double>{0.333, 8})) << script;
  // Each panel marks its own mode's continuous gain on the colour bar and names its run in the legend.
  EXPECT_EQ(numbers_after("set cbtics add (\"continuous 0.333\" "), std::vector<double>{0.333});
  EXPECT_EQ(numbers_after("set cbtics add (\"continuous 0.5\" "), std::vector<double>{0.5});
  EXPECT_NE(script.find("continuous loop, cont\\\\_unknown: 0.5 (on the colour bar)"), std::string::npos) << script;
  EXPECT_NE(script.find("1 of 4 cells"), std::string::npos);
  const auto [w, h] = testing::png_size(read_text(f.dir / "sampling_map.png"));
  EXPECT_EQ(w, 1400u);  // two panels of 700 px, as src/report/plot_sampling_map.cpp sets
  EXPECT_EQ(h, 680u);
}

TEST(SamplingMap, RefusesWhatItCannotDraw) {
  Folder f;
  PlotOptions o;
  o.out_dir = f.dir;
  o.formats = {FigureFormat::png};
  o.figures = {"sampling_map"};
  const auto sweep = load_sweep(f.dir / "sweep");
  // Two continuous runs of one mode: which one is the reference is not clear.
  EXPECT_THROW(plot_runs({continuous_run("a", "known", 1), continuous_run("b", "known", 2)}, o, {sweep}),
               std::invalid_argument);
  // No sweep.
  EXPECT_THROW(plot_runs({continuous_run("a", "known", 1)}, o), std::invalid_argument);
  // A sweep over something else: the message names the missing column.
  write_text(f.dir / "sweep" / "sweep.csv", "index,sensing.camera.rate,status,empirical_l2_gain,message\n0,30,ok,1,\n");
  try {
    plot_runs({}, o, {load_sweep(f.dir / "sweep")});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sensing.camera.latency"), std::string::npos) << e.what();
  }
}

TEST(SamplingMap, FigSixNamesTheRateAndLatencyOfSampledRuns) {
  Folder f;
  auto run = [](const std::string& folder, const nlohmann::json& sensing) {
    RunData r;
    r.folder = folder;
    r.scenario = "paper_l2_gain_a";
    r.target_velocity = "known";
    r.summary = {{"resolved_scenario", {{"controller", {{"target_velocity", "known"}}}}}};
    if (!sensing.is_null()) r.summary["resolved_scenario"]["sensing"] = sensing;
    r.trajectory.header = {"t", "z"};
    r.trajectory.text = {{"0", "1"}, {"1", "0.5"}};
    return r;
  };
  const std::vector<RunData> runs = {
      run("cont", nullptr), run("s30", {{"control_rate", 1000}, {"camera", {{"rate", 30}, {"latency", 0.033}}}}),
      run("s120", {{"control_rate", 1000}, {"camera", {{"rate", 120}, {"latency", 0}}}})};
  PlotOptions o;
  o.out_dir = f.dir;
  o.formats = {FigureFormat::png};
  o.figures = {"z"};
  plot_runs(runs, o);
  const std::string script = read_text(f.dir / "gnuplot" / "fig6_z.gp");
  // One controller rate: the labels name the camera alone.
  EXPECT_NE(script.find("ls 1 title \"continuous loop\""), std::string::npos) << script;
  // The two sampled runs have colours of their own, neither the continuous loop's style 1.
  EXPECT_NE(script.find("lc rgb \"#000000\" lw 1.5 dt 1 title \"camera 30 Hz, 33 ms late\""), std::string::npos);
  EXPECT_NE(script.find("lc rgb \"#56B4E9\" lw 1.5 dt 1 title \"camera 120 Hz, no latency\""), std::string::npos);
  EXPECT_NE(script.find("set key outside bottom"), std::string::npos) << "the legend below the panel";

  // Two controller rates: the labels name them too.
  std::vector<RunData> two = runs;
  two[2].summary["resolved_scenario"]["sensing"]["control_rate"] = 2000;
  plot_runs(two, o);
  const std::string script2 = read_text(f.dir / "gnuplot" / "fig6_z.gp");
  EXPECT_NE(script2.find("title \"controller 2000 Hz, camera 120 Hz, no latency\""), std::string::npos) << script2;
  EXPECT_NE(script2.find("title \"controller 1000 Hz, camera 30 Hz, 33 ms late\""), std::string::npos);
  EXPECT_NE(script2.find("ls 1 title \"continuous loop\""), std::string::npos);
}

}  // namespace
}  // namespace visforce
