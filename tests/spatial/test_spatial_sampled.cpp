// The three-dimensional sampled loop (spatial_sampled_controller.hpp, spatial_sampled_simulation.hpp):
// what each tick uses, against the continuous loop it approaches, its torque limits and its seeded
// noise (docs/three-d.md, "The sampled loop").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "allocation_counter.hpp"
#include "spatial/spatial_fixtures.hpp"
#include "visforce/spatial/spatial_sampled_controller.hpp"
#include "visforce/spatial/spatial_sampled_simulation.hpp"

namespace visforce {
namespace {

SensingOptions rates(double control, double camera, double latency = 0.0) {
  SensingOptions o;
  o.control_rate = control;
  o.camera.rate = camera;
  o.camera.latency = latency;
  return o;
}

const Eigen::VectorXd kNoLimit = Eigen::VectorXd::Constant(7, INFINITY);

SpatialSimulationResult sampled(const SpatialClosedLoop& l, const SensingOptions& o, double duration,
                                const Eigen::VectorXd& limit = kNoLimit) {
  return simulate_sampled(l, l.initial_state(test::ready(), Eigen::VectorXd::Zero(7)), test::options(duration), o, limit);
}

double max_dq(const SpatialSimulationResult& a, const SpatialSimulationResult& b) {
  double m = 0;
  for (std::size_t i = 0; i < std::min(a.samples.size(), b.samples.size()); ++i) {
    m = std::max(m, (a.samples[i].q - b.samples[i].q).cwiseAbs().maxCoeff());
  }
  return m;
}

// With the camera at the control rate and neither latency nor noise, a tick at t_k uses the frame of
// t_k: at a sample on a tick (every 5th at 1 kHz and 200 Hz output) its s_used is the true state's s,
// the image entries through the homography (1e-9 px, the two derivations' rounding), the force and
// the orientation from the same state and model (1e-12).
TEST(SpatialSampled, ATickUsesTheTrueStateWhenTheSensorsAreIdeal) {
  const SpatialClosedLoop l = test::loop(TargetVelocity::known, test::moving());
  const SpatialSimulationResult r = sampled(l, rates(1000, 1000), 1.0);
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_EQ(r.samples.size(), 201u);
  for (const SpatialSample& s : r.samples) {
    EXPECT_EQ(s.frame_age, 0.0) << s.t;
    EXPECT_NEAR(s.s_used[0], s.s[0], 1e-12) << s.t;
    EXPECT_LT((s.s_used.segment<2>(1) - s.s.segment<2>(1)).cwiseAbs().maxCoeff(), 1e-9 * (1 + s.s.norm())) << s.t;
    EXPECT_LT((s.s_used.tail<3>() - s.s.tail<3>()).cwiseAbs().maxCoeff(), 1e-12) << s.t;
  }
  EXPECT_EQ(r.sensing->ticks, 1001u);
  EXPECT_EQ(r.sensing->frames_captured, 1001u);
}

// The zero-order hold is an error of first order in the control period: four times the rate gives a
// quarter of the difference from the continuous loop (ratio 4 within [3, 5.5]), and at 4 kHz it is
// below 1e-4 rad over 1.5 s with the target moving and the disturbance on.
TEST(SpatialSampled, ApproachesTheContinuousLoopAsTheRatesGrow) {
  const SpatialClosedLoop l = test::loop(TargetVelocity::known, test::moving());
  const SpatialSimulationResult c = simulate(l, l.initial_state(test::ready(), Eigen::VectorXd::Zero(7)), test::options(1.5));
  ASSERT_EQ(c.status, RunStatus::ok);
  const double slow = max_dq(sampled(l, rates(1000, 1000), 1.5), c);
  const double fast = max_dq(sampled(l, rates(4000, 4000), 1.5), c);
  EXPECT_LT(fast, 1e-4) << fast;
  EXPECT_GT(slow / fast, 3.0) << slow << " " << fast;
  EXPECT_LT(slow / fast, 5.5) << slow << " " << fast;
}

// At 30 Hz with 33 ms of latency the frame in use is the newest that has arrived: frame 0 until
// 33 ms (its age t), then an age between the latency and the latency plus one camera period.
TEST(SpatialSampled, ATickUsesTheNewestFrameThatHasArrived) {
  const SpatialClosedLoop l = test::loop(TargetVelocity::known, test::moving());
  const SpatialSimulationResult r = sampled(l, rates(1000, 30, 0.033), 1.0);
  ASSERT_EQ(r.status, RunStatus::ok);
  const double tick = 1e-3, tol = 1e-9;
  for (const SpatialSample& s : r.samples) {
    const double t_k = std::floor(s.t / tick + 1e-6) * tick;  // the last tick at or before the sample
    if (t_k < 0.033 - tol) {
      EXPECT_NEAR(s.frame_age, t_k, tol) << s.t;
    } else {
      EXPECT_GE(s.frame_age, 0.033 - tol) << s.t;
      EXPECT_LT(s.frame_age, 0.033 + 1.0 / 30 + tick) << s.t;
    }
  }
  EXPECT_EQ(r.sensing->frames_captured, 31u);
  // The oldest frame is used at the last tick before the next one arrives: within a tick below
  // the latency plus one camera period.
  EXPECT_LT(r.sensing->max_frame_age, 0.033 + 1.0 / 30);
  EXPECT_GT(r.sensing->max_frame_age, 0.033 + 1.0 / 30 - tick);
}

// Each |τ_i| held is clipped to its limit, the clipped ticks are counted and the first is an event.
TEST(SpatialSampled, ClipsTheTorqueToEachJointsLimit) {
  const SpatialClosedLoop l = test::loop(TargetVelocity::known, test::moving());
  Eigen::VectorXd limit = Eigen::VectorXd::Constant(7, 15.0);
  limit[6] = 0.5;
  const SpatialSimulationResult r = sampled(l, rates(1000, 100), 1.0, limit);
  ASSERT_GT(r.sensing->saturated_ticks, 0u);
  for (const SpatialSample& s : r.samples) {
    for (int i = 0; i < 7; ++i) EXPECT_LE(std::abs(s.tau[i]), limit[i]) << s.t << " joint " << i;
  }
  EXPECT_TRUE(std::any_of(r.events.begin(), r.events.end(), [](const Event& e) { return e.kind == EventKind::torque_saturated; }));
}

// The camera's and the force sensor's noise come from the seed alone: the same seed gives the same
// run to the bit, another seed another run.
TEST(SpatialSampled, ItsNoiseIsTheSeeds) {
  const SpatialClosedLoop l = test::loop(TargetVelocity::known, test::moving());
  SensingOptions o = rates(1000, 30, 0.02);
  o.camera.noise = 0.5;
  o.force_sensor.noise = 0.2;
  const SpatialSimulationResult a = sampled(l, o, 0.5), b = sampled(l, o, 0.5);
  o.seed = 2;
  const SpatialSimulationResult c = sampled(l, o, 0.5);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].q, b.samples[i].q) << i;
    EXPECT_EQ(a.samples[i].s_used, b.samples[i].s_used) << i;
  }
  EXPECT_GT(max_dq(a, c), 0.0);
  EXPECT_NE(a.samples.back().s_used, c.samples.back().s_used);
}

