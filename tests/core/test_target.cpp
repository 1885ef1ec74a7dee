// Target motion p_wo(t) and the end-effector disturbance d(t): the disturbance w of (21).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "finite_difference.hpp"
#include "visforce/core/target.hpp"

namespace visforce {
namespace {

// Positions of O(1) m built from a few products and sums: 1e-12 m is rounding only.
constexpr double kPositionTolerance = 1e-12;
// FD of p_wo with |p_wo| <= 1 m: rounding ~2e-10 m/s, truncation h² |p'''| / 6 <= 1e-12 · 3e2
// for the sine below; 1e-8 m/s leaves a factor 50.
constexpr double kVelocityTolerance = 1e-8;

TargetMotion line_target(double t0, double t1) {
  TargetMotion m;
  m.kind = TargetMotionKind::line;
  m.position = Vec2(0.3, 0.145);
  m.velocity = Vec2(0.02, -0.05);
  m.interval = {t0, t1};
  return m;
}

TargetMotion sine_target() {
  TargetMotion m;
  m.kind = TargetMotionKind::sine;
  m.position = Vec2(0.3, 0.145);
  m.amplitude = Vec2(0.01, 0.05);
  m.frequency = 0.8;  // Hz
  return m;
}

std::vector<double> breakpoints_of(const auto& motion, double duration) {
  std::vector<double> out;
  motion.breakpoints(duration, out);
  std::sort(out.begin(), out.end());
  return out;
}

void expect_near(const Vec2& a, const Vec2& b, double tol) { EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tol); }

TEST(TargetMotion, StaticTargetStaysPutWithZeroVelocity) {
  TargetMotion m;
  m.position = Vec2(0.25, -0.1);
  for (double t : {0.0, 0.5, 3.0, 100.0}) {
    EXPECT_EQ(m.position_at(t), m.position);
    EXPECT_EQ(m.velocity_at(t), Vec2::Zero());
  }
  EXPECT_TRUE(breakpoints_of(m, 10.0).empty());
}

TEST(TargetMotion, LineStartsAtPositionRestsBeforeMovesThenRestsAfter) {
  const TargetMotion m = line_target(1.0, 3.0);
  EXPECT_EQ(m.position_at(0.0), m.position);
  expect_near(m.position_at(0.7), m.position, kPositionTolerance);  // rests before t0
  expect_near(m.position_at(2.0), m.position + 1.0 * m.velocity, kPositionTolerance);
  expect_near(m.position_at(3.0), m.position + 2.0 * m.velocity, kPositionTolerance);
  expect_near(m.position_at(7.0), m.position + 2.0 * m.velocity, kPositionTolerance);  // rests after t1
  EXPECT_EQ(m.velocity_at(0.5), Vec2::Zero());
  EXPECT_EQ(m.velocity_at(1.0), m.velocity);  // [t0, t1): the right-hand limit at t0
  EXPECT_EQ(m.velocity_at(2.5), m.velocity);
  EXPECT_EQ(m.velocity_at(3.0), Vec2::Zero());  // and at t1
  EXPECT_EQ(m.velocity_at(5.0), Vec2::Zero());
}

TEST(TargetMotion, LineAlreadyMovingAtTimeZeroStartsAtPosition) {
  const TargetMotion m = line_target(-1.0, 2.0);  // moving since before t = 0
  EXPECT_EQ(m.position_at(0.0), m.position);
  expect_near(m.position_at(1.5), m.position + 1.5 * m.velocity, kPositionTolerance);
  expect_near(m.position_at(4.0), m.position + 2.0 * m.velocity, kPositionTolerance);
  EXPECT_EQ(m.velocity_at(0.0), m.velocity);
}

TEST(TargetMotion, LineBreakpointsAreItsIntervalEndsInsideTheRun) {
  EXPECT_EQ(breakpoints_of(line_target(1.0, 3.0), 5.0), (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(breakpoints_of(line_target(1.0, 3.0), 2.0), (std::vector<double>{1.0}));  // t1 after the end
  EXPECT_EQ(breakpoints_of(line_target(1.0, 3.0), 3.0), (std::vector<double>{1.0}));  // open interval
  EXPECT_EQ(breakpoints_of(line_target(0.0, 3.0), 5.0), (std::vector<double>{3.0}));  // t = 0 excluded
  EXPECT_TRUE(breakpoints_of(sine_target(), 10.0).empty());
}

TEST(TargetMotion, SinePositionAndVelocity) {
  const TargetMotion m = sine_target();
  EXPECT_EQ(m.position_at(0.0), m.position);
  const double quarter_period = 1.0 / (4.0 * m.frequency);
  expect_near(m.position_at(quarter_period), m.position + m.amplitude, kPositionTolerance);
  expect_near(m.velocity_at(0.0), 2.0 * std::numbers::pi * m.frequency * m.amplitude, kPositionTolerance);
  expect_near(m.velocity_at(quarter_period), Vec2::Zero(), kPositionTolerance);
}

TEST(TargetMotion, VelocityIsDerivativeOfPositionAwayFromBreakpoints) {
  const TargetMotion sine = sine_target();
  const TargetMotion line = line_target(1.0, 3.0);
  std::mt19937 gen(61);
  std::uniform_real_distribution<double> time(0.0, 6.0);
  for (int i = 0; i < 200; ++i) {
    const double t = time(gen);
    auto sine_position = [&](double s) { return sine.position_at(s); };
    expect_near(sine.velocity_at(t), fd::derivative(sine_position, t), kVelocityTolerance);
    if (std::abs(t - 1.0) > 1e-3 && std::abs(t - 3.0) > 1e-3) {  // the FD stencil must not straddle a kink
      auto line_position = [&](double s) { return line.position_at(s); };
      expect_near(line.velocity_at(t), fd::derivative(line_position, t), kVelocityTolerance);
    }
  }
}

TEST(TargetDisturbance, ActsOnHalfOpenInterval) {
  Disturbance d;
  d.force = Vec2(3.0, -1.0);
  d.interval = {2.0, 4.0};
  EXPECT_EQ(d.at(0.0), Vec2::Zero());
  EXPECT_EQ(d.at(1.999), Vec2::Zero());
  EXPECT_EQ(d.at(2.0), d.force);
  EXPECT_EQ(d.at(3.5), d.force);
  EXPECT_EQ(d.at(4.0), Vec2::Zero());
  EXPECT_EQ(d.at(10.0), Vec2::Zero());
}

TEST(TargetDisturbance, SinusoidalDisturbanceOnItsInterval) {
  Disturbance d;
  d.force = Vec2(3.0, -1.0);
  d.interval = {1.0, 4.0};
  d.frequency = 0.5;  // Hz: d = force · sin(π t) inside the interval
  EXPECT_EQ(d.at(0.5), Vec2::Zero());
  expect_near(d.at(1.5), d.force * std::sin(std::numbers::pi * 1.5), kPositionTolerance);
  expect_near(d.at(2.5), d.force * std::sin(std::numbers::pi * 2.5), kPositionTolerance);
  EXPECT_EQ(d.at(4.0), Vec2::Zero());
}

TEST(TargetDisturbance, BreakpointsAreIntervalEndsInsideTheRunUnlessForceIsZero) {
  Disturbance d;
  d.force = Vec2(3.0, -1.0);
  d.interval = {2.0, 4.0};
  EXPECT_EQ(breakpoints_of(d, 10.0), (std::vector<double>{2.0, 4.0}));
  EXPECT_EQ(breakpoints_of(d, 3.0), (std::vector<double>{2.0}));
  d.interval = {0.0, 4.0};
  EXPECT_EQ(breakpoints_of(d, 10.0), (std::vector<double>{4.0}));
  d.force = Vec2::Zero();  // no force, no discontinuity
  EXPECT_TRUE(breakpoints_of(d, 10.0).empty());
}

}  // namespace
}  // namespace visforce
