// Pictures of the three-dimensional scene (vision/spatial_scene_renderer.hpp, vision/arm_video.hpp,
// vision/spatial_rendered_camera.hpp): the flange camera's view puts the target disc where the task's
// camera model says, the same pose gives the same bytes, the outside view shows the arm and the
// target, the loop closed on the rendered pixels follows the model camera's, and the arm's figures
// are written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/io/spatial_scenario_file.hpp"
#include "visforce/spatial/spatial_loop.hpp"
#include "visforce/spatial/spatial_sampled_simulation.hpp"
#include "visforce/vision/arm_video.hpp"
#include "visforce/vision/spatial_rendered_camera.hpp"
#include "visforce/vision/spatial_scene_renderer.hpp"
#endif

namespace {

#if VISFORCE_HAS_URDF
using namespace visforce;

SpatialScenario panda() { return load_spatial_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/panda_wall.yaml"); }

// The centroid and count of the disc's pixels (red, by plain thresholds: an independent check, not
// the detector).
Eigen::Vector2d red_centroid(const RgbImage& im, double& count) {
  double su = 0, sv = 0;
  count = 0;
  for (int v = 0; v < im.height; ++v) {
    for (int u = 0; u < im.width; ++u) {
      const std::uint8_t* p = im.pixel(u, v);
      if (p[0] > 150 && p[1] < 90 && p[2] < 90) {
        count += 1;
        su += u;
        sv += v;
      }
    }
  }
  return {su / count, sv / count};
}

// The disc's image by the pinhole model of the task's camera, as a polygon of its rim's 720 points:
// its area centroid in pixels, (c_u + f_x, c_v + f_y) with v down along the optical frame's y.
// Perspective moves it off the image of the disc's centre (by about a pixel here: the disc is 1 cm
// across at some 7.5 cm), so the centre's image is not the reference.
// A picture of 1280 × 960 at λ: the disc, some 270 px across, stays inside it wherever the offsets
// below take it. (c_u, c_v) is its centre.
constexpr int kWide = 1280, kHigh = 960;
const Eigen::Vector2d kCentre(0.5 * (kWide - 1), 0.5 * (kHigh - 1));

Eigen::Vector2d rim_centroid(const SpatialScenario& sc, const FramePose& camera, const Eigen::Vector3d& p_o) {
  const double kRadius = sc.target_radius;  // the MJCF's disc
  constexpr int kRim = 720;
  std::vector<Eigen::Vector2d> rim;
  for (int k = 0; k < kRim; ++k) {
    const double a = 2 * M_PI * k / kRim;
    const Eigen::Vector3d p = p_o + kRadius * (std::cos(a) * sc.task.R_d.col(0) + std::sin(a) * sc.task.R_d.col(1));
    const Eigen::Vector3d r = camera.R.transpose() * (p - camera.p);
    rim.emplace_back(kCentre[0] + sc.task.focal_length * r[0] / r[2], kCentre[1] + sc.task.focal_length * r[1] / r[2]);
  }
  double area = 0, cu = 0, cv = 0;
  for (int k = 0; k < kRim; ++k) {
    const Eigen::Vector2d& a = rim[static_cast<std::size_t>(k)];
    const Eigen::Vector2d& b = rim[static_cast<std::size_t>((k + 1) % kRim)];
    const double cross = a[0] * b[1] - b[0] * a[1];
    area += cross;
    cu += (a[0] + b[0]) * cross;
    cv += (a[1] + b[1]) * cross;
  }
  return {cu / (3 * area), cv / (3 * area)};
}

// At q(0) and at seeded joint offsets, with the target where the run puts it and 3 mm away (a 1 cm
// disc, radius set here, for a large blob): the
// rendered disc's binary centroid is the pinhole model's within 0.2 px (measured: 0.05 px, the rim's
// pixelisation and the renderer's anti-aliasing; a half-pixel error of the convention would fail).
TEST(SpatialSceneRenderer, TheDiscLandsWhereTheTasksCameraPutsIt) {
  SpatialScenario sc = panda();
  sc.target_radius = 0.01;
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  const WallTask& task = loop.plant();
  WallTaskData d = task.make_data();
  SpatialSceneRenderer renderer(sc, SpatialView::eye_in_hand, kWide, kHigh);
  ASSERT_EQ(renderer.dof(), 7);
  std::mt19937 gen(811);
  std::uniform_real_distribution<double> offset(-0.01, 0.01);
  const auto T = sc.task.R_d.leftCols<2>();
  for (int i = 0; i < 4; ++i) {
    Eigen::VectorXd q = sc.q0;
    if (i > 0) {
      for (int j = 0; j < 7; ++j) q[j] += offset(gen);
    }
    const Eigen::Vector3d p_o =
        target_position(sc.task, sc.plant.target, 0.0) + T * Eigen::Vector2d(0.003 * (i % 2), -0.003 * (i / 2));
    task.evaluate(q, Eigen::VectorXd::Zero(7), p_o, d);
    double n = 0;
    const Eigen::Vector2d c = red_centroid(renderer.render(q, p_o), n);
    const Eigen::Vector2d expected = rim_centroid(sc, d.camera, p_o);
    ASSERT_GT(n, 1000) << "the disc is in the picture at " << i;
    EXPECT_NEAR(c[0], expected[0], 0.2) << i;
    EXPECT_NEAR(c[1], expected[1], 0.2) << i;
    // The centre's image, f of the task's model, is within the perspective's shift of it.
    EXPECT_LT((expected - (kCentre + d.image)).norm(), 3.0) << i;
  }
}

TEST(SpatialSceneRenderer, TheSamePoseGivesTheSameBytes) {
  const SpatialScenario sc = panda();
  SpatialSceneRenderer renderer(sc, SpatialView::outside, 320, 240);
  const Eigen::Vector3d p_o = target_position(sc.task, sc.plant.target, 0.0);
  const RgbImage first = renderer.render(sc.q0, p_o);
  Eigen::VectorXd q = sc.q0;
  q[0] += 0.3;
  const RgbImage moved = renderer.render(q, p_o);
  EXPECT_NE(moved.data, first.data) << "the arm moved";
  EXPECT_EQ(renderer.render(sc.q0, p_o).data, first.data);
  SpatialSceneRenderer other(sc, SpatialView::outside, 320, 240);
  EXPECT_EQ(other.render(sc.q0, p_o).data, first.data);
}

// From outside the arm's links (dark blue), the target (red) and the light background are all in the
// picture, and the flange camera's view shows neither the arm nor the floor.
TEST(SpatialSceneRenderer, TheOutsideViewShowsTheArmAndTheTarget) {
  SpatialScenario sc = panda();
  sc.target_radius = 0.01;  // a few pixels' disc from 1.8 m
  const Eigen::Vector3d p_o = target_position(sc.task, sc.plant.target, 0.0);
  const auto count = [](const RgbImage& im, auto&& is) {
    int n = 0;
    for (int v = 0; v < im.height; ++v) {
      for (int u = 0; u < im.width; ++u) n += is(im.pixel(u, v)) ? 1 : 0;
    }
    return n;
  };
  const auto arm = [](const std::uint8_t* p) { return p[2] > p[0] + 30 && p[2] < 200 && p[0] < 120; };
  const auto light = [](const std::uint8_t* p) { return p[0] > 200 && p[1] > 200 && p[2] > 200; };
  SpatialSceneRenderer outside(sc, SpatialView::outside, 640, 480);
  const RgbImage& o = outside.render(sc.q0, p_o);
  EXPECT_GT(count(o, arm), 5000);
  EXPECT_GT(count(o, light), 50000);
  double red = 0;
  (void)red_centroid(o, red);
  EXPECT_GT(red, 5);
  SpatialSceneRenderer eye(sc, SpatialView::eye_in_hand, 640, 480);
  EXPECT_EQ(count(eye.render(sc.q0, p_o), arm), 0);
  EXPECT_THROW(SpatialSceneRenderer(sc, SpatialView::outside, 8, 480), std::invalid_argument);
}

// The loop closed on the pixels: panda_wall's first 1.5 s at 1 kHz with a 30 Hz camera 33 ms late, its
// frames rendered and the 4 mm disc found in them, against the same loop on the task's image. Every
// frame is found, its image within 1 px of the model's (measured over 10 s: mean 0.17, max 0.40 px,
// the disc's perspective shift and its rim's pixels), and the two runs' joints within 2e-4 rad
// (measured 9e-5 over these 1.5 s, 1.8e-4 over 10 s).
TEST(SpatialRenderedCamera, TheLoopOnThePixelsIsTheModelCamerasLoop) {
  SpatialScenario sc = panda();
  sc.simulation.duration = 1.5;
  SensingOptions o;
  o.camera.rate = 30;
  o.camera.latency = 0.033;
  sc.sensing = o;
  sc.torque_limit = Eigen::VectorXd::Constant(7, INFINITY);
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  SpatialRenderedCamera camera(sc);
  const SpatialState x0 = spatial_initial_state(sc, loop);
  const SpatialSimulationResult rendered = simulate_sampled(loop, x0, sc.simulation, o, sc.torque_limit, &camera);
  const SpatialSimulationResult model = simulate_sampled(loop, x0, sc.simulation, o, sc.torque_limit);
  ASSERT_EQ(rendered.status, RunStatus::ok);
  ASSERT_EQ(rendered.camera_frames.size(), 46u);
  EXPECT_TRUE(model.camera_frames.empty());
  double worst_f = 0;
  for (const ChainCameraFrameRecord& f : rendered.camera_frames) {
    EXPECT_TRUE(f.capture.found) << f.j;
    worst_f = std::max(worst_f, (f.capture.f - f.f_model).norm());
  }
  EXPECT_LT(worst_f, 1.0);
  ASSERT_EQ(rendered.samples.size(), model.samples.size());
  double dq = 0;
  for (std::size_t k = 0; k < model.samples.size(); ++k) {
    dq = std::max(dq, (rendered.samples[k].q - model.samples[k].q).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(dq, 2e-4);
  EXPECT_GT(dq, 0.0) << "the frames are the pictures', not the model's";
}

// 0.4 s of poses: 11 frames at 25 per second (0 … 0.4 s), the GIF and the strobe's PNG, and nothing
// left under a temporary name; a ragged track is refused before anything is written.
TEST(SpatialArmFigures, WritesTheAnimationAndTheStrobe) {
  const SpatialScenario sc = panda();
  SpatialArmTrack track;
  for (int k = 0; k <= 80; ++k) {
    Eigen::VectorXd q = sc.q0;
    q[0] += 0.5 * k / 80.0;
    track.t.push_back(k * 0.005);
    track.q.push_back(q);
    track.p_o.push_back(target_position(sc.task, sc.plant.target, 0.0));
  }
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "visforce_spatial_arm_figures";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_spatial_arm_figures(sc, track, dir);
  for (const char* f : {"arm.mp4", "arm.gif", "arm_strobe.png"}) {
    EXPECT_GT(std::filesystem::file_size(dir / f), 1000u) << f;
  }
  std::ifstream png(dir / "arm_strobe.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 3);
  const std::string probe = "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames "
                            "-of csv=p=0 " + (dir / "arm.mp4").string() + " > " + (dir / "frames.txt").string();
  ASSERT_EQ(std::system(probe.c_str()), 0);
  std::ifstream frames(dir / "frames.txt");
  int n = 0;
  frames >> n;
  EXPECT_EQ(n, 11);
  track.p_o.pop_back();
  EXPECT_THROW(write_spatial_arm_figures(sc, track, dir, "ragged"), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "ragged.mp4"));
  std::filesystem::remove_all(dir);
}
#endif

}  // namespace
