// The three-dimensional loop on the Panda (docs/three-d.md): Lemma 1's dissipation equality along runs
// with the target moving and a disturbance, Theorem 1 (V falls, s and q̇ vanish, the seventh joint's
// self-motion stops), the unknown loop's torque deficit, and an allocation-free right-hand side.
#include "visforce/spatial/spatial_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "robot/robot_fixtures.hpp"

namespace visforce {
namespace {

const Eigen::VectorXd& ready() {
  static const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.0, -0.3, 0.0, -2.2, 0.0, 1.6, 0.8).finished();
  return q;
}

// A table under the flange at the ready pose, its normal 0.1 rad off the camera's axis, the tool
// 1 mm into it (5 N of the desired 10 N), the target 1 cm off the camera's foot point in the plane
// (118 px at the camera's 8.5 cm height): every entry of s but the image's y starts away from zero.
WallTaskParameters table() {
  const RobotModel arm = test::panda_urdf();
  RobotData d = arm.make_data();
  const FramePose camera = arm.frame_pose(RobotFrame::camera, ready(), d);
  const FramePose tool = arm.frame_pose(RobotFrame::tool, ready(), d);
  WallTaskParameters p;
  const Eigen::Vector3d n = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(-camera.R.col(2));
  p.wall = {n, tool.p + 0.001 * n};
  p.target_plane = p.wall;
  const Eigen::Vector3d z_d = -n;
  const Eigen::Vector3d x_d = (camera.R.col(0) - camera.R.col(0).dot(z_d) * z_d).normalized();
  p.R_d.col(0) = x_d;
  p.R_d.col(1) = z_d.cross(x_d);
  p.R_d.col(2) = z_d;
  p.stiffness = 5000.0;
  p.focal_length = 1000.0;
  p.reference_depth = n.dot(camera.p - p.wall.point);
  p.desired_force = 10.0;
  return p;
}

SpatialControllerParameters gains(TargetVelocity loop) {
  SpatialControllerParameters g;
  g.K_xi = Eigen::VectorXd::Constant(7, 5.0);
  g.K_p = Eigen::VectorXd::Constant(7, 1.0);
  g.k_F = 0.01;
  g.K_c = Eigen::Vector2d(0.01, 0.01);
  g.k_R = 5.0;
  g.target_velocity = loop;
  return g;
}

// The target's start: 1 cm from the camera's foot point along x_d, then `motion`.
SpatialPlantParameters plant(const WallTaskParameters& p, TargetMotion motion) {
  const RobotModel arm = test::panda_urdf();
  RobotData d = arm.make_data();
  const Eigen::Vector3d foot = arm.frame_pose(RobotFrame::camera, ready(), d).p - p.reference_depth * p.wall.normal;
  const Eigen::Vector3d r = foot - p.target_plane.point;
  motion.position = Vec2(r.dot(p.R_d.col(0)) + 0.01, r.dot(p.R_d.col(1)));
  SpatialPlantParameters pp;
  pp.target = motion;
  return pp;
}

SpatialClosedLoop loop(TargetVelocity velocity, const SpatialPlantParameters& pp) {
  const WallTaskParameters p = table();
  SpatialOutputWeights weights{Eigen::VectorXd::Constant(7, 0.5), Vector6d::Constant(0.1)};
  return SpatialClosedLoop(WallTask(test::panda_urdf(), p), pp, SpatialController(WallTask(test::panda_urdf(), p), gains(velocity)), weights);
}

SimulationOptions options(double duration) {
  SimulationOptions o;
  o.duration = duration;
  o.output_rate = 200;
  return o;
}

TEST(SpatialLoop, LemmaOnesDissipationEqualityHoldsWithAMovingTargetAndADisturbance) {
  TargetMotion line;
  line.kind = TargetMotionKind::line;
  line.velocity = Vec2(0.02, -0.01);
  line.interval = {0.5, 1.5};
  SpatialPlantParameters pp = plant(table(), line);
  pp.disturbance.force = Eigen::Vector3d(1.0, -2.0, 0.5);
  pp.disturbance.interval = {1.0, 2.0};
  pp.disturbance.frequency = 1.5;
  const SpatialClosedLoop l = loop(TargetVelocity::known, pp);
  const SpatialSimulationResult r = simulate(l, l.initial_state(ready(), Eigen::VectorXd::Zero(7)), options(3.0));
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_EQ(r.samples.size(), 601u);
  // V(t) − V(0) = ∫uᵀν + ∫xᵀBw at every sample, both integrals carried by the ODE: dopri5's
  // tolerances (rtol 1e-9) leave a residual of that order of the storage's scale; a law without one
  // of its terms is off by O(1).
  const double V0 = r.samples.front().V;
  double worst = 0;
  for (const SpatialSample& s : r.samples) {
    worst = std::max(worst, std::abs(s.V - V0 - s.uv_integral - s.supply_w_integral));
  }
  EXPECT_LT(worst, 1e-8 * std::max(1.0, V0)) << "V0 " << V0;
  EXPECT_GT(std::abs(r.samples.back().supply_w_integral), 1e-3) << "the supply of w must be exercised";
  EXPECT_GT(r.samples.back().w_energy, 0.0);
}

TEST(SpatialLoop, TheoremOneVFallsAndSAndTheJointRatesVanish) {
  const SpatialClosedLoop l = loop(TargetVelocity::known, plant(table(), TargetMotion{}));
  const SpatialSimulationResult r = simulate(l, l.initial_state(ready(), Eigen::VectorXd::Zero(7)), options(10.0));
  ASSERT_EQ(r.status, RunStatus::ok);
  const SpatialSample& first = r.samples.front();
  const SpatialSample& last = r.samples.back();
  // The start is inside Theorem 1's Ω = {V < 2 k_R} (measured V(0) = 0.654 against 10).
  EXPECT_LT(first.V, 2.0 * gains(TargetVelocity::known).k_R) << first.V;
  EXPECT_NEAR(first.s[0], 5.0 - 10.0, 1e-9);
  // V̇ = uᵀν = −ξᵀK_ξξ − ‖K_p^½ J_yᵀK_Fc s‖² ≤ 0 at every sample (exactly, up to rounding of
  // O(1e-16) of its terms), and V falls from sample to sample up to dopri5's error (rtol 1e-9).
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    EXPECT_LE(r.samples[k].uv, 1e-12) << r.samples[k].t;
    if (k > 0) {
      EXPECT_LE(r.samples[k].V, r.samples[k - 1].V + 1e-9 * first.V) << r.samples[k].t;
    }
    EXPECT_LT(r.samples[k].phi, 2.0);  // θ < π all along
  }
  // s → 0 and q̇ → 0 (measured at 10 s: |s_F| 6e-8 N, |s_c| 2e-8 px, |e_R| 3e-11, |q̇| 2e-10 rad/s).
  EXPECT_LT(std::abs(last.s[0]), 1e-5);
  EXPECT_LT(last.s.segment<2>(1).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT(last.s.tail<3>().cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(last.dq.norm(), 1e-7);
  EXPECT_LT(last.V, 1e-12 * first.V);
  // The seventh joint: the posture where the damping leaves the self-motion is not the start's.
  EXPECT_GT((last.q - ready()).norm(), 1e-3);
}

TEST(SpatialLoop, TheUnknownLoopsTorqueLacksMKpJyTKFcBoVo) {
  // docs/three-d.md's implementable loop: the one difference between the two controllers at a state.
  const WallTaskParameters p = table();
  const SpatialController known(WallTask(test::panda_urdf(), p), gains(TargetVelocity::known));
  const SpatialController unknown(WallTask(test::panda_urdf(), p), gains(TargetVelocity::unknown));
  SpatialControllerOutput a = known.make_output(), b = unknown.make_output();
  const Eigen::VectorXd dq = (Eigen::VectorXd(7) << 0.1, -0.2, 0.05, 0.3, -0.1, 0.2, -0.4).finished();
  const Eigen::Vector3d p_o = p.target_plane.point + 0.02 * p.R_d.col(0);
  const Eigen::Vector2d v_o(0.05, -0.03);
  const Eigen::Vector3d F = 7.0 * p.wall.normal;
  known.update(ready(), dq, p_o, v_o, F, a);
  unknown.update(ready(), dq, p_o, v_o, F, b);
  RobotData r = test::panda_urdf().make_data();
  const Eigen::MatrixXd M = test::panda_urdf().mass_matrix(ready(), r);
  const Eigen::VectorXd deficit = M * gains(TargetVelocity::known).K_p.cwiseProduct(
                                          a.task.J_y.transpose() * known.K_Fc().cwiseProduct(known.task().target_input() * v_o));
  // Torques of O(10) N m through the same sums but one term: rounding of ~1e-14.
  EXPECT_LT((a.tau - b.tau - deficit).cwiseAbs().maxCoeff(), 1e-12) << (a.tau - b.tau).transpose();
  EXPECT_GT(deficit.cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(a.u_d, b.u_d);  // u_d itself does not see v_o
}

TEST(SpatialLoop, TheRightHandSideAllocatesNothing) {
  TargetMotion line;
  line.kind = TargetMotionKind::line;
  line.velocity = Vec2(0.02, -0.01);
  line.interval = {0.0, 1.0};
  const SpatialClosedLoop l = loop(TargetVelocity::known, plant(table(), line));
  SpatialLoopWorkspace w = l.make_workspace();
  const SpatialState x = l.initial_state(ready(), Eigen::VectorXd::Constant(7, 0.1));
  SpatialState dxdt(x.size());
  double sink = 0;
  AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    l.rhs(x, dxdt, 0.1 * k, w);
    sink += dxdt[7] + dxdt[17];
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(SpatialLoop, RefusesGainsNamingTheRule) {
  SpatialControllerParameters g = gains(TargetVelocity::known);
  g.K_p = Eigen::VectorXd::Ones(6);
  const auto refusal = [](const SpatialControllerParameters& p) {
    try {
      SpatialController c(WallTask(test::panda_urdf(), table()), p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(refusal(g), "K_p: has 6 entries, must have one per joint (7)");
  g = gains(TargetVelocity::known);
  g.k_R = -1.0;
  EXPECT_EQ(refusal(g), "k_R = -1: must be finite and > 0");
  g = gains(TargetVelocity::estimated);
  EXPECT_NE(refusal(g).find("target_velocity = estimated"), std::string::npos);
}

}  // namespace
}  // namespace visforce