TEST(SpatialSampled, RefusesALimitPerJointOfAnotherArm) {
  const SpatialClosedLoop l = test::loop(TargetVelocity::known, test::moving());
  try {
    (void)SpatialSampledController(l.controller(), rates(1000, 30), Eigen::VectorXd::Constant(6, 10.0), 1.0);
    FAIL() << "a limit list of 6 for 7 joints must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sensing.torque_limit: has 6 entries"), std::string::npos) << e.what();
  }
}

// The tick is on the hot path of a robot's control loop: it allocates nothing.
TEST(SpatialSampled, ATickAllocatesNothing) {
  const SpatialClosedLoop l = test::loop(TargetVelocity::known, test::moving());
  SpatialSampledController c(l.controller(), rates(1000, 30), kNoLimit, 1.0);
  const Eigen::VectorXd q = test::ready(), dq = Eigen::VectorXd::Constant(7, 0.1);
  const Eigen::Vector3d F = 5.0 * l.plant().parameters().wall.normal;
  c.capture(Eigen::Vector2d(10.0, -4.0), q);
  (void)c.tick(q, dq, F, Eigen::Vector2d(0.01, 0.0));
  AllocationCounter counter;
  for (int k = 0; k < 10; ++k) (void)c.tick(q, dq, F, Eigen::Vector2d(0.01, 0.0));
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace visforce
