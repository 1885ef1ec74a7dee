// camera_video: annotate_frame draws its marks where the pixel convention (Camera::pixel) puts them,
// derived here by hand (u = c_u + f_x, v = c_v − f_y, c = ((W − 1)/2, (H − 1)/2)), and nowhere
// else; write_camera_video without an ffmpeg command, or with one that fails, throws naming it and
// the file, and leaves nothing behind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "text_files.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/vision/camera_video.hpp"
#include "visforce/vision/gl_context.hpp"

namespace visforce {
namespace {

namespace fs = std::filesystem;

constexpr int kW = 640, kH = 480;
constexpr double kCu = (kW - 1) / 2.0, kCv = (kH - 1) / 2.0;
constexpr std::uint8_t kGrey = 128;

Scenario scenario(std::vector<std::string> sets = {}) {
  sets.push_back("camera.source=rendered");
  sets.push_back("simulation.duration=0.1");
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/camera_30hz.yaml", sets);
}

RgbImage grey() {
  RgbImage im(kW, kH);
  std::fill(im.data.begin(), im.data.end(), kGrey);
  return im;
}

bool changed(const RgbImage& im, int u, int v) {
  const auto* p = im.pixel(u, v);
  return p[0] != kGrey || p[1] != kGrey || p[2] != kGrey;
}

// Whether some pixel within `r` px (a square) of (u, v) changed: anti-aliased marks of width 1-2 px
// land on the pixels around a real-valued position.
bool changed_near(const RgbImage& im, double u, double v, int r = 1) {
  const int u0 = static_cast<int>(std::lround(u)), v0 = static_cast<int>(std::lround(v));
  for (int dv = -r; dv <= r; ++dv) {
    for (int du = -r; du <= r; ++du) {
      const int x = u0 + du, y = v0 + dv;
      if (x >= 0 && y >= 0 && x < im.width && y < im.height && changed(im, x, y)) return true;
    }
  }
  return false;
}

bool any_changed(const RgbImage& im, int u0, int v0, int u1, int v1) {
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      if (changed(im, u, v)) return true;
    }
  }
  return false;
}

CameraFrameRecord frame(double theta, bool found) {
  CameraFrameRecord fr;
  fr.j = 37;
  fr.t = 1.234;
  fr.q = Vec2(std::numbers::pi / 2, -std::numbers::pi / 2 + theta);  // θ = q1 + q2
  fr.capture.found = found;
  fr.capture.pixel = Vec2(100, 150);
  fr.capture.f = Vec2(100 - kCu, kCv - 150);
  return fr;
}

TEST(AnnotateFrame, MarksWhereThePixelConventionPutsThem) {
  // c_dy = 50 px and θ = 0.3: f_d = Rᵀ(θ)(0, 50) = (50 sin θ, 50 cos θ).
  const Scenario sc = scenario({"controller.desired_image=50"});
  const double th = 0.3, s = std::sin(th), c = std::cos(th);
  RgbImage im = grey();
  annotate_frame(im, sc, frame(th, true));
  // The cross at the detected centroid (100, 150): its centre and its arms (24 px long).
  EXPECT_TRUE(changed(im, 100, 150));
  EXPECT_TRUE(changed_near(im, 108, 150, 0));
  EXPECT_TRUE(changed_near(im, 100, 142, 0));
  // The ring at f_d, of the target disc's radius there: 0.01 m · 1000 px / 0.5 m = 20 px.
  const double ud = kCu + 50 * s, vd = kCv - 50 * c;
  EXPECT_TRUE(changed_near(im, ud + 20, vd));
  EXPECT_TRUE(changed_near(im, ud, vd - 20));
  // Inside the ring, off the line through its centre: clear.
  EXPECT_FALSE(changed_near(im, ud - 10 * s, vd + 10 * c, 1));
  // The line c_y = c_dy: f(σ) = Rᵀ(θ)(σ, 50) = (σ c + 50 s, −σ s + 50 c), at σ = ±150 px.
  for (const double sigma : {-150.0, 150.0}) {
    EXPECT_TRUE(changed_near(im, kCu + sigma * c + 50 * s, kCv - (-sigma * s + 50 * c))) << "σ = " << sigma;
  }
  // The time, top left.
  EXPECT_TRUE(any_changed(im, 8, 6, 130, 24));
  // Away from every mark: untouched (a corner, a point far from the line and the cross).
  EXPECT_FALSE(changed(im, kW - 5, kH - 5));
  EXPECT_FALSE(changed_near(im, 100, 400, 3));
  // No "target lost" while found.
  EXPECT_FALSE(any_changed(im, 8, 32, 60, 48));
}

