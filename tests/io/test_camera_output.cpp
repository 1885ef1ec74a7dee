// What a rendered camera's run writes, from a synthetic frame source (no rendering): camera.csv
// (its header, a row per frame, 17-digit numbers that read back exactly, empty cells for a lost
// frame's detection), summary.json's sensing.frames_target_lost / first_target_lost for a rendered
// camera only, detection_summary's counts and errors against a hand computation, the `camera`
// object's place before "events", and load_run reading camera.csv back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "visforce/core/camera.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/run_data.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace {

using namespace visforce;

// The model's image offset by a fixed error; frame 3 without a target, frame 5 on the border.
class OffsetSource final : public FrameSource {
 public:
  explicit OffsetSource(const Camera& camera) : camera_(camera) {}
  static constexpr double kDx = 0.25, kDy = -0.5;
  FrameCapture capture(std::uint64_t j, double, const Eigen::Ref<const Eigen::VectorXd>&, const Vec2&,
                       const Vec2& f_model) noexcept override {
    FrameCapture c;
    c.f = f_model + Vec2(kDx, kDy);
    c.pixel = camera_.pixel(c.f);
    c.area = 1256.5;
    if (j == 3) {
      c = FrameCapture{};
      c.found = false;
    } else if (j == 5) {
      c.found = false;
      c.touches_border = true;
      c.area = 600;
    }
    return c;
  }

 private:
  Camera camera_;
};

Scenario rendered(std::vector<std::string> sets = {}) {
  // Frames 0 … 9 at 30 Hz. First, so that a case's own overrides (camera.source=model) win.
  sets.insert(sets.begin(), {"simulation.duration=0.3", "camera.source=rendered", "camera.image_size=[640, 480]"});
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/camera_30hz.yaml", sets);
}

struct RenderedRun {
  Scenario sc;
  SimulationResult r;
  nlohmann::ordered_json summary;
};

RenderedRun rendered_run(const Scenario& sc) {
  const ClosedLoop loop = make_closed_loop(sc);
  OffsetSource source{Camera(sc.plant.camera)};
  RenderedRun out{sc, simulate(sc, loop, &source), {}};
  out.summary = run_summary(sc, loop, out.r);
  return out;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

TEST(CameraCsv, OneRowPerFrameWithExactNumbers) {
  const RenderedRun x = rendered_run(rendered());
  ASSERT_EQ(x.r.camera_frames.size(), 10u);
  std::istringstream in(camera_csv(x.r.camera_frames));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "j,t,found,touches_border,u,v,area,fx,fy,fx_model,fy_model,q1,q2,xo,yo");
  std::size_t k = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(k, x.r.camera_frames.size());
    const CameraFrameRecord& fr = x.r.camera_frames[k];
    const auto c = cells(line);
    ASSERT_EQ(c.size(), 15u) << line;
    EXPECT_EQ(c[0], std::to_string(fr.j));
    // 17 significant digits: every double reads back to itself.
    EXPECT_EQ(std::strtod(c[1].c_str(), nullptr), fr.t);
    EXPECT_EQ(std::strtod(c[9].c_str(), nullptr), fr.f_model[0]);
    EXPECT_EQ(std::strtod(c[10].c_str(), nullptr), fr.f_model[1]);
    EXPECT_EQ(std::strtod(c[11].c_str(), nullptr), fr.q[0]);
    EXPECT_EQ(std::strtod(c[14].c_str(), nullptr), fr.p_wo[1]);
    EXPECT_EQ(std::strtod(c[6].c_str(), nullptr), fr.capture.area);
    if (fr.j == 3 || fr.j == 5) {
      EXPECT_EQ(c[2], "0");
      EXPECT_EQ(c[3], fr.j == 5 ? "1" : "0");
      for (const int i : {4, 5, 7, 8}) EXPECT_EQ(c[i], "") << "column " << i << " of frame " << fr.j;
    } else {
      EXPECT_EQ(c[2], "1");
      EXPECT_EQ(c[3], "0");
      EXPECT_EQ(std::strtod(c[4].c_str(), nullptr), fr.capture.pixel[0]);
      EXPECT_EQ(std::strtod(c[5].c_str(), nullptr), fr.capture.pixel[1]);
      EXPECT_EQ(std::strtod(c[7].c_str(), nullptr), fr.capture.f[0]);
      EXPECT_EQ(std::strtod(c[8].c_str(), nullptr), fr.capture.f[1]);
    }
    EXPECT_EQ(line.find("nan"), std::string::npos) << line;
    ++k;
  }
  EXPECT_EQ(k, x.r.camera_frames.size());
}

TEST(CameraCsv, WrittenAtomically) {
  const RenderedRun x = rendered_run(rendered());
  const auto dir = std::filesystem::path(::testing::TempDir()) / "camera_csv_atomic";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_camera_csv(dir / "camera.csv", x.r.camera_frames);
  std::ifstream in(dir / "camera.csv");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), camera_csv(x.r.camera_frames));
  // Only the file itself: no temporary left beside it.
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += e.is_regular_file();
  EXPECT_EQ(n, 1);
}

TEST(CameraSummary, SensingCountsTheTargetLost) {
  const RenderedRun x = rendered_run(rendered());
  const auto& s = x.summary.at("sensing");
  EXPECT_EQ(s.at("frames_target_lost").get<int>(), 2);
  // t_3 = 3 / 30 s, the first frame the source lost.
  EXPECT_DOUBLE_EQ(s.at("first_target_lost").get<double>(), 3.0 / 30.0);
  EXPECT_GE(s.at("frames_lost").get<int>(), 2);
}

