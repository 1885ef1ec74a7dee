// The rendered camera end to end (docs/vision.md): a scene rendered from a pose and the target
// found in its pixels give the model's image f of (4); a lens the detector knows is undone, one it
// does not know shows as the distortion model predicts; the target is lost when its disc reaches
// the border; and the sampled loop closed on rendered frames ends where the model camera's does. On a
// URDF arm (arm.urdf) the scene is the chain's MJCF: on models/two_link.urdf its rendered run is the
// closed-form arm's, on the three-link arm its frames give the model's image and its loop follows
// the target, on either plant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "vision/vision_fixture.hpp"
#include "visforce/config.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/run/run_scenario.hpp"
#include "visforce/sim/sampled_simulation.hpp"
#include "visforce/vision/lens.hpp"
#include "visforce/vision/rendered_camera.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/chain/chain_scenario.hpp"
#include "visforce/chain/planar_chain.hpp"
#include "visforce/robot/robot_model.hpp"
#endif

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

#if VISFORCE_HAS_URDF

// camera_30hz with the rendered camera, as scenarios/vision_30hz.yaml has it.
Scenario rendered_camera_30hz() {
  Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/camera_30hz.yaml");
  sc.plant.camera.image_size = kDefaultRenderedImageSize;
  sc.vision.source = CameraSource::rendered;
  return sc;
}

// The closed-form arm's rendered run and the same scenario's on models/two_link.urdf: the chain's
// loop is the closed form's to rounding (docs/planar-chain.md: |Δq| ~ 1e-14 rad), and the two MJCFs
// put the same geoms (the target, the background, the wall) and the camera at the same pose, the
// camera through the URDF's optical frame. Rendering is in single precision, so poses 1e-14 apart are
// the same floats nearly always: measured, every frame's centroid, area and image are bit-identical
// (llvmpipe). The tolerance allows for a pose that rounds to the neighbouring float: one of the 8
// samples of one rim pixel flipped moves a 20 px disc's centroid by about (1/8) · 20 px / 1257 px²
// ≈ 0.002 px; 0.01 px is five of them.
TEST(RenderedCamera, OnTheTwoLinkUrdfTheRenderedRunIsTheClosedFormArmsOne) {
  const Scenario sc = rendered_camera_30hz();
  const Scenario urdf = vision_test::on_two_link_urdf(sc);
  RenderedCamera camera(sc), chain_camera(urdf);
  ASSERT_EQ(chain_camera.renderer().dof(), 2);
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult a = simulate(sc, loop, &camera);
  const ChainClosedLoop chain_loop = make_chain_loop(urdf);
  const ChainSimulationResult b = simulate(urdf, chain_loop, &chain_camera);
  ASSERT_EQ(a.status, RunStatus::ok);
  ASSERT_EQ(b.status, RunStatus::ok);
  ASSERT_EQ(a.camera_frames.size(), b.camera_frames.size());
  ASSERT_EQ(a.camera_frames.size(), a.sensing->frames_captured);
  double d_pixel = 0, d_f = 0, d_model = 0, d_area = 0;
  std::size_t identical = 0;
  for (std::size_t j = 0; j < a.camera_frames.size(); ++j) {
    const CameraFrameRecord& x = a.camera_frames[j];
    const ChainCameraFrameRecord& y = b.camera_frames[j];
    ASSERT_EQ(x.j, y.j);
    ASSERT_EQ(x.t, y.t);
    ASSERT_EQ(x.capture.found, y.capture.found) << "frame " << j;
    ASSERT_EQ(y.q.size(), 2);
    EXPECT_NEAR(y.theta, x.q[0] + x.q[1], 1e-12);
    d_pixel = std::max(d_pixel, (x.capture.pixel - y.capture.pixel).norm());
    d_f = std::max(d_f, (x.capture.f - y.capture.f).norm());
    d_model = std::max(d_model, (x.f_model - y.f_model).norm());
    d_area = std::max(d_area, std::abs(x.capture.area - y.capture.area));
    if (x.capture.pixel == y.capture.pixel && x.capture.area == y.capture.area) ++identical;
  }
  double d_q = 0, d_s2 = 0;
  const std::size_t n = std::min(a.samples.size(), b.samples.size());
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < n; ++k) {
    d_q = std::max(d_q, (Eigen::VectorXd(a.samples[k].q) - b.samples[k].q).cwiseAbs().maxCoeff());
    d_s2 = std::max(d_s2, std::abs(a.samples[k].s[1] - b.samples[k].s[1]));
  }
  std::printf("two_link.urdf against the closed form, rendered: %zu of %zu frames bit-identical; max |d pixel| %.3g px, "
              "|d f| %.3g px, |d f_model| %.3g px, |d area| %.3g px^2; trajectories |d q| %.3g rad, |d s2| %.3g px\n",
              identical, a.camera_frames.size(), d_pixel, d_f, d_model, d_area, d_q, d_s2);
  EXPECT_LT(d_pixel, 0.01);
  EXPECT_LT(d_f, 0.01);
  EXPECT_LT(d_model, 1e-9);  // the chain's image (4) is the closed form's to rounding
  // The loops see the same frames, so their trajectories differ by the chain's rounding alone (the
  // continuous loops' 8e-14 rad, docs/planar-chain.md), grown by the loop over 5 s.
  EXPECT_LT(d_q, 1e-9);
  EXPECT_LT(d_s2, 1e-6);
}

