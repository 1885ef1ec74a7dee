// The three-dimensional loop's MuJoCo plant (mujoco/mujoco_spatial_plant.hpp): its frames against the
// robot layer's, its contact against the wall's spring, and its runs against the analytic plant's
// (docs/three-d.md, "On MuJoCo").
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "robot/robot_fixtures.hpp"
#include "visforce/io/spatial_scenario_file.hpp"
#include "visforce/mujoco/mujoco_spatial_plant.hpp"
#include "visforce/robot/robot_model.hpp"

namespace visforce {
namespace {

const std::string kScenarios = VISFORCE_SOURCE_DIR "/scenarios/";

SpatialScenario panda(double duration, double timestep = 1e-4) {
  SpatialScenario sc = load_spatial_scenario_file(kScenarios + "panda_wall.yaml", {});
  sc.simulation.duration = duration;
  sc.plant_kind = SimulationPlant::mujoco;
  sc.mujoco.timestep = timestep;
  return sc;
}

Eigen::Matrix3d site_rotation(const mjData* d, int site) {
  return Eigen::Map<const Eigen::Matrix3d>(d->site_xmat + 9 * site).transpose();  // row-major in MuJoCo
}

// MuJoCo's tool and camera sites and their Jacobians against KDL's frames at seeded states within the
// joint limits. Both compose the URDF's joint transforms (MuJoCo in quaternions, KDL in rotation
// matrices) and the offsets: poses agree to rounding, 1e-12 m and 1e-12 in R, Jacobians to 1e-12.
void expect_frames_are_the_robot_layers(const SpatialScenario& sc) {
  MujocoSpatialModel P(sc);
  const RobotModel arm = RobotModel::from_urdf(sc.robot);
  RobotData data = arm.make_data();
  ASSERT_EQ(P.dof(), arm.dof());
  std::mt19937 rng(27);
  const int n = arm.dof();
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jp(3, n), jr(3, n);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      const JointLimits& l = arm.limits()[static_cast<std::size_t>(i)];
      const double lo = std::isfinite(l.lower) ? l.lower : -3.0, hi = std::isfinite(l.upper) ? l.upper : 3.0;
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    P.set_state(q, Eigen::VectorXd::Zero(n));
    mj_forward(P.model(), P.data());
    const mjData* d = P.data();
    for (const auto& [frame, site] : {std::pair{RobotFrame::tool, P.end_effector_site()}, std::pair{RobotFrame::camera, P.camera_site()}}) {
      const FramePose f = arm.frame_pose(frame, q, data);
      EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site) - f.p).norm(), 1e-12) << k;
      EXPECT_LT((site_rotation(d, site) - f.R).cwiseAbs().maxCoeff(), 1e-12) << k;
      mj_jacSite(P.model(), d, jp.data(), jr.data(), site);
      const TaskJacobian6 J = arm.jacobian(frame, q, data);
      EXPECT_LT((jp - J.topRows<3>()).cwiseAbs().maxCoeff(), 1e-12) << k;
      EXPECT_LT((jr - J.bottomRows<3>()).cwiseAbs().maxCoeff(), 1e-12) << k;
    }
  }
}

TEST(MujocoSpatialModel, FramesAreTheRobotLayersOnThePanda) { expect_frames_are_the_robot_layers(panda(1.0)); }

TEST(MujocoSpatialModel, FramesAreTheRobotLayersOnTheWamWithOffsets) {
  VISFORCE_REQUIRE_WAM();
  const SpatialScenario sc = load_spatial_scenario_file(kScenarios + "wam_wall.yaml", {});
  ASSERT_TRUE(sc.tool_offset && sc.camera_offset);
  expect_frames_are_the_robot_layers(sc);
}

