// The rendered camera end to end (docs/vision.md): a scene rendered from a pose and the target
// found in its pixels give the model's image f of (4); a lens the detector knows is undone, one it
// does not know shows as the distortion model predicts; the target is lost when its disc reaches
// the border; and the sampled loop closed on rendered frames ends where the model camera's does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "vision/vision_fixture.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"
#include "visforce/vision/lens.hpp"
#include "visforce/vision/rendered_camera.hpp"

namespace {

using namespace visforce;
using vision_test::pose;
using vision_test::Pose;
using vision_test::scenario;

// ≥ 50 seeded poses over the arm's working range (the paper's runs and beyond), each with the
// target somewhere in view: f uniform over the image less the disc's radius and a 5 px margin,
// and on the near side of the wall (a disc behind the translucent wall changes colour).
std::vector<Pose> grid(const Scenario& sc, int n) {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> q1(1.40, 1.70), q2(-1.70, -1.05), fx(-295, 295), fy(-215, 215);
  const TwoLinkArm arm(sc.plant.arm);
  const double wall = sc.plant.wall.rest_point[0] - 0.02;
  std::vector<Pose> out;
  while (static_cast<int>(out.size()) < n) {
    const Pose p = pose(sc, Vec2(q1(rng), q2(rng)), Vec2(fx(rng), fy(rng)));
    if (p.p_wo[0] < wall) out.push_back(p);
  }
  return out;
}

struct Errors {
  double worst = 0, mean = 0;
};

TEST(RenderedCamera, TheDetectedImageIsTheModelsOverFiftyPoses) {
  const Scenario sc = scenario();
  RenderedCamera camera(sc);
  Errors e;
  const std::vector<Pose> poses = grid(sc, 60);
  for (const Pose& p : poses) {
    const FrameCapture c = camera.capture(0, 0.0, p.q, p.p_wo, p.f);
    ASSERT_TRUE(c.found) << "f = " << p.f.transpose();
    const double err = (c.f - p.f).norm();
    e.worst = std::max(e.worst, err);
    e.mean += err / static_cast<double>(poses.size());
  }
  std::printf("projection, no lens: worst %.4f px, mean %.4f px over %zu poses\n", e.worst, e.mean, poses.size());
  // The disc's image is an exact circle about the projected centre; what is left is the edge's
  // 8x multisampling (coverage in steps of 1/8 along a 126 px rim) and 8-bit colour rounding:
  // measured worst 0.041 px, mean 0.020 px with Mesa's llvmpipe. 0.1 px is the aim, and
  // half of it bounds the mean of errors that have no common direction.
  EXPECT_LT(e.worst, 0.1);
  EXPECT_LT(e.mean, 0.05);
}

TEST(RenderedCamera, AKnownLensIsUndoneAndAnUnknownOneShowsAsPredicted) {
  Scenario sc = scenario();
  const LensDistortion lens{-0.2, 0.05, 0.001, -0.001, 0.0};
  sc.vision.distortion = lens;
  RenderedCamera known(sc);
  sc.vision.assumed_distortion = LensDistortion{};
  RenderedCamera unknown(sc);
  const Camera model(sc.plant.camera);
  const Vec2 c((640 - 1) / 2.0, (480 - 1) / 2.0);
  Errors k, u;
  double largest_shift = 0;
  const std::vector<Pose> poses = grid(sc, 50);
  for (const Pose& p : poses) {
    const FrameCapture a = known.capture(0, 0.0, p.q, p.p_wo, p.f);
    const FrameCapture b = unknown.capture(0, 0.0, p.q, p.p_wo, p.f);
    if (!a.found || !b.found) continue;  // the lens can push a disc near a corner out of view
    const double ea = (a.f - p.f).norm();
    // Without the lens model the detector reports the distorted centroid as it is.
    const Vec2 predicted = model.image_of_pixel(distort_pixel(model.pixel(p.f), c, sc.plant.camera.focal_length, lens));
    const double eb = (b.f - predicted).norm();
    largest_shift = std::max(largest_shift, (predicted - p.f).norm());
    k.worst = std::max(k.worst, ea);
    k.mean += ea / static_cast<double>(poses.size());
    u.worst = std::max(u.worst, eb);
    u.mean += eb / static_cast<double>(poses.size());
  }
  std::printf("lens known: worst %.4f px, mean %.4f px; unknown, against the prediction: worst %.4f px, mean %.4f px "
              "(the lens moves the image by up to %.1f px)\n",
              k.worst, k.mean, u.worst, u.mean, largest_shift);
  // Besides the pinhole case's error: the bilinear resampling of the lens, and the distorted
  // disc being no longer a circle, so that its centroid is not the image of its centre. For a
  // 20 px disc that bias is second order in the lens's local stretch, under 0.05 px for these
  // coefficients over the image: 0.15 px covers both.
  EXPECT_LT(k.worst, 0.15);
  EXPECT_LT(u.worst, 0.15);
  // The lens matters (5.4 px at the farthest target of the grid): the checks are not vacuous.
  EXPECT_GT(largest_shift, 3.0);
}

// The projected disc reaches the border when its centre is one radius from the outermost pixel
// centre; with half the edge pixel's coverage needed to count, the loss comes within ±1 px.
TEST(RenderedCamera, TheTargetIsLostWhenItsDiscReachesTheBorder) {
  const Scenario sc = scenario();
  RenderedCamera camera(sc);
  const Camera model(sc.plant.camera);
  const double r = sc.plant.camera.focal_length * sc.vision.appearance.radius / sc.plant.camera.depth;  // 20 px
  // Towards the left border (−u), the top (−v) and the bottom (+v), at θ = 0 (the wall is on the
  // right): the distance of the disc's edge beyond the border's pixel centres, in 0.1 px steps.
  struct Direction {
    Vec2 unit;
    double border;  // the f coordinate along `unit` of the outermost pixel centres
  };
  for (const Direction& d : {Direction{Vec2(-1, 0), 319.5}, Direction{Vec2(0, 1), 239.5}, Direction{Vec2(0, -1), 239.5}}) {
    double first_lost = NAN;
    for (double beyond = -3.0; beyond <= 3.0; beyond += 0.1) {
      const Pose p = pose(sc, sc.q0, d.unit * (d.border - r + beyond));
      const FrameCapture c = camera.capture(0, 0.0, p.q, p.p_wo, p.f);
      if (!c.found && std::isnan(first_lost)) {
        first_lost = beyond;
        EXPECT_TRUE(c.touches_border);
      }
      if (std::isnan(first_lost)) {
        EXPECT_TRUE(c.found) << "lost " << beyond << " px beyond the border";
      }
    }
    std::printf("lost when the disc's edge is %.1f px beyond the border's pixel centres (direction %g %g)\n",
                first_lost, d.unit[0], d.unit[1]);
    EXPECT_NEAR(first_lost, 0.0, 1.0);
  }
  // Far outside: no blob at all.
  const Pose out = pose(sc, sc.q0, Vec2(-400, 0));
  const FrameCapture c = camera.capture(0, 0.0, out.q, out.p_wo, out.f);
  EXPECT_FALSE(c.found);
  EXPECT_FALSE(c.touches_border);
}

double l2_gain(const SimulationResult& r) {
  return std::sqrt(r.final_state[kZEnergy] / r.final_state[kWEnergy]);
}

// The sampled loop closed on rendered frames against the same loop on the model's image: with a
// detector good to δ ≤ 0.1 px the two loops see images that differ by δ, and the loop turns an
// image error into an equilibrium error through its static gain: c_ey moves by δ, F_ex by none
// (the force loop does not see the image). So final s agree to 0.1 px and 1e-3 N; the L2 gains,
// ratios of energies dominated by the target's ramp, agree to a few per cent.
TEST(RenderedCamera, TheLoopOnRenderedFramesEndsWhereTheModelCamerasDoes) {
  Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/camera_30hz.yaml");
  sc.plant.camera.image_size = kDefaultRenderedImageSize;
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult model = simulate(sc, loop);
  sc.vision.source = CameraSource::rendered;
  RenderedCamera camera(sc);
  const SimulationResult rendered = simulate(sc, loop, &camera);
  ASSERT_EQ(rendered.status, model.status);
  ASSERT_EQ(rendered.camera_frames.size(), rendered.sensing->frames_captured);
  EXPECT_EQ(rendered.sensing->frames_target_lost, 0u);
  double worst = 0;
  for (const CameraFrameRecord& fr : rendered.camera_frames) worst = std::max(worst, (fr.capture.f - fr.f_model).norm());
  LoopSample a, b;
  loop.evaluate(model.final_time, model.final_state, a);
  loop.evaluate(rendered.final_time, rendered.final_state, b);
  std::printf("closed loop: final s model (%.6f, %.6f), rendered (%.6f, %.6f); L2 gain %.4f vs %.4f; "
              "detector's worst error in the loop %.4f px\n",
              a.s[0], a.s[1], b.s[0], b.s[1], l2_gain(model), l2_gain(rendered), worst);
  EXPECT_LT(worst, 0.1);
  EXPECT_NEAR(b.s[0], a.s[0], 1e-3);
  EXPECT_NEAR(b.s[1], a.s[1], 0.1);
  EXPECT_NEAR(l2_gain(rendered) / l2_gain(model), 1.0, 0.03);
}

}  // namespace
