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

// At rest until 1 s, a line, a quarter turn, a pause, a full turn the other way.
TargetMotion path_target() {
  TargetMotion m;
  m.kind = TargetMotionKind::path;
  m.position = Vec2(0.3, 0.145);
  m.start = 1.0;
  PathSegment line{PathSegmentKind::line, 2.0};
  line.velocity = Vec2(0.0, 0.04);
  PathSegment quarter{PathSegmentKind::circle, std::numbers::pi / 2 / 1.5};
  quarter.centre = Vec2(0.02, 0.0);
  quarter.angular_velocity = 1.5;
  PathSegment pause{PathSegmentKind::rest, 0.5};
  PathSegment turn{PathSegmentKind::circle, 2 * std::numbers::pi / 2.0};
  turn.centre = Vec2(0.0, -0.03);
  turn.angular_velocity = -2.0;
  m.segments = {line, quarter, pause, turn};
  m.resolve_path();
  return m;
}

TEST(TargetMotion, PathRestsThenRunsItsSegmentsFromEachOnesEnd) {
  const TargetMotion m = path_target();
  expect_near(m.position_at(0.0), m.position, kPositionTolerance);
  expect_near(m.position_at(0.999), m.position, kPositionTolerance);
  EXPECT_TRUE(m.velocity_at(0.5).isZero(0.0));
  // The line: 8 cm along y in its 2 s.
  const Vec2 line_end = m.position + Vec2(0.0, 0.08);
  expect_near(m.position_at(3.0), line_end, kPositionTolerance);
  // The quarter turn counterclockwise about line_end + (0.02, 0): from the centre's -x side to its -y side.
  const Vec2 c1 = line_end + Vec2(0.02, 0.0);
  const double t_quarter_end = 3.0 + std::numbers::pi / 3.0;
  expect_near(m.position_at(t_quarter_end), c1 + Vec2(0.0, -0.02), kPositionTolerance);
  for (double t = 3.0; t < t_quarter_end; t += 0.05) {
    EXPECT_NEAR((m.position_at(t) - c1).norm(), 0.02, kPositionTolerance) << "on the circle at t = " << t;
  }
  // The pause, then a full turn back to where it began, where the target rests.
  const double t_turn = t_quarter_end + 0.5;
  expect_near(m.position_at(t_turn - 0.25), c1 + Vec2(0.0, -0.02), kPositionTolerance);
  EXPECT_TRUE(m.velocity_at(t_turn - 0.25).isZero(0.0));
  const double t_end = t_turn + std::numbers::pi;
  expect_near(m.position_at(t_end), c1 + Vec2(0.0, -0.02), kPositionTolerance);
  expect_near(m.position_at(t_end + 10.0), c1 + Vec2(0.0, -0.02), kPositionTolerance);
  EXPECT_TRUE(m.velocity_at(t_end + 1.0).isZero(0.0));
  // Halfway round the full turn it is a diameter away, on the far side of its centre.
  const Vec2 c2 = c1 + Vec2(0.0, -0.02) + Vec2(0.0, -0.03);
  expect_near(m.position_at(t_turn + std::numbers::pi / 2.0), c2 + Vec2(0.0, -0.03), kPositionTolerance);
  // Speeds |ω| r: 1.5 · 0.02 on the quarter, 2 · 0.03 on the turn, and the quarter's turning sense.
  EXPECT_NEAR(m.velocity_at(3.2).norm(), 0.03, kPositionTolerance);
  EXPECT_NEAR(m.velocity_at(t_turn + 1.0).norm(), 0.06, kPositionTolerance);
  EXPECT_LT(m.velocity_at(3.0)[1], 0.0) << "counterclockwise from the centre's -x side moves along -y";
}

TEST(TargetMotion, PathVelocityIsTheDerivativeOfItsPositionAndItsBreakpointsAreItsJoints) {
  const TargetMotion m = path_target();
  const std::vector<double> b = breakpoints_of(m, 20.0);
  const double tq = 3.0 + std::numbers::pi / 3.0;
  const std::vector<double> expected{1.0, 3.0, tq, tq + 0.5, tq + 0.5 + std::numbers::pi};
  ASSERT_EQ(b.size(), expected.size());
  for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(b[i], expected[i], 1e-15) << i;
  // A run shorter than the path keeps the joints inside it.
  EXPECT_EQ(breakpoints_of(m, 3.5).size(), 2u);
  std::mt19937 gen(62);
  std::uniform_real_distribution<double> time(0.0, 12.0);
  auto position = [&](double s) { return m.position_at(s); };
  for (int i = 0; i < 300; ++i) {
    const double t = time(gen);
    if (std::any_of(b.begin(), b.end(), [&](double k) { return std::abs(t - k) < 1e-3; })) continue;
    expect_near(m.velocity_at(t), fd::derivative(position, t), kVelocityTolerance);
  }
  // The right-hand limit at a joint: the next segment's velocity.
  EXPECT_EQ(m.velocity_at(3.0), m.segments[1].velocity_at(3.0));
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