TEST(MujocoSpatialModel, ItsExportLoadsOnItsOwnWithTheWallAndTheMotors) {
  const SpatialScenario sc = panda(1.0);
  const std::string xml = export_mjcf(sc);
  MujocoSpatialModel P(sc);
  EXPECT_EQ(xml, P.xml());
  EXPECT_TRUE(P.warnings().empty());
  const mjModel* m = P.model();
  EXPECT_EQ(m->nu, 7);
  EXPECT_EQ(m->opt.timestep, 1e-4);
  EXPECT_EQ(m->opt.gravity[2], -9.81);
  // The plane's normal is its z axis: the wall's n, and it lies one tip radius behind the surface.
  const int wall = P.wall_geom();
  mjData* d = P.data();
  mj_forward(m, d);
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix3d>(d->geom_xmat + 9 * wall).transpose();
  EXPECT_LT((R.col(2) - sc.task.wall.normal).norm(), 1e-15);
  const Eigen::Vector3d at = Eigen::Map<const Eigen::Vector3d>(d->geom_xpos + 3 * wall);
  EXPECT_NEAR(sc.task.wall.normal.dot(at - sc.task.wall.point), -kMujocoTipRadius, 1e-15);
  for (int j = 0; j < m->njnt; ++j) EXPECT_EQ(m->jnt_limited[j], 0) << "joint limits are not the model's";
}

// After 3 s at rest on the wall (the target still), MuJoCo's contact force is the wall's spring
// k_e δ n: along n (condim 1, frictionless) to rounding, and its size within 1e-4 relative of
// k_e δ from the tool's penetration (the soft contact's residual at the arm's last acceleration;
// S is set for the spring at rest, docs/mujoco-plant.md).
TEST(MujocoSpatialPlant, ItsContactForceIsTheWallsSpring) {
  SpatialScenario sc = panda(3.0);
  sc.plant.target.velocity = Vec2::Zero();
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  MujocoSpatialModel P(sc);
  const SpatialSimulationResult r = simulate_mujoco(sc, P, loop);
  ASSERT_EQ(r.status, RunStatus::ok);
  const SpatialSample& s = r.samples.back();
  const Eigen::Vector3d& n = sc.task.wall.normal;
  const double delta = n.dot(sc.task.wall.point - s.p_tool);
  ASSERT_GT(delta, 1e-3);
  EXPECT_LT((s.F - s.F.dot(n) * n).norm(), 1e-12 * s.F.norm());
  EXPECT_NEAR(s.F.dot(n), sc.task.stiffness * delta, 1e-4 * sc.task.stiffness * delta);
}

// The two plants differ by MuJoCo's time step: one controller update per step holds the torque over
// it, a first-order error. Halving h must halve the differences (ratio 2 ± 0.4) and Lemma 1's
// residual, which the trapezoidal sums and the held torque make O(h) too; at h = 1e-4 the
// differences over 1.5 s (the target's velocity step at 1 s included) are below 1e-4 rad, 0.02 N and
// 0.1 px (measured: 3.4e-5 rad, 0.012 N, 0.056 px).
TEST(MujocoSpatialPlant, AgreesWithTheAnalyticPlantToFirstOrderInTheTimeStep) {
  SpatialPlantDifference dif[2];
  double residual[2];
  for (int k = 0; k < 2; ++k) {
    const SpatialScenario sc = panda(1.5, k == 0 ? 1e-4 : 5e-5);
    const SpatialClosedLoop loop = make_spatial_loop(sc);
    const MujocoSpatialRun run = run_on_mujoco(sc, loop);
    ASSERT_EQ(run.result.status, RunStatus::ok);
    ASSERT_EQ(run.analytic.status, RunStatus::ok);
    ASSERT_EQ(run.result.samples.size(), run.analytic.samples.size());
    dif[k] = compare_runs(run.result, run.analytic);
    residual[k] = run.summary["passivity_residual"].get<double>();
    EXPECT_EQ(run.summary["plant"], "mujoco");
    EXPECT_EQ(run.summary["resolved_scenario"]["simulation"]["plant"], "mujoco");
  }
  EXPECT_LT(dif[0].max_abs_dq, 1e-4);
  EXPECT_LT(dif[0].max_abs_ds[0], 0.02);
  EXPECT_LT(dif[0].max_abs_ds.segment<2>(1).maxCoeff(), 0.1);
  const auto halves = [](double a, double b) { return a / b > 1.6 && a / b < 2.4; };
  EXPECT_TRUE(halves(dif[0].max_abs_dq, dif[1].max_abs_dq)) << dif[0].max_abs_dq << " " << dif[1].max_abs_dq;
  EXPECT_TRUE(halves(dif[0].max_abs_ds[0], dif[1].max_abs_ds[0])) << dif[0].max_abs_ds[0] << " " << dif[1].max_abs_ds[0];
  EXPECT_TRUE(halves(dif[0].max_abs_dtau, dif[1].max_abs_dtau)) << dif[0].max_abs_dtau << " " << dif[1].max_abs_dtau;
  EXPECT_TRUE(halves(residual[0], residual[1])) << residual[0] << " " << residual[1];
}

