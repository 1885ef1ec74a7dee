// The estimated loop's two-channel inequality on a planar chain (chain_two_channel.hpp): on
// models/two_link.urdf the closed form's b_e, P and γ_e (analysis/two_channel.hpp); γ_e the smallest
// γ_e with P ⪰ 0; and on the three-link arm V̇ = −xᵀQx + xᵀB_w w + xᵀb_e e_v,y along the estimated
// loop's right-hand side, by finite differences.
#include "visforce/chain/chain_two_channel.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "chain_fixtures.hpp"
#include "robot/robot_fixtures.hpp"
#include "visforce/analysis/two_channel.hpp"
#include "visforce/chain/chain_loop.hpp"
#include "visforce/chain/chain_scenario.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce {
namespace {

ChainDissipationModel two_channel_model(const DissipationModel& m) {
  return {Eigen::VectorXd(m.K_xi), Eigen::VectorXd(m.K_p), m.K_Fc, Eigen::VectorXd(m.eps_xi), m.eps_s,
          m.k_ex, m.camera_scale, m.loop};
}

TEST(ChainTwoChannel, TwoLinkUrdfIsTheClosedFormsInequality) {
  const Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml");
  const TwoLinkArm arm(sc.plant.arm);
  const PlanarChain chain(test::two_link_urdf());
  PlanarChainData d = chain.make_data();
  const DissipationModel m = DissipationModel::from(sc.controller, sc.weights, TargetVelocity::estimated);
  const ChainDissipationModel c = two_channel_model(m);
  std::mt19937_64 rng(266);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), gamma(2.0, 50.0);
  int certifiable = 0;
  for (int k = 0; k < 1000; ++k) {
    const Vec2 q(angle(rng), angle(rng));
    const double gamma_w = gamma(rng), gamma_e = gamma(rng);
    ArmData a;
    arm.compute(q, Vec2::Zero(), a);
    chain.controller_terms(q, Vec2::Zero(), d);
    // The same products of O(1)-O(1e3) entries (K_xy holds λ/z = 2000), as in
    // test_chain_certificate.cpp: 1e-12 of the largest leaves a factor of ~1e4 over rounding.
    const Vec4 b2 = estimation_error_B(m, a.J_p, a.M);
    const double scale = 1.0 + b2.cwiseAbs().maxCoeff() * b2.cwiseAbs().maxCoeff();
    EXPECT_LT((chain_estimation_error_B(c, d.J_y, d.M) - b2).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + b2.cwiseAbs().maxCoeff()));
    EXPECT_LT((chain_two_channel_P(c, d.J_y, d.J_tool, d.M, gamma_w, gamma_e) - two_channel_P(m, a.J_p, a.M, gamma_w, gamma_e))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12 * scale);
    const auto g2 = gamma_e_min(m, a.J_p, a.M, gamma_w);
    const auto gn = chain_gamma_e_min(c, d.J_y, d.J_tool, d.M, gamma_w);
    ASSERT_EQ(g2.has_value(), gn.has_value()) << "q = " << q.transpose() << ", gamma_w " << gamma_w;
    if (g2) {
      ++certifiable;
      // Two Cholesky factors (fixed 4 × 4 and dynamic) of the same matrix: 1e-9 relative.
      EXPECT_NEAR(*gn, *g2, 1e-9 * *g2) << "q = " << q.transpose();
    }
  }
  EXPECT_GT(certifiable, 100) << "the draws must reach the certifiable case";
}