#if VISFORCE_HAS_MUJOCO
// The same on the MuJoCo plant (run_scenario: the run and its analytic twin, each with its camera):
// MuJoCo compiles the two MJCFs into the same dynamics to rounding (docs/mujoco-plant.md), and the
// frames, posed from MuJoCo's state, are those of the closed-form arm's run, for the reason and to
// the bound above. 2 s: 61 frames.
TEST(RenderedCamera, OnTheTwoLinkUrdfMujocosRenderedRunIsTheClosedFormArmsOne) {
  Scenario sc = rendered_camera_30hz();
  sc.plant_kind = SimulationPlant::mujoco;
  sc.simulation.duration = 2.0;
  const RunResult a = run_scenario(sc);
  const RunResult b = run_scenario(vision_test::on_two_link_urdf(sc));
  ASSERT_TRUE(b.chain && b.analytic_chain && a.analytic);
  ASSERT_EQ(a.status(), RunStatus::ok);
  ASSERT_EQ(b.status(), RunStatus::ok);
  const auto compare = [](const std::vector<CameraFrameRecord>& x, const std::vector<ChainCameraFrameRecord>& y,
                          const char* which) {
    ASSERT_EQ(x.size(), y.size()) << which;
    ASSERT_EQ(x.size(), 61u) << which;
    double d = 0;
    for (std::size_t j = 0; j < x.size(); ++j) {
      ASSERT_EQ(x[j].capture.found, y[j].capture.found) << which << " frame " << j;
      d = std::max({d, (x[j].capture.pixel - y[j].capture.pixel).norm(), (x[j].capture.f - y[j].capture.f).norm()});
    }
    std::printf("two_link.urdf against the closed form on %s, rendered: max |d pixel|, |d f| %.3g px\n", which, d);
    EXPECT_LT(d, 0.01) << which;
  };
  compare(a.simulation.camera_frames, b.chain->camera_frames, "MuJoCo");
  compare(a.analytic->camera_frames, b.analytic_chain->camera_frames, "the analytic twin");
  double d_q = 0;
  ASSERT_EQ(a.simulation.samples.size(), b.chain->samples.size());
  for (std::size_t k = 0; k < a.simulation.samples.size(); ++k) {
    d_q = std::max(d_q, (Eigen::VectorXd(a.simulation.samples[k].q) - b.chain->samples[k].q).cwiseAbs().maxCoeff());
  }
  std::printf("two_link.urdf against the closed form on MuJoCo, rendered: |d q| %.3g rad\n", d_q);
  EXPECT_LT(d_q, 1e-9);
}
#endif