// With a force on the tool and the implementable loop, the supply xᵀBw uses MuJoCo's tool Jacobian
// and the controller's deficit: Lemma 1's equality still closes to the step's order (below 1e-3 of
// V(0) at h = 1e-4, as without them), so neither supply is dropped or counted twice.
TEST(MujocoSpatialPlant, Lemma1ClosesWithADisturbanceOnTheUnknownLoop) {
  SpatialScenario sc = panda(1.5);
  sc.controller.target_velocity = TargetVelocity::unknown;
  sc.plant.disturbance.force = Eigen::Vector3d(0.0, 3.0, -2.0);
  sc.plant.disturbance.interval = {0.2, 1.2};
  sc.plant.disturbance.frequency = 2.0;
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  MujocoSpatialModel P(sc);
  MujocoSpatialRunInfo info;
  const SpatialSimulationResult r = simulate_mujoco(sc, P, loop, &info);
  ASSERT_EQ(r.status, RunStatus::ok);
  const SpatialSample& f = r.samples.back();
  const double V0 = r.samples.front().V;
  EXPECT_GT(std::abs(f.supply_w_integral), 1e-2) << "the disturbance and the target must supply energy";
  EXPECT_LT(std::abs(f.V - V0 - f.uv_integral - f.supply_w_integral), 1e-3 * V0);
}

// The pictures' scene adds massless capsules without contact, a floor and a sky: its dynamics are the
// plant's. At seeded states M(q) and the bias forces of the two compiled models are equal to the bit,
// and the plant's MJCF itself is what it was (no capsule in it).
TEST(MujocoSpatialPlant, ThePicturesSceneHasThePlantsDynamics) {
  const SpatialScenario sc = panda(1.0);
  MujocoSpatialModel plant(sc), scene(sc, true);
  EXPECT_EQ(plant.xml().find("capsule"), std::string::npos);
  EXPECT_NE(scene.xml().find("capsule"), std::string::npos);
  ASSERT_EQ(plant.model()->nv, scene.model()->nv);
  const int nv = plant.model()->nv;
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> angle(-1.0, 1.0);
  std::vector<mjtNum> Ma(static_cast<std::size_t>(nv * nv)), Mb(Ma.size());
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd q(nv), dq(nv);
    for (int i = 0; i < nv; ++i) {
      q[i] = angle(gen);
      dq[i] = angle(gen);
    }
    plant.set_state(q, dq);
    scene.set_state(q, dq);
    mj_forward(plant.model(), plant.data());
    mj_forward(scene.model(), scene.data());
    mj_fullM(plant.model(), Ma.data(), plant.data()->qM);
    mj_fullM(scene.model(), Mb.data(), scene.data()->qM);
    EXPECT_EQ(Ma, Mb) << k;
    for (int i = 0; i < nv; ++i) EXPECT_EQ(plant.data()->qfrc_bias[i], scene.data()->qfrc_bias[i]) << k;
  }
}

// panda_wall's first 1.5 s at a 1 kHz controller and a 30 Hz camera 33 ms late, with the Panda's limits.
SpatialScenario sampled_panda() {
  SpatialScenario sc = panda(1.5);
  SensingOptions o;
  o.camera.rate = 30;
  o.camera.latency = 0.033;
  sc.sensing = o;
  sc.torque_limit = (Eigen::VectorXd(7) << 87, 87, 87, 87, 12, 12, 12).finished();
  return sc;
}