// γ_e(q; γ_w) is where P(γ_w, ·) stops being positive semidefinite: λ_min(P) is 0 there, and P is
// indefinite just below it and positive semidefinite above (P grows with γ_e).
TEST(ChainTwoChannel, GammaEIsTheSmallestThatKeepsPPositiveSemidefinite) {
  const Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/three_link_l2_gain.yaml");
  const ChainClosedLoop loop = make_chain_loop(sc, TargetVelocity::estimated);
  const PlanarChain& arm = loop.controller().arm();
  PlanarChainData d = arm.make_data();
  const UrdfArm& u = *sc.urdf_arm;
  const ChainDissipationModel m{u.K_xi, u.K_p, sc.controller.K_Fc, u.eps_xi, sc.weights.eps_s, sc.controller.k_ex,
                                loop.controller().camera_scale(), TargetVelocity::estimated};
  arm.controller_terms(u.q0, Eigen::Vector3d::Zero(), d);
  const ChainDissipationModel known = [&] {
    ChainDissipationModel k = m;
    k.loop = TargetVelocity::known;
    return k;
  }();
  const auto g_known = chain_gamma_min(known, d.J_y, d.J_tool, d.M);
  ASSERT_TRUE(g_known);
  // At or below the known loop's γ_min there is no γ_e; above it, one.
  EXPECT_FALSE(chain_gamma_e_min(m, d.J_y, d.J_tool, d.M, 0.99 * *g_known));
  const double gamma_w = 1.5 * *g_known;
  const auto g = chain_gamma_e_min(m, d.J_y, d.J_tool, d.M, gamma_w);
  ASSERT_TRUE(g);
  const double at = smallest_eigenvalue(chain_two_channel_P(m, d.J_y, d.J_tool, d.M, gamma_w, *g));
  const double scale = chain_dissipation_Q(m, d.J_y).cwiseAbs().maxCoeff();
  // λ_min(P) at γ_e: zero to the rounding of P's entries (1e-16 of its scale, times n + 2).
  EXPECT_NEAR(at, 0.0, 1e-12 * scale);
  EXPECT_LT(smallest_eigenvalue(chain_two_channel_P(m, d.J_y, d.J_tool, d.M, gamma_w, 0.99 * *g)), -1e-9 * scale);
  EXPECT_GE(smallest_eigenvalue(chain_two_channel_P(m, d.J_y, d.J_tool, d.M, gamma_w, 1.01 * *g)), 0.0);
}

// V̇ along the estimated loop's right-hand side against −xᵀQx + xᵀB_w w + xᵀb_e e_v,y, with an
// observer whose velocity is wrong on both axes (only its y error may enter): the two-channel
// equality for n joints. The target moves along Y_w, the disturbance is constant.
TEST(ChainTwoChannel, ThreeLinkStorageRateIsTheTwoChannelEquality) {
  Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/three_link_l2_gain.yaml");
  sc.plant.disturbance.force = Vec2(1.5, -0.7);
  sc.plant.disturbance.interval = {0.0, 10.0};
  sc.plant.disturbance.frequency = 0.0;
  sc.has_disturbance = true;
  const ChainClosedLoop loop = make_chain_loop(sc, TargetVelocity::estimated);
  ChainLoopWorkspace w = loop.make_workspace();
  const UrdfArm& u = *sc.urdf_arm;
  const ChainDissipationModel m{u.K_xi, u.K_p, sc.controller.K_Fc, u.eps_xi, sc.weights.eps_s, sc.controller.k_ex,
                                loop.controller().camera_scale(), TargetVelocity::estimated};
  // Two frames 50 ms apart that put the estimate's velocity at (0.02, −0.03) m/s, not (0, 0.05).
  TargetObserver observer(sc.controller.observer, 1e-4);
  const Vec2 p0 = sc.plant.target.position_at(0.0);
  observer.update(0.0, p0);
  observer.update(0.05, p0 + Vec2(0.001, -0.0015));
  std::mt19937_64 rng(267);
  double worst_ev = 0;
  for (int k = 0; k < 50; ++k) {
    const double t = 0.1 + 0.03 * k;  // inside the target's interval [0, 2] s: ṗ_wo = (0, 0.05) m/s
    const ChainState x = test::random_state_near(loop, u.q0, rng);
    ChainState dx(x.size());
    loop.rhs(x, dx, t, observer, w);
    const double Vdot = test::storage_rate(
        x, dx, t, 6, [&](double at, const ChainState& y, ChainSample& s) { loop.evaluate(at, y, observer, w, s); });
    ChainSample s;
    loop.evaluate(t, x, observer, w, s);
    PlanarChainData d = loop.controller().arm().make_data();
    loop.controller().arm().controller_terms(s.q, s.dq, d);
    Eigen::VectorXd xs(5), ws(4);
    xs << s.xi, s.s;
    ws << s.d, s.dp_wo;
    const double e_vy = s.dp_wo[1] - s.dp_wo_hat[1];
    worst_ev = std::max(worst_ev, std::abs(e_vy));
    const double model = -xs.dot(chain_dissipation_Q(m, d.J_y) * xs) +
                         xs.dot(chain_estimated_loop_B_w(m, d.J_y, d.J_tool, d.M) * ws) +
                         xs.dot(chain_estimation_error_B(m, d.J_y, d.M)) * e_vy;
    // As in test_chain_certificate.cpp: central differences leave ~1e-8 of V's scale; a missing
    // b_e e_v,y term is O(1) here (e_v,y ~ 0.08 m/s times entries of ~1e2).
    EXPECT_NEAR(Vdot, model, 1e-6 * (1.0 + std::abs(model))) << "state " << k;
  }
  EXPECT_GT(worst_ev, 0.01) << "the estimate's error must be there to be tested";
}

}  // namespace
}  // namespace visforce