TEST(AnnotateFrame, LostFrameHasNoCrossButSaysSo) {
  const Scenario sc = scenario();
  RgbImage im = grey();
  annotate_frame(im, sc, frame(0, false));
  EXPECT_FALSE(changed_near(im, 100, 150, 3)) << "no cross for a frame not found";
  EXPECT_TRUE(any_changed(im, 8, 32, 60, 48)) << "the words target lost";
  // θ = 0, c_dy = 0: f_d = 0, the image centre, and the line is the row v = c_v.
  EXPECT_TRUE(changed_near(im, kCu + 20, kCv));
  EXPECT_TRUE(changed_near(im, 600, kCv));
  EXPECT_FALSE(changed_near(im, 600, kCv + 30, 3));
}

// --- write_camera_video's failures ---------------------------------------------------------------

// Sets PATH for the test's lifetime.
class PathAs {
 public:
  explicit PathAs(const std::string& path) : old_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", path.c_str(), 1);
  }
  ~PathAs() { ::setenv("PATH", old_.c_str(), 1); }

 private:
  std::string old_;
};

std::vector<CameraFrameRecord> frames(int n) {
  std::vector<CameraFrameRecord> out;
  for (int j = 0; j < n; ++j) {
    CameraFrameRecord fr = frame(0, true);
    fr.j = static_cast<std::uint64_t>(j);
    fr.t = j / 30.0;
    out.push_back(fr);
  }
  return out;
}

void expect_empty(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << e.path();
}

TEST(WriteCameraVideo, WithoutFfmpegThrowsNamingItAndWritesNothing) {
  const fs::path dir = test::fresh_test_folder("visforce_camera_video");
  try {
    const PathAs path((dir / "no-such-folder").string());
    write_camera_video(scenario(), frames(3), dir, true);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot start ffmpeg"), std::string::npos) << what;
    EXPECT_NE(what.find("camera.mp4"), std::string::npos) << what;
  }
  expect_empty(dir);
  fs::remove_all(dir);
}

// An ffmpeg that fails: a script of that name first on PATH, exiting 1 with a message.
TEST(WriteCameraVideo, FailedEncodeThrowsWithFfmpegsMessageAndWritesNothing) {
  const fs::path dir = test::fresh_test_folder("visforce_camera_video");
  const fs::path bin = dir / "bin", out = dir / "out";
  fs::create_directories(bin);
  fs::create_directories(out);
  {
    std::ofstream script(bin / "ffmpeg");
    script << "#!/bin/sh\necho 'Unknown encoder libx264' >&2\nexit 1\n";
  }
  fs::permissions(bin / "ffmpeg", fs::perms::owner_all);
  try {
    const PathAs path(bin.string() + ":/usr/bin:/bin");
    write_camera_video(scenario(), frames(3), out, false);
    ADD_FAILURE() << "no exception";
  } catch (const RenderingUnavailable& e) {
    fs::remove_all(dir);
    GTEST_SKIP() << "no GL context here: " << e.what();
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cannot write " + (out / "camera.mp4").string() + ": ffmpeg failed"), std::string::npos) << what;
    EXPECT_NE(what.find("exit status 1"), std::string::npos) << what;
    EXPECT_NE(what.find("Unknown encoder libx264"), std::string::npos) << what;
    EXPECT_NE(what.find("the command was: ffmpeg"), std::string::npos) << what;
  }
  expect_empty(out);
  fs::remove_all(dir);
}

TEST(WriteCameraVideo, RefusesNoFramesAndNoSensing) {
  const fs::path dir = test::fresh_test_folder("visforce_camera_video");
  EXPECT_THROW(write_camera_video(scenario(), std::vector<CameraFrameRecord>{}, dir, false), std::invalid_argument);
  Scenario sc = scenario();
  sc.sensing.reset();
  EXPECT_THROW(write_camera_video(sc, frames(1), dir, false), std::invalid_argument);
  expect_empty(dir);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace visforce
