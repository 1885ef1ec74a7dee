// `visforce plot` of a three-dimensional run (docs/three-d.md), from a folder `visforce run` writes
// here: s in six panels from trajectory.csv's own columns, Lemma 1's supply with xᵀBw integrated
// apart, the torques against the URDF's effort limits, and the refusals (planar figures, mixing).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "reproduction_fixture.hpp"
#include "text_files.hpp"
#include "visforce/config.hpp"
#include "visforce/io/run_data.hpp"
#include "visforce/report/plot.hpp"

namespace visforce {
namespace {

using test::fresh_test_folder;
using test::read_text;
namespace fs = std::filesystem;

#if VISFORCE_HAS_URDF

const std::string kSpatialScenarios = VISFORCE_SOURCE_DIR "/scenarios/";

fs::path spatial_folder(const fs::path& dir) {
  EXPECT_EQ(testing::cli({"run", kSpatialScenarios + "panda_wall.yaml", "--out", "pw", "--set", "simulation.duration=1.5"}, dir), 0);
  return dir / "pw";
}

std::vector<std::vector<double>> rows_of(const std::string& text) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream cells(line);
    rows.emplace_back();
    for (double v; cells >> v;) rows.back().push_back(v);
  }
  return rows;
}

TEST(PlotSpatial, TheFiguresOfAThreeDimensionalRunAreDrawnFromItsColumns) {
  const fs::path dir = fresh_test_folder("plot_spatial");
  const fs::path run = spatial_folder(dir);
  const RunData data = load_run(run);
  ASSERT_TRUE(data.spatial);
  PlotOptions o;
  o.out_dir = dir / "fig";
  o.formats = {FigureFormat::png};
  const auto written = plot_folders({run}, o);
  for (const char* f : {"fig4_xi.png", "fig5_s.png", "fig6_z.png", "passivity.png", "torques.png", "image_plane.png"}) {
    EXPECT_TRUE(fs::exists(o.out_dir / f)) << f;
  }
  EXPECT_FALSE(fs::exists(o.out_dir / "arm.gif"));
  // fig5_s: t and the six entries of s, copied from trajectory.csv.
  const auto s = rows_of(read_text(o.out_dir / "gnuplot" / "fig5_s__pw.dat"));
  const CsvTable& t = data.trajectory;
  ASSERT_EQ(s.size(), t.rows());
  ASSERT_EQ(s.front().size(), 7u);
  const std::vector<std::string> names{"t", "sF", "scx", "scy", "eRx", "eRy", "eRz"};
  for (std::size_t k = 0; k < t.rows(); k += 37) {
    for (std::size_t j = 0; j < names.size(); ++j) EXPECT_EQ(s[k][j], *t.number(k, t.column(names[j]))) << k << names[j];
  }
  // passivity: the integral of uᵀν + xᵀBw by the trapezoidal rule, recomputed here from the columns.
  const auto p = rows_of(read_text(o.out_dir / "gnuplot" / "passivity__pw.dat"));
  ASSERT_EQ(p.size(), t.rows());
  double integral = 0;
  const std::size_t ct = t.column("t"), cu = t.column("uv"), cw = t.column("supply_w");
  for (std::size_t k = 1; k < t.rows(); ++k) {
    const double a = *t.number(k - 1, cu) + *t.number(k - 1, cw), b = *t.number(k, cu) + *t.number(k, cw);
    integral += 0.5 * (a + b) * (*t.number(k, ct) - *t.number(k - 1, ct));
  }
  // The same sum in the same order: equal to rounding of its last additions.
  EXPECT_NEAR(p.back()[2], integral, 1e-12 * std::abs(integral));
  // Lemma 1 on the samples: V(T) − V(0) against that integral, to the trapezoidal rule's error
  // on a 200 Hz grid (the ODE's own integrals agree to 1e-12; see SpatialOutput).
  EXPECT_NEAR(p.back()[1], p.back()[2], 1e-2 * std::abs(p.back()[1]));
  // torques: each joint's effort limit from the URDF (87 N m for joints 1-4, 12 N m for 5-7).
  const std::string gp = read_text(o.out_dir / "gnuplot" / "torques.gp");
  EXPECT_NE(gp.find("87 with lines"), std::string::npos);
  EXPECT_NE(gp.find("12 with lines"), std::string::npos);
  EXPECT_NE(gp.find("-87 with lines"), std::string::npos);
}

TEST(PlotSpatial, PlanarFiguresAndMixedFoldersAreRefused) {
  const fs::path dir = fresh_test_folder("plot_spatial_refusals");
  const fs::path run = spatial_folder(dir);
  PlotOptions o;
  o.out_dir = dir / "fig";
  o.formats = {FigureFormat::png};
  o.figures = {"arm"};
  try {
    plot_folders({run}, o);
    FAIL() << "arm drawn for a three-dimensional run";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--figures arm: a three-dimensional arm is rendered by MuJoCo"), std::string::npos)
        << e.what();
  }
  // With a renderer, arm is drawn by it, once per run, stem "arm" for one run, and its files listed.
  std::vector<std::string> stems;
  o.spatial_arm = [&](const RunData& r, const fs::path& out, const std::string& stem) {
    EXPECT_TRUE(r.spatial);
    EXPECT_EQ(out, o.out_dir);
    stems.push_back(stem);
    return std::vector<fs::path>{out / (stem + ".gif")};
  };
  const auto written = plot_folders({run}, o);
  EXPECT_EQ(stems, std::vector<std::string>{"arm"});
  EXPECT_NE(std::find(written.begin(), written.end(), o.out_dir / "arm.gif"), written.end());
  o.spatial_arm = nullptr;
  ASSERT_EQ(testing::cli({"run", kSpatialScenarios + "paper_stability.yaml", "--out", "ps", "--set", "simulation.duration=0.1"}, dir), 0);
  o.figures = {};
  try {
    plot_folders({run, dir / "ps"}, o);
    FAIL() << "planar and three-dimensional runs in one figure";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot share figures"), std::string::npos) << e.what();
  }
}

#endif

}  // namespace
}  // namespace visforce