// The three-link arm at `q` and the target placed where the model's image of it is f: the chain's
// camera pose, as vision_test::pose() does for the two-link arm.
vision_test::Pose chain_pose(const Scenario& sc, const PlanarChain& chain, PlanarChainData& d, const Eigen::VectorXd& q,
                             const Vec2& f) {
  chain.kinematics(q, d);
  const Camera camera(sc.plant.camera);
  const Mat2 R = rotation(d.cos_theta, d.sin_theta);
  const Vec2 p_wo = d.p_cam + R * f / camera.scale();
  return {Vec2::Zero(), p_wo, camera.image(R, d.p_cam, p_wo)};
}

// On the three-link arm the chain's scene and the detector give the model's image (4) of the same
// state, as on the two-link arm (TheDetectedImageIsTheModelsOverFiftyPoses, whose bounds and reasons
// these are): seeded poses around q(0) with the target anywhere in view, on the near side of the wall
// (seen through the translucent wall, a disc changes colour: the scenario's own start is such a pose).
TEST(RenderedCamera, OnAThreeLinkArmTheDetectedImageIsTheModels) {
  Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/three_link_planar.yaml");
  sc.plant.camera.image_size = kDefaultRenderedImageSize;
  sc.vision.source = CameraSource::rendered;
  sc.sensing.emplace();
  RenderedCamera camera(sc);
  ASSERT_EQ(camera.renderer().dof(), 3);
  const PlanarChain chain(RobotModel::from_urdf(sc.urdf_arm->robot));
  PlanarChainData d = chain.make_data();
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> dq(-0.4, 0.4), fx(-295, 295), fy(-215, 215);
  const double wall = sc.plant.wall.rest_point[0] - 0.02;
  Errors e;
  int n = 0;
  while (n < 60) {
    Eigen::VectorXd q = sc.urdf_arm->q0;
    for (int i = 0; i < 3; ++i) q[i] += dq(rng);
    const vision_test::Pose p = chain_pose(sc, chain, d, q, Vec2(fx(rng), fy(rng)));
    if (!(p.p_wo[0] < wall && d.p_cam[0] < wall)) continue;
    const FrameCapture c = camera.capture(0, 0.0, q, p.p_wo, p.f);
    ASSERT_TRUE(c.found) << "q = " << q.transpose() << ", f = " << p.f.transpose();
    const double err = (c.f - p.f).norm();
    e.worst = std::max(e.worst, err);
    e.mean += err;
    ++n;
  }
  e.mean /= n;
  std::printf("three-link arm, no lens: worst %.4f px, mean %.4f px over %d poses\n", e.worst, e.mean, n);
  EXPECT_LT(e.worst, 0.1);
  EXPECT_LT(e.mean, 0.05);
}

