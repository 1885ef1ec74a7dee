// Visual force error s of (13) and its rate ṡ of (16)/(18), checked against the physics: the wall
// force and the camera image evaluated along a joint trajectory with a moving target.
//
// Why the target's velocity enters through K_o = diag(0, λ/z_wo) and not K_xy: s1 = F_x − F_dx is
// the measured contact force, F_x = k_ex (x0 − x_wc), which depends on the end-effector only. A
// target moving along X_w moves nothing in s1 (and, since c = (λ/z_wo)(p_wo − p_wc), nothing in
// s2 either). The paper's (18) prints K_xy ṗ_wo, which would add k_ex ẋ_wo to ṡ1; that agrees
// with the physics only for a target moving along Y_w, parallel to the wall (see K_o in
// visual_force_error.hpp). TargetAlongXwDoesNotChangeS and
// PrintedEq18DisagreesWithPhysicsForTargetMovingAlongXw document this.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "finite_difference.hpp"
#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/target.hpp"
#include "visforce/core/visual_force_error.hpp"
#include "visforce/core/wall.hpp"

namespace visforce {
namespace {

constexpr double kFdx = 18.0;  // F_dx of Sec. IV [N]

WallParameters paper_wall() {  // Sec. IV-A: x0 = 0.3 m, k_ex = 200 N/m, bilateral (never lost)
  WallParameters p;
  p.stiffness = Vec2(200.0, 0.0);
  p.rest_point = Vec2(0.3, 0.0);
  return p;
}

// The physics: s measured from the wall force and the camera image at (q, p_wo).
struct Physics {
  TwoLinkArm arm{ArmParameters{}};
  Camera camera{CameraParameters{}};
  Wall wall{paper_wall()};
  double c_dy = 0.0;

  Vec2 s(const Vec2& q, const Vec2& p_wo) const {
    const double theta = q[0] + q[1];
    const Vec2 p_wc = arm.end_effector(q);
    return visual_force_error(wall.force(p_wc), kFdx, theta, camera.image(theta, p_wc, p_wo), c_dy);
  }
  Vec2 s_rate(const Vec2& q, const Vec2& dq, const Vec2& dp_wo) const {
    return visual_force_error_rate(wall.parameters().stiffness[0], camera.scale(), arm.jacobian(q), dq, dp_wo);
  }
};

// Random joint trajectories q(t) = q0 + (t − t0) dq0 + ½ (t − t0)² ddq around random times t0.
struct Trajectory {
  Vec2 q0, dq0, ddq;
  double t0;
  Vec2 q(double t) const { return q0 + (t - t0) * dq0 + 0.5 * (t - t0) * (t - t0) * ddq; }
};

class RandomTrajectories {
 public:
  explicit RandomTrajectories(unsigned seed) : gen_(seed) {}
  Trajectory next() {
    std::uniform_real_distribution<double> angle(-std::numbers::pi, std::numbers::pi), rate(-2.0, 2.0),
        time(0.0, 4.0);
    return {Vec2(angle(gen_), angle(gen_)), Vec2(rate(gen_), rate(gen_)), Vec2(rate(gen_), rate(gen_)),
            time(gen_)};
  }

