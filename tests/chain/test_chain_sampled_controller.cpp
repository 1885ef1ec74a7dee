// ChainSampledController: on models/two_link.urdf it is SampledController on the closed-form arm,
// tick by tick, with every sensor effect on (noise, quantisation, dropouts, force latency, filter,
// torque limits); on the three-link arm each joint is clipped to its own limit; a tick allocates
// nothing; limits of the wrong size or sign are refused naming sensing.torque_limit.
#include "visforce/chain/chain_sampled_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "chain/chain_fixtures.hpp"
#include "visforce/sim/sampled_controller.hpp"

namespace visforce {
namespace {

// Every effect of `sensing` at once, and limits that the far-from-equilibrium torques exceed.
SensingOptions every_effect() {
  SensingOptions o;
  o.control_rate = 500;
  o.camera = {30.0, 0.02, 0.7, 0.25, 0.2};
  o.force_sensor = {0.004, 0.3, 40.0};
  o.torque_limit = Vec2(9.0, 2.0);
  o.seed = 7;
  return o;
}

TEST(ChainSampledController, OnTheTwoLinkUrdfItIsTheClosedFormsTickByTick) {
  const Scenario sc = test::paper("paper_l2_gain_a");
  const ChainClosedLoop chain = test::two_link_chain_loop(sc);
  const SensingOptions o = every_effect();
  SampledController closed(make_closed_loop(sc).controller(), o, 2.0);
  ChainSampledController sampled(chain.controller(), o, Eigen::VectorXd(o.torque_limit), 2.0);
  double worst = 0;
  int saturated = 0, lost = 0;
  std::uint64_t j = 0;
  for (std::uint64_t k = 0; k <= 1000; ++k) {
    const double t = static_cast<double>(k) / o.control_rate;
    // A state that wanders over the workspace, and a force and image that follow it.
    const Vec2 q(1.2 + 0.4 * std::sin(1.3 * t), -1.4 + 0.5 * std::cos(0.7 * t));
    const Vec2 dq(0.52 * std::cos(1.3 * t), -0.35 * std::sin(0.7 * t));
    const Vec2 F(18.0 + 6.0 * std::sin(3.0 * t), 0.0);
    for (; static_cast<double>(j) / o.camera.rate <= t + kScheduleTolerance; ++j) {
      const Vec2 f(40.0 * std::cos(2.0 * t), -25.0 + 30.0 * std::sin(t));
      closed.capture(f, q[0] + q[1]);
      sampled.capture(f, q[0] + q[1], Eigen::VectorXd(q));
    }
    const TickResult& a = closed.tick(q, dq, F);
    const ChainTickResult& b = sampled.tick(Eigen::VectorXd(q), Eigen::VectorXd(dq), F);
    // The same sensors: the same readings, frames and flags, exactly.
    ASSERT_EQ(a.frame, b.frame);
    ASSERT_EQ(a.F_reading, b.F_reading);
    ASSERT_EQ(a.s_used, b.s_used);
    ASSERT_EQ(a.saturated, b.saturated);
    ASSERT_EQ(a.stale, b.stale);
    // The law on the two models: (19) differs by the models' rounding, ~1e-15 of the torques'
    // size (tens of N m); 1e-11 leaves room for M⁻¹-free terms summed in a different order.
    worst = std::max(worst, (Eigen::VectorXd(a.tau) - b.tau).cwiseAbs().maxCoeff());
    saturated += a.saturated;
    lost += closed.frame(a.frame).lost;
  }
  EXPECT_LT(worst, 1e-11);
  // The comparison saw the clipping and the dropouts it is meant to cover.
  EXPECT_GT(saturated, 10);
  EXPECT_GT(closed.report().frames_lost, 3u);
  EXPECT_EQ(lost, 0);  // a lost frame is never the one in use
  EXPECT_EQ(closed.report().ticks, sampled.sensors().report().ticks);
  EXPECT_EQ(closed.report().saturated_ticks, sampled.sensors().report().saturated_ticks);
  EXPECT_EQ(closed.report().frames_used, sampled.sensors().report().frames_used);
}

struct ThreeLinkController {
  PlanarChain arm{test::three_link_urdf()};
  ChainController controller() const {
    ChainControllerParameters p;
    p.K_xi = Eigen::Vector3d(0.1, 0.1, 0.1);
    p.K_p = Eigen::Vector3d(1.0, 0.5, 0.2);
    return ChainController(arm, p);
  }
};

TEST(ChainSampledController, EachJointIsClippedToItsOwnLimit) {
  const ThreeLinkController setup;
  SensingOptions o;
  const Eigen::Vector3d limit(30.0, 0.5, INFINITY);
  ChainSampledController c(setup.controller(), o, limit, 1.0);
  const Eigen::Vector3d q(0.2, 1.0, -1.1), dq(0.3, -0.2, 0.4);
  c.capture(Vec2(10.0, 40.0), q.sum(), q);
  const ChainTickResult& r = c.tick(q, dq, Vec2(1.2, 0.0));
  const Eigen::VectorXd& u = r.controller.tau;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(r.tau[i], std::clamp(u[i], -limit[i], limit[i])) << "joint " << i;
  }
  // The start is far from equilibrium: joint 2's torque exceeds 0.5 N m, joint 3 has no limit.
  ASSERT_GT(std::abs(u[1]), 0.5);
  EXPECT_TRUE(r.saturated);
  EXPECT_EQ(r.tau[2], u[2]);
  EXPECT_EQ(c.sensors().report().saturated_ticks, 1u);
}

TEST(ChainSampledController, LimitsOfTheWrongSizeOrSignAreRefused) {
  const ThreeLinkController setup;
  const SensingOptions o;
  const auto message = [&](const Eigen::VectorXd& limit) {
    try {
      ChainSampledController(setup.controller(), o, limit, 1.0);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(Eigen::Vector2d(1, 1)).find("sensing.torque_limit: has 2 entries: the arm has 3 joints"),
            std::string::npos);
  EXPECT_NE(message(Eigen::Vector3d(1, 0, 1)).find("sensing.torque_limit[1] = 0: must be > 0"), std::string::npos);
}

TEST(ChainSampledController, CapturesAndTicksAllocateNothing) {
  const ThreeLinkController setup;
  const SensingOptions o;
  ChainSampledController c(setup.controller(), o, Eigen::Vector3d::Constant(20.0), 1.0);
  const Eigen::Vector3d q(0.2, 1.0, -1.1), dq(0.3, -0.2, 0.4);
  c.capture(Vec2(10.0, 40.0), q.sum(), q);
  c.tick(q, dq, Vec2(1.2, 0.0));  // the first tick, once
  AllocationCounter counter;
  for (int k = 1; k < 200; ++k) {
    if (k % 33 == 0) c.capture(Vec2(10.0, 40.0 - 0.1 * k), q.sum(), q);
    c.tick(q, dq, Vec2(1.2 + 0.01 * k, 0.0));
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(c.sensors().report().ticks, 200u);
}

}  // namespace
}  // namespace visforce
