// The paper's loop on a planar URDF arm (ChainClosedLoop): on models/two_link.urdf it is the
// closed-form loop, right-hand side and trajectories of the paper's scenarios; on the redundant
// three-link arm, Lemma 1's dissipation equality and Theorem 1's V̇ ≤ 0 hold along its runs, and the
// self-motion stops where its start puts it.
#include "visforce/chain/chain_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "chain/chain_fixtures.hpp"
#include "robot/robot_fixtures.hpp"
#include "visforce/chain/chain_scenario.hpp"
#include "visforce/chain/chain_simulation.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce {
namespace {

using test::paper;
using test::two_link_chain_loop;

using test::vec;


TEST(ChainLoopTwoLink, RightHandSideIsTheClosedForms) {
  const Scenario sc = paper("paper_l2_gain_a");  // gravity, a moving target and a disturbance
  const ClosedLoop closed = make_closed_loop(sc);
  const ChainClosedLoop chain = two_link_chain_loop(sc);
  ChainLoopWorkspace w = chain.make_workspace();
  std::mt19937_64 rng(263);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-2.0, 2.0), time(0.0, 10.0);
  double worst = 0;
  for (int k = 0; k < 1000; ++k) {
    const LoopState x{angle(rng), angle(rng), rate(rng), rate(rng), 0.0, 0.0, 0.0};
    const ChainState y(x.begin(), x.end());
    const double t = time(rng);
    LoopState dx;
    ChainState dy(7);
    closed(x, dx, t);
    chain.rhs(y, dy, t, w);
    // Relative to each rate's size: q̈ reaches 1e4 rad/s² where M⁻¹ amplifies the torques of a
    // far-from-equilibrium state; both sides round at ~1e-15 of it; 1e-12 leaves a factor of ~1000.
    for (std::size_t i = 0; i < 7; ++i) worst = std::max(worst, std::abs(dx[i] - dy[i]) / (1.0 + std::abs(dx[i])));
  }
  std::printf("[ measured ] max relative |rhs(two_link.urdf) - rhs(TwoLinkArm)| over 1000 states: %.3g\n", worst);
  EXPECT_LT(worst, 1e-12);
}

// The bound on the paper's scenarios: the same trajectories to 1e-9.
void check_same_trajectories(const std::string& name) {
  const Scenario sc = paper(name);
  const ClosedLoop closed = make_closed_loop(sc);
  const ChainClosedLoop chain = two_link_chain_loop(sc);
  const SimulationResult a = simulate(closed, initial_state(sc), sc.simulation);
  const ChainSimulationResult b = simulate(chain, chain_initial_state(sc, chain), sc.simulation);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  EXPECT_EQ(a.status, b.status);
  double dq = 0, ddq = 0, dtau = 0, ds = 0, dV = 0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const LoopSample& x = a.samples[k];
    const ChainSample& y = b.samples[k];
    ASSERT_EQ(x.t, y.t);
    dq = std::max(dq, (vec(x.q) - y.q).cwiseAbs().maxCoeff());
    ddq = std::max(ddq, (vec(x.dq) - y.dq).cwiseAbs().maxCoeff());
    dtau = std::max(dtau, (vec(x.tau) - y.tau).cwiseAbs().maxCoeff());
    ds = std::max(ds, (x.s - y.s).cwiseAbs().maxCoeff());
    dV = std::max(dV, std::abs(x.V - y.V));
  }
  double dint = 0;
  // Relative: ∫‖z‖² dt holds s2² in px² (~1e5 px² s on paper_stability).
  for (std::size_t i = 0; i < 3; ++i) {
    dint = std::max(dint, std::abs(a.final_state[4 + i] - b.final_state[4 + i]) / (1.0 + std::abs(a.final_state[4 + i])));
  }
  std::printf("[ measured ] %s on two_link.urdf vs TwoLinkArm, %zu samples: max|dq| %.3g rad, max|d qdot| %.3g rad/s, "
              "max|d tau| %.3g N m, max|d s| %.3g, max|dV| %.3g, max relative |d integrals| %.3g; steps %llu vs %llu\n",
              name.c_str(), a.samples.size(), dq, ddq, dtau, ds, dV, dint,
              static_cast<unsigned long long>(a.steps), static_cast<unsigned long long>(b.steps));
  // Both integrate the same ODE, whose right-hand sides differ by rounding (above); dopri5's step
  // sequence then differs by as little, so the trajectories differ by rounding propagated along the
  // run, far below the integrator's own error (rtol 1e-9). s is in N and px (s2 ~ 300 px at the start).
  EXPECT_LT(dq, 1e-9);
  EXPECT_LT(ddq, 1e-9);
  EXPECT_LT(dtau, 1e-9);
  EXPECT_LT(ds, 1e-9 * 300);
  EXPECT_LT(dV, 1e-9);
  EXPECT_LT(dint, 1e-9);
}