// The three-link arm at rest at q(0) (chain_at_equilibrium: F = F_d, c_ey = 0), the target right
// under its camera, then moving along Y_w at 1 cm/s for 2 s: the sampled loop (1 kHz, a 30 Hz camera
// one frame late) on rendered frames against the same loop on the model's image. As on the two-link
// arm, frames that differ by the detector's δ ≤ 0.1 px make the image errors differ by about δ: the
// loop follows the target as closely as on the model camera.
Scenario three_link_following() {
  Scenario sc = chain_at_equilibrium(load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/three_link_planar.yaml"));
  const PlanarChain chain(RobotModel::from_urdf(sc.urdf_arm->robot));
  PlanarChainData d = chain.make_data();
  chain.kinematics(sc.urdf_arm->q0, d);
  sc.plant.target.position = d.p_cam;
  sc.plant.target.kind = TargetMotionKind::line;
  sc.plant.target.velocity = Vec2(0.0, 0.01);
  sc.plant.target.interval = {0.5, 2.5};
  sc.controller.target = sc.plant.target;
  sc.plant.camera.image_size = kDefaultRenderedImageSize;
  sc.simulation.duration = 4.0;
  SensingOptions so;
  so.control_rate = 1000;
  so.camera.rate = 30;
  so.camera.latency = 0.033;
  sc.sensing = so;
  sc.urdf_arm->torque_limit = Eigen::VectorXd::Constant(3, INFINITY);  // what the reader gives `sensing`
  return sc;
}

TEST(RenderedCamera, OnAThreeLinkArmTheLoopOnRenderedFramesFollowsTheTarget) {
  Scenario sc = three_link_following();
  const ChainClosedLoop loop = make_chain_loop(sc);
  const ChainSimulationResult model = simulate(sc, loop);
  sc.vision.source = CameraSource::rendered;
  RenderedCamera camera(sc);
  const ChainSimulationResult rendered = simulate(sc, loop, &camera);
  ASSERT_EQ(model.status, RunStatus::ok);
  ASSERT_EQ(rendered.status, RunStatus::ok);
  ASSERT_EQ(rendered.camera_frames.size(), rendered.sensing->frames_captured);
  EXPECT_EQ(rendered.sensing->frames_target_lost, 0u);
  double worst = 0, worst_s2 = 0, d_s2 = 0;
  for (const ChainCameraFrameRecord& fr : rendered.camera_frames) {
    ASSERT_EQ(fr.q.size(), 3);
    worst = std::max(worst, (fr.capture.f - fr.f_model).norm());
  }
  ASSERT_EQ(model.samples.size(), rendered.samples.size());
  for (std::size_t k = 0; k < model.samples.size(); ++k) {
    worst_s2 = std::max(worst_s2, std::abs(rendered.samples[k].s[1]));
    d_s2 = std::max(d_s2, std::abs(rendered.samples[k].s[1] - model.samples[k].s[1]));
  }
  const ChainSample& a = model.samples.back();
  const ChainSample& b = rendered.samples.back();
  std::printf("three-link loop: detector's worst error %.4f px; |s2| up to %.3f px, against the model camera's run "
              "|d s2| up to %.4f px; final s model (%.6f, %.6f), rendered (%.6f, %.6f); camera y - target y %.3g m\n",
              worst, worst_s2, d_s2, a.s[0], a.s[1], b.s[0], b.s[1], b.p_cam[1] - b.p_wo[1]);
  EXPECT_LT(worst, 0.1);
  // Followed: the target has moved 2 cm (40 px at λ / z_wo = 2000 px/m) and the camera with it.
  EXPECT_GT(b.p_wo[1] - sc.plant.target.position[1], 0.0199);
  EXPECT_LT(std::abs(b.s[1]), 1.0);
  EXPECT_NEAR(b.s[0], a.s[0], 1e-3);
  EXPECT_NEAR(b.s[1], a.s[1], 0.1);
  EXPECT_LT(d_s2, 0.2);
}

#if VISFORCE_HAS_MUJOCO
// The same on the MuJoCo plant, through run_scenario: the run and its analytic twin each render their
// own frames, summary.json's camera has both detections, and the loop follows the target.
TEST(RenderedCamera, OnAThreeLinkArmMujocosLoopOnRenderedFramesFollowsTheTarget) {
  Scenario sc = three_link_following();
  sc.vision.source = CameraSource::rendered;
  sc.plant_kind = SimulationPlant::mujoco;
  const RunResult run = run_scenario(sc);
  ASSERT_TRUE(run.chain && run.analytic_chain);
  ASSERT_EQ(run.status(), RunStatus::ok);
  const ChainSimulationResult& r = *run.chain;
  ASSERT_EQ(r.camera_frames.size(), r.sensing->frames_captured);
  ASSERT_EQ(run.analytic_chain->camera_frames.size(), run.analytic_chain->sensing->frames_captured);
  const auto& cam = run.summary.at("camera");
  EXPECT_EQ(cam.at("detection").at("frames_found"), r.camera_frames.size());
  EXPECT_EQ(cam.at("analytic_detection").at("frames_found"), run.analytic_chain->camera_frames.size());
  const double worst = cam.at("detection").at("max_error_px").get<double>();
  const ChainSample& b = r.samples.back();
  std::printf("three-link loop on MuJoCo: detector's worst error %.4f px; final s (%.6f, %.6f)\n", worst, b.s[0],
              b.s[1]);
  EXPECT_LT(worst, 0.1);
  EXPECT_GT(b.p_wo[1] - sc.plant.target.position[1], 0.0199);
  EXPECT_LT(std::abs(b.s[1]), 1.0);
}
#endif

#endif  // VISFORCE_HAS_URDF

}  // namespace