// A rendered camera that never loses the target: first_target_lost is null, not -1.
TEST(CameraSummary, FirstTargetLostIsNullWhenNone) {
  class Exact final : public FrameSource {
    FrameCapture capture(std::uint64_t, double, const Eigen::Ref<const Eigen::VectorXd>&, const Vec2&,
                         const Vec2& f) noexcept override {
      FrameCapture c;
      c.f = f;
      return c;
    }
  } exact;
  const Scenario sc = rendered();
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult r = simulate(sc, loop, &exact);
  const auto j = run_summary(sc, loop, r);
  EXPECT_EQ(j.at("sensing").at("frames_target_lost").get<int>(), 0);
  EXPECT_TRUE(j.at("sensing").at("first_target_lost").is_null());
}

// The model camera's summary has neither key: its summary.json stays what it was.
TEST(CameraSummary, ModelCameraSummaryHasNoneOfTheKeys) {
  const Scenario sc = rendered({"camera.source=model"});
  const ClosedLoop loop = make_closed_loop(sc);
  const auto j = run_summary(sc, loop, simulate(sc, loop));
  EXPECT_FALSE(j.at("sensing").contains("frames_target_lost"));
  EXPECT_FALSE(j.at("sensing").contains("first_target_lost"));
  EXPECT_FALSE(j.contains("camera"));
}

TEST(CameraSummary, DetectionAgainstAHandComputation) {
  const RenderedRun x = rendered_run(rendered());
  const auto d = detection_summary(x.r.camera_frames);
  EXPECT_EQ(d.at("frames").get<int>(), 10);
  EXPECT_EQ(d.at("frames_found").get<int>(), 8);
  EXPECT_EQ(d.at("frames_on_border").get<int>(), 1);
  EXPECT_EQ(d.at("frames_without_target").get<int>(), 1);
  // Every found frame is off by (0.25, −0.5) px: ‖·‖ = √0.3125. Rounding in f_model + offset − f_model
  // is below 1e-12 px for |f| < 1000 px.
  const double e = std::sqrt(0.3125);
  EXPECT_NEAR(d.at("mean_error_px").get<double>(), e, 1e-12);
  EXPECT_NEAR(d.at("max_error_px").get<double>(), e, 1e-12);
  const auto none = detection_summary(std::vector<CameraFrameRecord>{});
  EXPECT_TRUE(none.at("mean_error_px").is_null());
  EXPECT_TRUE(none.at("max_error_px").is_null());
}

TEST(CameraSummary, CameraObjectGoesBeforeTheEvents) {
  RenderedRun x = rendered_run(rendered());
  insert_before_events(x.summary, "camera", camera_summary(x.sc, x.r, "egl", "llvmpipe"));
  std::vector<std::string> keys;
  for (auto it = x.summary.begin(); it != x.summary.end(); ++it) keys.push_back(it.key());
  const auto cam = std::find(keys.begin(), keys.end(), "camera");
  ASSERT_NE(cam, keys.end());
  ASSERT_NE(cam + 1, keys.end());
  EXPECT_EQ(*(cam + 1), "events");
  const auto& c = x.summary.at("camera");
  EXPECT_EQ(c.at("source"), "rendered");
  EXPECT_EQ(c.at("image_size"), nlohmann::ordered_json({640.0, 480.0}));
  EXPECT_EQ(c.at("gl"), "egl");
  EXPECT_EQ(c.at("renderer"), "llvmpipe");
  EXPECT_EQ(c.at("detection"), detection_summary(x.r.camera_frames));
}

// --- reading it back ---------------------------------------------------------------------------

std::filesystem::path write_folder(const std::string& name, const RenderedRun& x, bool camera) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_trajectory_csv(dir / "trajectory.csv", x.r);
  write_file_atomically(dir / "summary.json", x.summary.dump(2));
  if (camera) write_camera_csv(dir / "camera.csv", x.r.camera_frames);
  return dir;
}

TEST(CameraRunData, LoadRunReadsCameraCsv) {
  const RenderedRun x = rendered_run(rendered());
  const RunData d = load_run(write_folder("camera_run", x, true));
  EXPECT_EQ(d.camera_source, "rendered");
  ASSERT_TRUE(d.camera.has_value());
  ASSERT_EQ(d.camera->rows(), x.r.camera_frames.size());
  const std::size_t fx = d.camera->column("fx"), found = d.camera->column("found");
  for (std::size_t k = 0; k < d.camera->rows(); ++k) {
    const CameraFrameRecord& fr = x.r.camera_frames[k];
    EXPECT_EQ(d.camera->number(k, found), fr.capture.found ? 1.0 : 0.0);
    if (fr.capture.found) {
      EXPECT_EQ(d.camera->number(k, fx), fr.capture.f[0]);
    } else {
      EXPECT_FALSE(d.camera->number(k, fx).has_value());
    }
  }
}

TEST(CameraRunData, NoCameraCsvNoCamera) {
  RenderedRun x = rendered_run(rendered({"camera.source=model"}));
  const RunData d = load_run(write_folder("model_run", x, false));
  EXPECT_EQ(d.camera_source, "model");
  EXPECT_FALSE(d.camera.has_value());
}

TEST(CameraRunData, CameraCsvWithoutAColumnIsRefused) {
  const RenderedRun x = rendered_run(rendered());
  const auto dir = write_folder("camera_run_bad", x, false);
  {
    std::ofstream out(dir / "camera.csv");
    out << "j,t,found\n0,0,1\n";
  }
  try {
    load_run(dir);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera.csv: no column touches_border"), std::string::npos) << e.what();
  }
}

}  // namespace
