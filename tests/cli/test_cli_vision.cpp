// `visforce run` with a rendered camera (camera.source: rendered), through the real binary: a short
// vision_30hz writes camera.csv (a row per frame), camera.mp4, camera.gif and with --save-frames
// camera/frame_NNNN.png, each whole (its format's signature) and no temporary left; summary.json's
// `camera`. Without a usable GL backend (VISFORCE_GL names none) the run exits 5 (the machine lacks
// what the scenario needs) naming VISFORCE_GL and writes nothing; without ffmpeg it exits 5 naming
// it, and no file appears.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <optional>

#include "cli_fixture.hpp"
#include "visforce/config.hpp"

namespace {

using namespace visforce::cli_test;
namespace fs = std::filesystem;

// Sets an environment variable for a scope (the binary inherits it through std::system).
class Env {
 public:
  Env(const char* name, const std::string& value) : name_(name) {
    if (const char* v = std::getenv(name)) old_ = v;
    ::setenv(name, value.c_str(), 1);
  }
  ~Env() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

std::string head(const fs::path& p, std::size_t n) { return read_text(p).substr(0, n); }

// 0.2 s at 30 Hz: frames j = 0 … 6 (t_j = j / 30 <= 0.2).
const std::vector<std::string> kShort = {"--set", "simulation.duration=0.2", "--set", "simulation.output_rate=100"};

TEST_F(CliTest, RenderedRunWritesTheCameraFiles) {
  std::vector<std::string> args = {"run", scenario_path("vision_30hz"), "--out", "res", "--save-frames"};
  args.insert(args.end(), kShort.begin(), kShort.end());
  const CliResult r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path dir = work() / "res";
  expect_no_temporary_files(dir);
  // camera.csv: the header and one row per frame.
  const std::string csv = read_text(dir / "camera.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), visforce::kCameraCsvHeader);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 7) << csv;
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  // The files' signatures: an MP4's first box is ftyp, a GIF starts GIF89a, a PNG with \x89PNG.
  EXPECT_EQ(read_text(dir / "camera.mp4").substr(4, 4), "ftyp");
  EXPECT_EQ(head(dir / "camera.gif", 6), "GIF89a");
  for (int j = 0; j < 7; ++j) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", j);
    ASSERT_TRUE(fs::exists(dir / "camera" / name)) << name;
    EXPECT_EQ(head(dir / "camera" / name, 4), "\x89PNG") << name;
  }
  EXPECT_FALSE(fs::exists(dir / "camera" / "frame_0007.png"));
  const Json s = read_summary(dir / "summary.json");
  ASSERT_TRUE(s.contains("camera")) << s.dump(2);
  EXPECT_EQ(s["camera"]["source"], "rendered");
  EXPECT_EQ(s["camera"]["image_size"], Json({640.0, 480.0}));
  EXPECT_TRUE(s["camera"]["gl"] == "egl" || s["camera"]["gl"] == "osmesa") << s["camera"].dump();
  EXPECT_EQ(s["camera"]["detection"]["frames"], 7);
  EXPECT_EQ(s["sensing"]["frames_captured"], 7);
  EXPECT_TRUE(s["sensing"].contains("frames_target_lost"));
}

#if VISFORCE_HAS_URDF
// visforce plot of a three-dimensional run draws its arm from outside with MuJoCo: arm.mp4, arm.gif
// and arm_strobe.png, listed with the other figures.
TEST_F(CliTest, PlotOfAThreeDimensionalRunRendersItsArm) {
  const CliResult r = run({"run", scenario_path("panda_wall"), "--out", "pw", "--set", "simulation.duration=0.3"});
  ASSERT_EQ(r.status, 0) << r.err;
  const CliResult p = run({"plot", (work() / "pw").string(), "--figures", "arm,s", "--format", "png", "--out", "fig"});
  ASSERT_EQ(p.status, 0) << p.err;
  const fs::path fig = work() / "fig";
  expect_no_temporary_files(fig);
  EXPECT_EQ(read_text(fig / "arm.mp4").substr(4, 4), "ftyp");
  EXPECT_EQ(head(fig / "arm.gif", 6), "GIF89a");
  EXPECT_EQ(head(fig / "arm_strobe.png", 4), "\x89PNG");
  EXPECT_NE(p.out.find("arm_strobe.png"), std::string::npos) << p.out;
  EXPECT_TRUE(fs::exists(fig / "fig5_s.png"));
}

// A three-dimensional run on the rendered camera writes camera.csv (a row per frame, a column per
// joint), its video and the detection's summary, on either plant; on MuJoCo's its analytic twin renders its own
// frames, and the two agree as the model camera's runs do (MujocoSpatialPlant's bounds).
TEST_F(CliTest, ThreeDimensionalRenderedRunWritesItsFrames) {
  const std::vector<std::string> rendered = {"--set", "simulation.duration=0.2", "--set", "sensing={camera: {rate: 30}}",
                                             "--set", "camera.source=rendered"};
  std::vector<std::string> args = {"run", scenario_path("panda_wall"), "--out", "pr"};
  args.insert(args.end(), rendered.begin(), rendered.end());
  const CliResult r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const fs::path dir = work() / "pr";
  expect_no_temporary_files(dir);
  const std::string csv = read_text(dir / "camera.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), visforce::camera_csv_header(7));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 7) << csv;
  EXPECT_EQ(read_text(dir / "camera.mp4").substr(4, 4), "ftyp");
  EXPECT_EQ(head(dir / "camera.gif", 6), "GIF89a");
  const Json s = read_summary(dir / "summary.json");
  EXPECT_EQ(s["camera"]["source"], "rendered");
  EXPECT_EQ(s["camera"]["detection"]["frames_found"], 7);
  args.insert(args.end(), {"--set", "simulation.plant=mujoco"});
  args[3] = "pm";
  const CliResult m = run(args);
  ASSERT_EQ(m.status, 0) << m.err;
  const std::string mujoco_csv = read_text(work() / "pm" / "camera.csv");
  EXPECT_EQ(std::count(mujoco_csv.begin(), mujoco_csv.end(), '\n'), 1 + 7) << mujoco_csv;
  const Json ms = read_summary(work() / "pm" / "summary.json");
  EXPECT_EQ(ms["camera"]["detection"]["frames_found"], 7);
  EXPECT_LT(ms["comparison_with_analytic"]["max_abs_dq"].get<double>(), 1e-4);
}
#endif

// Without --save-frames: no camera/ folder.
#if VISFORCE_HAS_URDF
// A URDF arm's rendered run writes the same files; camera.csv has a column per joint, and the run
// is the same on the MuJoCo plant (whose analytic twin renders its own frames).
TEST_F(CliTest, RenderedRunOnAUrdfArmWritesTheCameraFiles) {
  for (const char* plant : {"analytic", "mujoco"}) {
    const std::string out = std::string("res_") + plant;
    std::vector<std::string> args = {"run", scenario_path("three_link_planar"), "--out", out,
                                     "--set", "camera.source=rendered", "--set", "sensing={}",
                                     "--set", std::string("simulation.plant=") + plant};
    args.insert(args.end(), kShort.begin(), kShort.end());
    const CliResult r = run(args);
    // The three-link arm's first 0.2 s leave the image (exit 3: target_outside_image, target_lost).
    ASSERT_TRUE(r.status == 0 || r.status == 3) << plant << ": " << r.err;
    const fs::path dir = work() / out;
    expect_no_temporary_files(dir);
    const std::string csv = read_text(dir / "camera.csv");
    EXPECT_EQ(csv.substr(0, csv.find('\n')), visforce::camera_csv_header(3)) << plant;
    EXPECT_NE(csv.find(",q1,q2,q3,xo,yo\n"), std::string::npos) << plant;
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 7) << plant << ": " << csv;
    EXPECT_EQ(read_text(dir / "camera.mp4").substr(4, 4), "ftyp") << plant;
    EXPECT_EQ(head(dir / "camera.gif", 6), "GIF89a") << plant;
    const Json s = read_summary(dir / "summary.json");
    ASSERT_TRUE(s.contains("camera")) << s.dump(2);
    EXPECT_EQ(s["camera"]["detection"]["frames"], 7) << plant;
    EXPECT_EQ(s["sensing"]["frames_captured"], 7) << plant;
    EXPECT_TRUE(s["sensing"].contains("frames_target_lost")) << plant;
    EXPECT_EQ(s["camera"].contains("analytic_detection"), std::string(plant) == "mujoco") << plant;
  }
}

// The scene of a URDF arm is MuJoCo's model of it, so what that model refuses (a joint with damping)
// the rendered camera refuses too, on the analytic plant as well: exit 2 naming the key and why, and
// nothing written.
TEST_F(CliTest, RenderedRunOnAUrdfArmMujocoCannotModelExitsTwoNamingIt) {
  std::string urdf = read_text(fs::path(VISFORCE_SOURCE_DIR) / "models" / "three_link_planar.urdf");
  const std::string joint = "<joint name=\"q2\" type=\"revolute\">";
  ASSERT_NE(urdf.find(joint), std::string::npos);
  urdf.insert(urdf.find(joint) + joint.size(), "<dynamics damping=\"0.3\"/>");
  write_text(work() / "damped.urdf", urdf);
  const CliResult r = run({"run", scenario_path("three_link_planar"), "--out", "res", "--set",
                           "arm.urdf=" + (work() / "damped.urdf").string(), "--set", "camera.source=rendered", "--set",
                           "sensing={}", "--set", "simulation.duration=0.1"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("camera.source = rendered: the scene is MuJoCo's model of arm.urdf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("joint 'q2' has damping"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(work() / "res"));
}
#endif

TEST_F(CliTest, RenderedRunWithoutSaveFramesHasNoFrameFolder) {
  std::vector<std::string> args = {"run", scenario_path("vision_30hz"), "--out", "res"};
  args.insert(args.end(), kShort.begin(), kShort.end());
  ASSERT_EQ(run(args).status, 0);
  EXPECT_TRUE(fs::exists(work() / "res" / "camera.mp4"));
  EXPECT_FALSE(fs::exists(work() / "res" / "camera"));
}

TEST_F(CliTest, UnusableGlBackendExitsFiveNamingItAndWritesNothing) {
  const Env gl("VISFORCE_GL", "nonsense");
  const CliResult r = run({"run", scenario_path("vision_30hz"), "--out", "res"});
  EXPECT_EQ(r.status, 5) << r.err;
  EXPECT_NE(r.err.find("VISFORCE_GL"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nonsense"), std::string::npos) << r.err;
  EXPECT_TRUE(listing().empty());
  // The model camera needs no GL: the same variable does not matter to it.
  const CliResult m = run({"run", scenario_path("vision_30hz"), "--out", "model", "--set", "camera.source=model",
                           "--set", "simulation.duration=0.1"});
  EXPECT_EQ(m.status, 0) << m.err;
}

// The two headless backends are two routes to the same rasteriser here (Mesa's llvmpipe): the
// same run on OSMesa writes the same detections and the same trajectory, byte for byte.
TEST_F(CliTest, OsmesaAndEglGiveTheSameRun) {
  std::vector<std::string> args = {"run", scenario_path("vision_30hz"), "--out", "egl"};
  args.insert(args.end(), kShort.begin(), kShort.end());
  const CliResult e = run(args);
  ASSERT_EQ(e.status, 0) << e.err;
  const Env gl("VISFORCE_GL", "osmesa");
  args[3] = "osmesa";
  const CliResult o = run(args);
  ASSERT_EQ(o.status, 0) << o.err;
  for (const char* f : {"camera.csv", "trajectory.csv"}) {
    EXPECT_EQ(read_text(work() / "osmesa" / f), read_text(work() / "egl" / f)) << f;
  }
  EXPECT_NE(read_text(work() / "osmesa" / "summary.json").find("\"gl\": \"osmesa\""), std::string::npos);
}

// A machine without a usable GL: glvnd finds no EGL vendor (no display at all), or Mesa's EGL
// finds no driver (eglInitialize fails). Either way the run stops before it starts, with 5 and a
// message that names EGL, the step that failed and the way out.
TEST_F(CliTest, NoGlContextExitsFiveNamingWhatIsMissing) {
  {
    const Env vendors("__EGL_VENDOR_LIBRARY_FILENAMES", (root() / "no-vendor.json").string());
    const CliResult r = run({"run", scenario_path("vision_30hz"), "--out", "res"});
    EXPECT_EQ(r.status, 5) << r.err;
    EXPECT_NE(r.err.find("EGL"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no display"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("VISFORCE_GL=osmesa"), std::string::npos) << r.err;
  }
  {
    const Env drivers("LIBGL_DRIVERS_PATH", (root() / "no-drivers").string());
    const CliResult r = run({"run", scenario_path("vision_30hz"), "--out", "res"});
    EXPECT_EQ(r.status, 5) << r.err;
    EXPECT_NE(r.err.find("eglInitialize failed"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(listing().empty());
}

TEST_F(CliTest, MissingFfmpegExitsFiveNamingItAndWritesNoFile) {
  const Env path("PATH", (root() / "empty").string());
  std::vector<std::string> args = {"run", scenario_path("vision_30hz"), "--out", "res"};
  args.insert(args.end(), kShort.begin(), kShort.end());
  const CliResult r = run(args);
  EXPECT_EQ(r.status, 5) << r.err;
  EXPECT_NE(r.err.find("cannot start ffmpeg"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("camera.mp4"), std::string::npos) << r.err;
  EXPECT_TRUE(listing().empty()) << "the run folder is removed with what it held";
}

}  // namespace
