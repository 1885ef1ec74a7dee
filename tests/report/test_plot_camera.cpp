// The rendered camera in `visforce plot` and `visforce report`, from a run folder written here by
// `visforce run` on the model camera, to which a hand-written camera.csv is added (no rendering):
// image_plane_camera's data against the csv, the detection error and the detected virtual image
// c = R(θ) f recomputed here, the lost frames apart; and the report's section "The rendered camera"
// with its table read from the summaries.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>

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
using test::write_text;

const std::string kScenarios = VISFORCE_SOURCE_DIR "/scenarios/";

// Four frames: 0, 1 and 3 found, 2 lost (no target: empty cells).
const char* kCameraCsv =
    "j,t,found,touches_border,u,v,area,fx,fy,fx_model,fy_model,q1,q2,xo,yo\n"
    "0,0,1,0,329.5,219.5,1256,10,20,10.5,19,1.5,-1.2,0.3,0.3\n"
    "1,0.033333333333333333,1,0,330.5,218.5,1256,11,21,11.25,21.5,1.5,-1.1,0.3,0.3017\n"
    "2,0.066666666666666666,0,0,,,0,,,12,22,1.5,-1.0,0.3,0.3033\n"
    "3,0.1,1,0,332.5,216.5,1256,13,23,13,23,1.5,-0.9,0.3,0.305\n";

fs::path rendered_folder(const fs::path& dir, const std::string& name) {
  EXPECT_EQ(testing::cli({"run", kScenarios + "vision_30hz.yaml", "--out", name, "--set", "camera.source=model", "--set",
                          "simulation.duration=0.1", "--set", "simulation.output_rate=100"},
                         dir),
            0);
  write_text(dir / name / "camera.csv", kCameraCsv);
  return dir / name;
}

std::vector<std::vector<double>> camera_rows(const std::string& text) {
  std::vector<std::vector<double>> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    out.emplace_back();
    for (double v; ls >> v;) out.back().push_back(v);
  }
  return out;
}

TEST(PlotCamera, DetectedAgainstModelFromCameraCsv) {
  const fs::path dir = fresh_test_folder("visforce_plot_camera");
  const RunData run = load_run(rendered_folder(dir, "vis"));
  ASSERT_TRUE(run.camera.has_value());
  PlotOptions o;
  o.out_dir = dir / "figs";
  o.formats = {FigureFormat::png};
  o.figures = {"image_plane"};
  plot_runs({run}, o);
  EXPECT_TRUE(fs::exists(dir / "figs" / "image_plane.png"));
  EXPECT_TRUE(fs::exists(dir / "figs" / "image_plane_camera.png"));

  // Found frames: t, fx, fy, fx_model, fy_model and ‖f − f_model‖ (by hand: √(0.25 + 1), √(0.0625 +
  // 0.25), 0).
  const auto found = camera_rows(read_text(dir / "figs" / "gnuplot" / "image_plane_camera__vis.dat"));
  ASSERT_EQ(found.size(), 3u);
  const double expected[3][6] = {{0, 10, 20, 10.5, 19, std::sqrt(1.25)},
                                 {1 / 30.0, 11, 21, 11.25, 21.5, std::sqrt(0.3125)},
                                 {0.1, 13, 23, 13, 23, 0}};
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(found[i].size(), 6u);
    // Copied from 17-digit text, or one hypot of short decimals: equal to a few ulps.
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(found[i][k], expected[i][k], 1e-15) << "row " << i << " column " << k;
  }
  // The lost frame, at the model's f.
  const auto lost = camera_rows(read_text(dir / "figs" / "gnuplot" / "image_plane_camera__vis__lost.dat"));
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_NEAR(lost[0][0], 2 / 30.0, 1e-15);
  EXPECT_EQ(lost[0][1], 12);
  EXPECT_EQ(lost[0][2], 22);
  // The detections in the virtual image plane: c = R(q1 + q2) f.
  const auto c = camera_rows(read_text(dir / "figs" / "gnuplot" / "image_plane__vis__detected.dat"));
  ASSERT_EQ(c.size(), 3u);
  const double f[3][3] = {{10, 20, 0.3}, {11, 21, 0.4}, {13, 23, 0.6}};  // fx, fy, θ
  for (int i = 0; i < 3; ++i) {
    const double cs = std::cos(f[i][2]), sn = std::sin(f[i][2]);
    // θ = 1.5 + q2 is rounded once: a few ulps of 20 px.
    EXPECT_NEAR(c[i][0], cs * f[i][0] - sn * f[i][1], 1e-12);
    EXPECT_NEAR(c[i][1], sn * f[i][0] + cs * f[i][1], 1e-12);
  }
  fs::remove_all(dir);
}

// A run without camera.csv: image_plane draws no camera figure, and its data file no detections.
TEST(PlotCamera, ModelRunsHaveNoCameraFigure) {
  const fs::path dir = fresh_test_folder("visforce_plot_camera");
  ASSERT_EQ(testing::cli({"run", kScenarios + "camera_30hz.yaml", "--out", "m", "--set", "simulation.duration=0.1"}, dir),
            0);
  PlotOptions o;
  o.out_dir = dir / "figs";
  o.formats = {FigureFormat::png};
  o.figures = {"image_plane"};
  plot_runs({load_run(dir / "m")}, o);
  EXPECT_TRUE(fs::exists(dir / "figs" / "image_plane.png"));
  EXPECT_FALSE(fs::exists(dir / "figs" / "image_plane_camera.png"));
  EXPECT_FALSE(fs::exists(dir / "figs" / "gnuplot" / "image_plane__m__detected.dat"));
  fs::remove_all(dir);
}

TEST(ReportVision, TheSectionTabulatesTheRunsOfVision) {
  const fs::path dir = fresh_test_folder("visforce_report_vision");
  ASSERT_EQ(testing::cli({"run", kScenarios + "paper_stability.yaml", "--out", "paper_stability", "--set",
                          "simulation.duration=0.2"},
                         dir),
            0);
  ASSERT_EQ(testing::cli({"run", kScenarios + "vision_30hz.yaml", "--out", "vision/vision_30hz_model", "--set",
                          "camera.source=model", "--set", "simulation.duration=0.2"},
                         dir),
            0);
  write_text(dir / "vision" / "vision_30hz_model" / "camera.gif", "GIF89a");
  ReportOptions o;
  o.dir = dir;
  write_report(o);
  const std::string md = read_text(dir / "report.md");
  const auto at = md.find("## The rendered camera");
  ASSERT_NE(at, std::string::npos);
  const RunData r = load_run(dir / "vision" / "vision_30hz_model");
  char gain[32];
  std::snprintf(gain, sizeof gain, "%.4g", r.summary.at("empirical_l2_gain").get<double>());
  const std::string row = "| `vision_30hz_model` | model | " + std::string(gain) + " |";
  EXPECT_NE(md.find(row, at), std::string::npos) << row << "\n" << md.substr(at, 2000);
  EXPECT_NE(md.find("vision/vision_30hz_model/camera.gif", at), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace visforce
