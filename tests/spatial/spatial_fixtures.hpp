#pragma once
// The spatial tests' loop: the Panda at its ready pose pressing a tilted table, with gains that the
// three-dimensional law converges with (test_spatial_loop.cpp, test_spatial_dissipation.cpp).
#include <Eigen/Geometry>

#include "robot/robot_fixtures.hpp"
#include "visforce/spatial/spatial_loop.hpp"

namespace visforce::test {

inline const Eigen::VectorXd& ready() {
  static const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.0, -0.3, 0.0, -2.2, 0.0, 1.6, 0.8).finished();
  return q;
}

// A table under the flange at the ready pose, its normal 0.1 rad off the camera's axis, the tool
// 1 mm into it (5 N of the desired 10 N), the target 1 cm off the camera's foot point in the plane
// (118 px at the camera's 8.5 cm height): every entry of s but the image's y starts away from zero.
inline WallTaskParameters table() {
  const RobotModel arm = panda_urdf();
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

inline SpatialControllerParameters gains(TargetVelocity loop) {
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
inline SpatialPlantParameters plant(const WallTaskParameters& p, TargetMotion motion) {
  const RobotModel arm = panda_urdf();
  RobotData d = arm.make_data();
  const Eigen::Vector3d foot = arm.frame_pose(RobotFrame::camera, ready(), d).p - p.reference_depth * p.wall.normal;
  const Eigen::Vector3d r = foot - p.target_plane.point;
  motion.position = Vec2(r.dot(p.R_d.col(0)) + 0.01, r.dot(p.R_d.col(1)));
  SpatialPlantParameters pp;
  pp.target = motion;
  return pp;
}

inline SpatialClosedLoop loop(TargetVelocity velocity, const SpatialPlantParameters& pp) {
  const WallTaskParameters p = table();
  // z weights small enough on the force and image rows that Q − ½εᵀε ≻ 0 (Theorem 2's A) with these
  // gains: K_Fc J_y K_p J_yᵀ K_Fc is ~2.5e-5 there.
  Vector6d eps_s;
  eps_s << 1e-3, 1e-3, 1e-3, 0.1, 0.1, 0.1;
  SpatialOutputWeights weights{Eigen::VectorXd::Constant(7, 0.5), eps_s};
  return SpatialClosedLoop(WallTask(panda_urdf(), p), pp, SpatialController(WallTask(panda_urdf(), p), gains(velocity)), weights);
}

inline SimulationOptions options(double duration) {
  SimulationOptions o;
  o.duration = duration;
  o.output_rate = 200;
  return o;
}

// The target along a line in the plane for 1 s and a sine force on the tool: both channels of w.
inline SpatialPlantParameters moving() {
  TargetMotion line;
  line.kind = TargetMotionKind::line;
  line.velocity = Vec2(0.02, -0.01);
  line.interval = {0.5, 1.5};
  SpatialPlantParameters pp = plant(table(), line);
  pp.disturbance.force = Eigen::Vector3d(1.0, -2.0, 0.5);
  pp.disturbance.interval = {1.0, 2.0};
  pp.disturbance.frequency = 1.5;
  return pp;
}

}  // namespace visforce::test