TEST(ChainLoopTwoLink, PaperStabilityRunsAsOnTheClosedForm) { check_same_trajectories("paper_stability"); }
TEST(ChainLoopTwoLink, PaperL2GainARunsAsOnTheClosedForm) { check_same_trajectories("paper_l2_gain_a"); }
TEST(ChainLoopTwoLink, PaperL2GainBRunsAsOnTheClosedForm) { check_same_trajectories("paper_l2_gain_b"); }

// ---------------------------------------------------------------------------------------------
// The redundant three-link arm.

// q0 puts the tool near (0.45, 0.25) m; the wall's surface is 5 mm behind it and the target 2 cm
// above the camera, so both errors start far from zero (s1 = 1 - 18 N, s2 = 40 px).
struct ThreeLink {
  PlanarChain arm{test::three_link_urdf()};
  ChainPlantParameters plant;
  ChainControllerParameters controller;

  explicit ThreeLink(const Eigen::Vector3d& q0) {
    PlanarChainData d = arm.make_data();
    arm.kinematics(q0, d);
    plant.wall.rest_point = Vec2(d.p_tool[0] + 0.005, 0.0);
    plant.target.kind = TargetMotionKind::static_target;
    plant.target.position = d.p_cam + Vec2(0.0, 0.02);
    controller.K_xi = Eigen::Vector3d(0.1, 0.1, 0.1);
    controller.K_p = Eigen::Vector3d(1.0, 0.5, 0.2);
    controller.target = plant.target;
  }
  ChainClosedLoop loop() const {
    return ChainClosedLoop(arm, plant, ChainController(arm, controller),
                           ChainOutputWeights{Eigen::Vector3d::Ones(), Vec2::Ones()});
  }
};

// Tool position of the three-link arm in closed form, for the inverse kinematics below.
Vec2 tool_of(const Eigen::Vector3d& q) {
  return Vec2(0.3 * std::cos(q[0]) + 0.25 * std::cos(q[0] + q[1]) + 0.15 * std::cos(q.sum()),
              0.3 * std::sin(q[0]) + 0.25 * std::sin(q[0] + q[1]) + 0.15 * std::sin(q.sum()));
}

// A second posture with the tool at the same point and the same image rotation θ = q1 + q2 + q3: q1
// given, (q2, q3) from the two-link inverse kinematics of links 2 and 3 (elbow up).
Eigen::Vector3d same_tool(const Eigen::Vector3d& q, double q1) {
  const Vec2 p = tool_of(q);
  const Vec2 r = p - 0.3 * Vec2(std::cos(q1), std::sin(q1));
  const double c3 = (r.squaredNorm() - 0.25 * 0.25 - 0.15 * 0.15) / (2 * 0.25 * 0.15);
  const double q3 = std::acos(std::clamp(c3, -1.0, 1.0));
  const double q2 = std::atan2(r[1], r[0]) - std::atan2(0.15 * std::sin(q3), 0.25 + 0.15 * std::cos(q3)) - q1;
  return Eigen::Vector3d(q1, q2, q3);
}

const Eigen::Vector3d kQ0(0.2, 1.0, -1.1);

SimulationOptions tight(double duration) {
  SimulationOptions o;
  o.duration = duration;
  o.output_rate = 200;
  // Tight tolerances so that the dissipation check is about the identity, not the integrator.
  o.rtol = 1e-12;
  o.atol = 1e-12;
  return o;
}