 private:
  std::mt19937 gen_;
};

// |s2| <= 2000 px/m · ~1 m and |s1| <= 200 N/m · ~1 m: FD rounding ~2e-16 · 2e3 / 1e-6 ≈ 4e-7;
// 1e-5 (px/s, N/s) against rates of O(1e3) is a factor 25 above it and catches any wrong term.
constexpr double kRateTolerance = 1e-5;

void expect_rate_matches_physics(const Physics& physics, const TargetMotion& target, unsigned seed) {
  RandomTrajectories trajectories(seed);
  for (int i = 0; i < 100; ++i) {
    const Trajectory tr = trajectories.next();
    auto s_at = [&](double t) { return physics.s(tr.q(t), target.position_at(t)); };
    const Vec2 ds = physics.s_rate(tr.q0, tr.dq0, target.velocity_at(tr.t0));
    EXPECT_LT((ds - fd::derivative(s_at, tr.t0)).cwiseAbs().maxCoeff(), kRateTolerance) << "trajectory " << i;
  }
}

TEST(VisualForceError, PaperInitialConditionGivesMinus18AndMinus310) {
  // Sec. IV-A: q(0) = (π/2, −π/2) puts the camera at (0.3, 0.3) with θ = 0, on the undeformed
  // wall (F_x = 0), looking at the target (0.3, 0.145) with λ/z_wo = 2000 px/m.
  const Physics physics;
  const Vec2 s = physics.s(Vec2(std::numbers::pi / 2, -std::numbers::pi / 2), Vec2(0.3, 0.145));
  // cos(π/2) ≈ 6e-17 shifts x_wc by ~2e-17 m: ~4e-15 N and ~1e-13 px, so 1e-9.
  EXPECT_NEAR(s[0], -18.0, 1e-9);
  EXPECT_NEAR(s[1], -310.0, 1e-9);
}

TEST(VisualForceError, DesiredImageOffsetIsSubtracted) {
  Physics physics;
  physics.c_dy = 25.0;
  const Vec2 s = physics.s(Vec2(std::numbers::pi / 2, -std::numbers::pi / 2), Vec2(0.3, 0.145));
  EXPECT_NEAR(s[1], -335.0, 1e-9);  // same rounding as above
}

TEST(VisualForceError, KxyAndKoGains) {
  EXPECT_EQ(K_xy(200.0, 2000.0), (Mat2() << 200.0, 0.0, 0.0, 2000.0).finished());
  EXPECT_EQ(K_o(2000.0), (Mat2() << 0.0, 0.0, 0.0, 2000.0).finished());
}

TEST(VisualForceError, RateIsMinusKxyJpQdotPlusKoTargetVelocity) {
  std::mt19937 gen(71);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    Mat2 J;
    J << u(gen), u(gen), u(gen), u(gen);
    const Vec2 dq(u(gen), u(gen)), dp_wo(u(gen), u(gen));
    const Vec2 expected = -K_xy(200.0, 2000.0) * J * dq + K_o(2000.0) * dp_wo;
    // Same products in another order: rounding of O(1e3) values, 1e-10.
    EXPECT_LT((visual_force_error_rate(200.0, 2000.0, J, dq, dp_wo) - expected).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(VisualForceError, RateMatchesPhysicsWithStaticTarget) {
  TargetMotion target;  // static at (0.3, 0.145)
  expect_rate_matches_physics(Physics{}, target, 72);
}

TEST(VisualForceError, RateMatchesPhysicsWithTargetOnLineAlongYw) {
  TargetMotion target;
  target.kind = TargetMotionKind::line;
  target.velocity = Vec2(0.0, 0.05);
  target.interval = {-1.0, 10.0};  // moving throughout the t0 of RandomTrajectories, [0, 4]
  expect_rate_matches_physics(Physics{}, target, 73);
}

TEST(VisualForceError, RateMatchesPhysicsWithSineTargetAlongYw) {
  TargetMotion target;
  target.kind = TargetMotionKind::sine;
  target.amplitude = Vec2(0.0, 0.08);
  target.frequency = 0.6;
  Physics physics;
  physics.c_dy = 40.0;                                          // a constant offset has no rate
  physics.wall = Wall(WallParameters{Vec2(350.0, 80.0), Vec2(0.25, 0.1), ContactModel::bilateral});  // k_ey unused by s
  expect_rate_matches_physics(physics, target, 74);
}

TEST(VisualForceError, TargetAlongXwDoesNotChangeS) {
  // The arm holds still; the target slides along X_w (normal to the wall).
  const Physics physics;
  TargetMotion target;
  target.kind = TargetMotionKind::line;
  target.velocity = Vec2(0.1, 0.0);
  target.interval = {0.0, 10.0};
  const Vec2 q(std::numbers::pi / 2 - 0.2, -std::numbers::pi / 2 + 0.3);
  const Vec2 s0 = physics.s(q, target.position_at(0.0));
  for (double t : {0.5, 1.0, 2.0}) {
    const Vec2 s = physics.s(q, target.position_at(t));
    EXPECT_EQ(s[0], s0[0]);  // the force does not see the target: exactly the same number
    // s2 = (λ/z_wo)(y_wo − y_wc) up to the rotation's rounding: ~1e-13 px; 1e-9.
    EXPECT_NEAR(s[1], s0[1], 1e-9);
  }
  EXPECT_EQ(physics.s_rate(q, Vec2::Zero(), target.velocity_at(1.0)), Vec2::Zero());
}

TEST(VisualForceError, PrintedEq18DisagreesWithPhysicsForTargetMovingAlongXw) {
  // Arm and target both move, the target with ẋ_wo = 0.1 m/s: the library's K_o form matches the
  // physics, and (18) as printed (K_xy ṗ_wo) is off by exactly k_ex ẋ_wo = 20 N/s in ṡ1.
  const Physics physics;
  TargetMotion target;
  target.kind = TargetMotionKind::line;
  target.velocity = Vec2(0.1, 0.03);
  target.interval = {-1.0, 10.0};
  expect_rate_matches_physics(physics, target, 75);

  const Trajectory tr = RandomTrajectories(76).next();
  auto s_at = [&](double t) { return physics.s(tr.q(t), target.position_at(t)); };
  const Vec2 ds_physics = fd::derivative(s_at, tr.t0);
  const Mat2 Kxy = K_xy(200.0, physics.camera.scale());
  const Vec2 ds_printed = -Kxy * physics.arm.jacobian(tr.q0) * tr.dq0 + Kxy * target.velocity_at(tr.t0);
  EXPECT_NEAR(ds_printed[0] - ds_physics[0], 200.0 * 0.1, kRateTolerance);
  EXPECT_NEAR(ds_printed[1] - ds_physics[1], 0.0, kRateTolerance);
}

}  // namespace
}  // namespace visforce
