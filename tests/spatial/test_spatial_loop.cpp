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
#include "spatial/spatial_fixtures.hpp"

namespace visforce {
namespace {

using test::gains;
using test::loop;
using test::options;
using test::plant;
using test::ready;
using test::table;

TEST(SpatialLoop, LemmaOnesDissipationEqualityHoldsWithAMovingTargetAndADisturbance) {
  const SpatialClosedLoop l = loop(TargetVelocity::known, test::moving());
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
  g = gains(TargetVelocity::known);
  g.image = ImageSource::predicted;
  EXPECT_NE(refusal(g).find("image = predicted: needs target_velocity = estimated"), std::string::npos);
  // The estimated loop is a controller of the sampled loop; its continuous run refuses it.
  const SpatialClosedLoop estimated = test::loop(TargetVelocity::estimated, test::moving());
  try {
    (void)simulate(estimated, estimated.initial_state(test::ready(), Eigen::VectorXd::Zero(7)), test::options(0.1));
    ADD_FAILURE() << "the continuous estimated loop ran";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), kEstimatedNeedsSampling);
  }
}

}  // namespace
}  // namespace visforce