TEST(ChainLoopThreeLink, LemmaOneDissipationEqualityAndTheoremOneAlongTheRun) {
  const ThreeLink setup(kQ0);
  const ChainClosedLoop loop = setup.loop();
  const ChainSimulationResult r = simulate(loop, loop.initial_state(kQ0, Eigen::Vector3d::Zero()), tight(20.0));
  ASSERT_EQ(r.status, RunStatus::ok);
  const ChainSample& first = r.samples.front();
  const ChainSample& last = r.samples.back();
  // Lemma 1 with w = 0: V(T) − V(0) = ∫uᵀν dt, the supply integrated along the run (state 2n).
  const double supply = r.final_state[6];
  const double residual = last.V - first.V - supply;
  const double scale = first.V + last.V + std::abs(supply);
  std::printf("[ measured ] three-link: V(0) = %.6g, V(T) = %.6g, int u'nu = %.6g, residual %.3g (%.3g relative), "
              "%llu steps\n",
              first.V, last.V, supply, residual, residual / scale, static_cast<unsigned long long>(r.steps));
  // dopri5 at 1e-12 over the run accumulates ~1e-12 per step at worst; 1e-9 relative as for the
  // two-link arm (paper/test_lemma1.cpp), far below any missing term of (19).
  EXPECT_LE(std::abs(residual), 1e-9 * scale);
  EXPECT_GT(first.V - last.V, 1e3 * 1e-9 * scale);  // not vacuous: V falls by far more
  // Theorem 1: with (26), uᵀν = −ξᵀK_ξξ − (J_yᵀK_Fc s)ᵀK_p(J_yᵀK_Fc s) ≤ 0, so V never rises. The
  // supply's rounding is ~1e-16 of its terms; V between samples rises by no more than the
  // integrator's error, ~1e-12 of V.
  double worst_rise = 0, worst_uv = -1e300;
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    worst_rise = std::max(worst_rise, r.samples[k].V - r.samples[k - 1].V);
    worst_uv = std::max(worst_uv, r.samples[k].uv);
  }
  EXPECT_LE(worst_uv, 1e-12);
  EXPECT_LE(worst_rise, 1e-10 * first.V);
  // Asymptotic stability: s → 0 and ξ → 0 (J_y has full row rank along the run).
  EXPECT_LT(std::abs(last.s[0]), 1e-3 * std::abs(first.s[0]));
  EXPECT_LT(std::abs(last.s[1]), 1e-3 * std::abs(first.s[1]));
  EXPECT_LT(last.xi.norm(), 1e-4);
  EXPECT_LT(last.dq.norm(), 1e-4);
}

TEST(ChainLoopThreeLink, TheSelfMotionStopsWhereTheStartPutsIt) {
  // Two starts with the tool at the same point and the same θ, so the same s(0), differing by a
  // self-motion. s is blind to it: both runs reach s = 0 and stop (ξ → 0, u_d → 0), each in its own
  // posture, which need not be the other's.
  const Eigen::Vector3d qa = kQ0, qb = same_tool(kQ0, 0.5);
  ASSERT_LT((tool_of(qa) - tool_of(qb)).norm(), 1e-12);
  const ThreeLink setup(qa);
  const ChainClosedLoop loop = setup.loop();
  const ChainSimulationResult a = simulate(loop, loop.initial_state(qa, Eigen::Vector3d::Zero()), tight(20.0));
  const ChainSimulationResult b = simulate(loop, loop.initial_state(qb, Eigen::Vector3d::Zero()), tight(20.0));
  ASSERT_EQ(a.status, RunStatus::ok);
  ASSERT_EQ(b.status, RunStatus::ok);
  EXPECT_LT((a.samples.front().s - b.samples.front().s).cwiseAbs().maxCoeff(), 1e-9);
  const ChainSample &ea = a.samples.back(), &eb = b.samples.back();
  std::printf("[ measured ] three-link final postures: (%.4f, %.4f, %.4f) and (%.4f, %.4f, %.4f) rad; |s| %.2g, %.2g\n",
              ea.q[0], ea.q[1], ea.q[2], eb.q[0], eb.q[1], eb.q[2], ea.s.norm(), eb.s.norm());
  for (const ChainSample* e : {&ea, &eb}) {
    EXPECT_LT(e->s.norm(), 1e-2);
    EXPECT_LT(e->dq.norm(), 1e-4);
  }
  // Both at the task's equilibrium (the tool's x where the wall gives F_d, the camera's y under the
  // target): the same task point, different joints.
  EXPECT_LT(std::abs(ea.p_tool[0] - eb.p_tool[0]) + std::abs(ea.p_cam[1] - eb.p_cam[1]), 1e-4);
  EXPECT_GT((ea.q - eb.q).norm(), 0.1);
}

TEST(ChainLoopAllocation, RightHandSideAllocatesNothing) {
  const ThreeLink setup(kQ0);
  const ChainClosedLoop loop = setup.loop();
  ChainLoopWorkspace w = loop.make_workspace();
  const ChainState x = loop.initial_state(kQ0, Eigen::Vector3d(0.1, -0.2, 0.3));
  ChainState dx(x.size());
  AllocationCounter counter;
  for (int k = 0; k < 10; ++k) loop.rhs(x, dx, 0.01 * k, w);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(dx[3]));
}

}  // namespace
}  // namespace visforce
