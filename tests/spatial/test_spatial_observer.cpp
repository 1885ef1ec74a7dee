// The target observer on the three-dimensional sampled loop (spatial_sampled_controller.hpp,
// docs/three-d.md "The target observer"): the frame's measurement inverts the camera's image on the
// known plane, the filter follows a target at constant velocity, the predicted image stands in for a
// late frame, and a tick of the estimated loop allocates nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "allocation_counter.hpp"
#include "spatial/spatial_fixtures.hpp"
#include "visforce/spatial/spatial_sampled_controller.hpp"
#include "visforce/spatial/spatial_sampled_simulation.hpp"

namespace visforce {
namespace {

SensingOptions observed_rates(double camera, double latency) {
  SensingOptions o;
  o.control_rate = 1000;
  o.camera.rate = camera;
  o.camera.latency = latency;
  return o;
}

SpatialClosedLoop observed_loop(TargetVelocity velocity, ImageSource image, const SpatialPlantParameters& pp) {
  const WallTaskParameters p = test::table();
  SpatialControllerParameters g = test::gains(velocity);
  g.image = image;
  SpatialOutputWeights weights{Eigen::VectorXd::Constant(7, 0.5), Vector6d::Constant(0.1)};
  return SpatialClosedLoop(WallTask(test::panda_urdf(), p), pp, SpatialController(WallTask(test::panda_urdf(), p), g),
                           weights);
}

// The target moving at a constant 3 cm/s from 0.2 s to 2 s.
SpatialPlantParameters constant_velocity() {
  TargetMotion line;
  line.kind = TargetMotionKind::line;
  line.velocity = Vec2(0.02, -0.0224);
  line.interval = {0.2, 2.0};
  return test::plant(test::table(), line);
}

SpatialSimulationResult observed_run(const SpatialClosedLoop& l, const SensingOptions& o, double duration) {
  return simulate_sampled(l, l.initial_state(test::ready(), Eigen::VectorXd::Zero(7)), test::options(duration), o,
                          Eigen::VectorXd::Constant(7, INFINITY));
}

// The measurement of a frame is the target's plane coordinates, and the predicted image of those
// coordinates is evaluate()'s s_c: at seeded states and targets, to rounding (1e-12 m of a 0.1 m
// scene; 1e-9 px of images of up to 1e3 px).
TEST(SpatialObserver, AFramesMeasurementIsTheTargetOnThePlane) {
  const WallTaskParameters p = test::table();
  const WallTask task(test::panda_urdf(), p);
  WallTaskData d = task.make_data();
  std::mt19937 gen(271);
  std::uniform_real_distribution<double> dq(-0.05, 0.05), du(-0.03, 0.03);
  const auto T = p.R_d.leftCols<2>();
  for (int i = 0; i < 20; ++i) {
    Eigen::VectorXd q = test::ready();
    for (int j = 0; j < 7; ++j) q[j] += dq(gen);
    const Eigen::Vector2d u = Eigen::Vector2d(du(gen), du(gen)) + T.transpose() * (task.model().frame_pose(RobotFrame::camera, q, d.robot).p - p.target_plane.point);
    const Eigen::Vector3d p_o = p.target_plane.point + T * u;
    task.evaluate(q, Eigen::VectorXd::Zero(7), p_o, d);
    EXPECT_LT((task.frame_target(d.image, d.camera) - u).cwiseAbs().maxCoeff(), 1e-12) << i;
    EXPECT_LT((task.target_image_error(u, d.camera) - d.s.segment<2>(1)).cwiseAbs().maxCoeff(), 1e-9) << i;
  }
}

// A constant-velocity target is the cv model's own motion: with exact frames at 30 Hz the estimate
// settles on the target. 0.5 s after the start (15 frames, the prior's 1 m/s forgotten) the
// velocity is within 1 mm/s and the position within 0.1 mm, bounds set by the filter's own
// steady-state lag with the default q against σ_m of 0.1 px at the reference height; before the
// first frame the loop has no estimate.
TEST(SpatialObserver, ItFollowsATargetAtConstantVelocity) {
  const SpatialClosedLoop l = observed_loop(TargetVelocity::estimated, ImageSource::frame, constant_velocity());
  const SpatialSimulationResult r = observed_run(l, observed_rates(30, 0.0), 2.0);
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_TRUE(r.estimated);
  double worst_v = 0, worst_p = 0;
  int compared = 0;
  for (const SpatialSample& s : r.samples) {
    if (s.t < 0.7 || s.t > 1.99) continue;
    // The sample's estimate is its last tick's, up to 1 ms old: v̂ t carries the position that far.
    const Eigen::Vector3d v = l.controller().task().parameters().R_d.leftCols<2>() * Eigen::Vector2d(0.02, -0.0224);
    worst_v = std::max(worst_v, (s.v_o_hat - v).norm());
    worst_p = std::max(worst_p, (s.p_o_hat - s.p_o).norm() - 1e-3 * v.norm());
    ++compared;
  }
  EXPECT_GT(compared, 200);
  EXPECT_LT(worst_v, 1e-3);
  EXPECT_LT(worst_p, 1e-4);
}

// With a camera 100 ms late, the frame's s_c is that old while the target moves against the camera;
// the prediction to the tick brings the image error the controller uses close to the true one.
// Along the moving part the frame loop's s_c lags by the relative motion over 100 ms (8 px), while
// the predicted loop's is exact but for the filter's error: exact frames of a constant-velocity target
// are the cv model's own data, and the estimate converges to the truth (measured 2e-8 px; the bound,
// 1e-3 px, leaves the prior's decay five orders of room).
TEST(SpatialObserver, ThePredictedImageStandsInForALateFrame) {
  const SpatialClosedLoop frame = observed_loop(TargetVelocity::estimated, ImageSource::frame, constant_velocity());
  const SpatialClosedLoop predicted = observed_loop(TargetVelocity::estimated, ImageSource::predicted, constant_velocity());
  const auto lag = [](const SpatialSimulationResult& r) {
    double m = 0;
    for (const SpatialSample& s : r.samples) {
      if (s.t > 0.8 && s.t < 1.99) m = std::max(m, (s.s.segment<2>(1) - s.s_used.segment<2>(1)).norm());
    }
    return m;
  };
  const SpatialSimulationResult a = observed_run(frame, observed_rates(30, 0.1), 2.0);
  const SpatialSimulationResult b = observed_run(predicted, observed_rates(30, 0.1), 2.0);
  ASSERT_EQ(a.status, RunStatus::ok);
  ASSERT_EQ(b.status, RunStatus::ok);
  EXPECT_GT(lag(a), 1.0) << "a frame 100 ms late while the image moves";
  EXPECT_LT(lag(b), 1e-3) << lag(b) << " against " << lag(a);
}

// The estimated loop's tick, with the observer's update, prediction and predicted image, allocates
// nothing.
TEST(SpatialObserver, AnEstimatedTickAllocatesNothing) {
  const SpatialClosedLoop l = observed_loop(TargetVelocity::estimated, ImageSource::predicted, constant_velocity());
  SpatialSampledController c(l.controller(), observed_rates(1000, 0.0), Eigen::VectorXd::Constant(7, INFINITY), 1.0);
  const Eigen::VectorXd q = test::ready(), dq = Eigen::VectorXd::Constant(7, 0.1);
  const Eigen::Vector3d F = 5.0 * l.plant().parameters().wall.normal;
  c.capture(Eigen::Vector2d(10.0, -4.0), q);
  (void)c.tick(q, dq, F, Eigen::Vector2d::Zero());
  ASSERT_TRUE(c.last_tick().estimated);
  AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    c.capture(Eigen::Vector2d(10.0 + k, -4.0), q);
    (void)c.tick(q, dq, F, Eigen::Vector2d::Zero());
  }
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace visforce