// In the sampled loop both plants hold the same torque from the same sensors' semantics (1 kHz
// control, 30 Hz camera with 33 ms of latency), so they differ by MuJoCo's integration of the plant
// alone: measured 3.5e-5 rad and 0.0059 N m over 10 s, the bounds below are three times those over
// 1.5 s. The frame counts are the same.
TEST(MujocoSpatialPlant, ItsSampledLoopIsTheAnalyticPlantsSampledLoop) {
  SpatialScenario sc = sampled_panda();
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  const MujocoSpatialRun run = run_on_mujoco(sc, loop);
  ASSERT_EQ(run.result.status, RunStatus::ok);
  ASSERT_TRUE(run.result.sensing && run.analytic.sensing);
  EXPECT_EQ(run.result.sensing->ticks, 1501u);
  EXPECT_EQ(run.result.sensing->frames_captured, run.analytic.sensing->frames_captured);
  EXPECT_EQ(run.result.sensing->frames_used, run.analytic.sensing->frames_used);
  const SpatialPlantDifference dif = compare_runs(run.result, run.analytic);
  EXPECT_LT(dif.max_abs_dq, 1e-4);
  EXPECT_LT(dif.max_abs_dtau, 0.02);
  EXPECT_EQ(run.summary["sensing"]["frame_capture"], "first MuJoCo step at or after t_j");
  sc.mujoco.timestep = 3e-4;  // 1 ms is not a whole number of 0.3 ms steps
  MujocoSpatialModel P(sc);
  EXPECT_THROW((void)simulate_mujoco(sc, P, loop), std::invalid_argument);
}

// The estimated loop on MuJoCo: the same observer on frames captured at the same ticks, so its
// estimate follows the analytic plant's as closely as the camera's poses do. Measured over 1.5 s:
// 3.3e-5 rad, 9.3e-6 m between the two estimates, 0.17 N m. The torque differs more than the known
// loop's (below 0.02): a 9e-6 m difference of two frames 33 ms apart is 3e-4 m/s in v̂_o, and τ
// takes v̂_o through M K_p J_yᵀK_Fc B_o. The bounds are twice the measured values.
TEST(MujocoSpatialPlant, ItsEstimatedLoopIsTheAnalyticPlantsEstimatedLoop) {
  SpatialScenario sc = sampled_panda();
  sc.controller.target_velocity = TargetVelocity::estimated;
  sc.controller.image = ImageSource::predicted;
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  const MujocoSpatialRun run = run_on_mujoco(sc, loop);
  ASSERT_EQ(run.result.status, RunStatus::ok);
  ASSERT_TRUE(run.result.estimated && run.analytic.estimated);
  const SpatialPlantDifference dif = compare_runs(run.result, run.analytic);
  EXPECT_LT(dif.max_abs_dq, 7e-5);
  EXPECT_LT(dif.max_abs_dtau, 0.35);
  double dp = 0;
  ASSERT_EQ(run.result.samples.size(), run.analytic.samples.size());
  for (std::size_t k = 0; k < run.result.samples.size(); ++k) {
    dp = std::max(dp, (run.result.samples[k].p_o_hat - run.analytic.samples[k].p_o_hat).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(dp, 2e-5);
  EXPECT_GT(run.result.samples.back().p_o_hat.norm(), 0.5) << "the estimate is a point of the wall";
}

// The WAM's light wrist makes its loop faster than the Panda's, and the held torque's O(h) error
// larger: measured over 1.5 s at h = 1e-4, 5.4e-4 rad and 0.028 N (2.7e-4 and 0.014 at h/2, 1.4e-4
// and 0.007 at h/4); the bounds are twice those.
TEST(MujocoSpatialPlant, RunsTheWamWithItsOffsets) {
  VISFORCE_REQUIRE_WAM();
  SpatialScenario sc = load_spatial_scenario_file(kScenarios + "wam_wall.yaml", {});
  sc.simulation.duration = 1.5;
  sc.plant_kind = SimulationPlant::mujoco;
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  const MujocoSpatialRun run = run_on_mujoco(sc, loop);
  ASSERT_EQ(run.result.status, RunStatus::ok);
  const SpatialPlantDifference dif = compare_runs(run.result, run.analytic);
  EXPECT_LT(dif.max_abs_dq, 1.1e-3);
  EXPECT_LT(dif.max_abs_ds[0], 0.06);
}

}  // namespace
}  // namespace visforce
