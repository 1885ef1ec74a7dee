// The estimated loop's two-channel dissipation inequality: b_e, P(γ_w, γ_e), γ_e(q; γ_w), and the
// equality V̇ = −xᵀQx + xᵀB_w w + xᵀb_e e_v,y along continuous estimated runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include <Eigen/Eigenvalues>

#include "visforce/analysis/certificate.hpp"
#include "visforce/analysis/two_channel.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"
#include "random_configurations.hpp"

namespace visforce {
namespace {

using test::random_configurations;

const std::string kGainA = VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml";
const std::string kGainB = VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_b.yaml";

DissipationModel model(const std::string& file) {
  const Scenario sc = load_scenario_file(file);
  return DissipationModel::from(sc.controller, sc.weights, TargetVelocity::estimated);
}

// The physical target channel (docs/paper-notes.md, item 6): the contact force does not see ẋ_wo.
const Mat4 kPhysical = Vec4(1, 1, 0, 1).asDiagonal();

TEST(TwoChannel, WithNoEstimateTheTwoChannelsAddUpToTheUnknownLoopsB) {
  // ṗ̂_wo = 0 makes e_v = ṗ_wo and the estimated loop the unknown one: B_w w + b_e ṗ_wo,y must be the
  // unknown loop's B w, for the physical channel and any ṗ_wo (and for the paper's, with ẋ_wo = 0).
  for (const std::string& file : {kGainA, kGainB}) {
    const DissipationModel m = model(file);
    DissipationModel unknown = m;
    unknown.loop = TargetVelocity::unknown;
    const TwoLinkArm arm{ArmParameters{}};
    std::mt19937 rng(21);
    std::normal_distribution<double> n01;
    for (const Vec2& q : random_configurations(30, 22)) {
      const Mat2 J = arm.jacobian(q), M = arm.mass_matrix(q);
      const Vec4 w(n01(rng), n01(rng), n01(rng), n01(rng));
      const Vec4 b_e = estimation_error_B(m, J, M);
      const Vec4 unknown_w = dissipation_B(unknown, J, M) * kPhysical * w;
      const Vec4 two_channel = estimated_loop_B_w(m, J, M) * kPhysical * w + b_e * w[3];
      // The same products in another order: agreement to a few ulps of the largest term.
      EXPECT_LE((two_channel - unknown_w).cwiseAbs().maxCoeff(), 1e-12 * unknown_w.cwiseAbs().maxCoeff()) << q.transpose();
      Vec4 wy = w;
      wy[2] = 0;
      const Vec4 paper = dissipation_B(unknown, J, M) * wy;
      EXPECT_LE((estimated_loop_B_w(m, J, M) * wy + b_e * wy[3] - paper).cwiseAbs().maxCoeff(),
                1e-12 * paper.cwiseAbs().maxCoeff());
      EXPECT_EQ(b_e.tail<2>().cwiseAbs().maxCoeff(), 0.0);  // the s-row sees ṗ_wo, not the error
    }
  }
}

TEST(TwoChannel, PIsSingularAtGammaEAndDefiniteJustAbove) {
  for (const std::string& file : {kGainA, kGainB}) {
    const DissipationModel m = model(file);
    DissipationModel known = m;
    known.loop = TargetVelocity::known;
    const TwoLinkArm arm{ArmParameters{}};
    int checked = 0;
    for (const Vec2& q : random_configurations(40, 23)) {
      const Mat2 J = arm.jacobian(q), M = arm.mass_matrix(q);
      const auto g_known = gamma_min(known, J, M);
      if (!g_known) continue;
      for (const double factor : {1.01, 2.0, 10.0}) {
        const double gamma_w = factor * *g_known;
        const auto g = gamma_e_min(m, J, M, gamma_w);
        ASSERT_TRUE(g.has_value()) << q.transpose() << " gamma_w = " << gamma_w;
        const double scale = (dissipation_Q(m, J) - half_output_weight(m)).cwiseAbs().maxCoeff();
        // At γ_e the smallest eigenvalue vanishes; the eigen-solvers' error is ~1e-13 of the scale.
        EXPECT_NEAR(min_eigenvalue(two_channel_P(m, J, M, gamma_w, *g)), 0.0, 1e-9 * scale) << q.transpose();
        // 1e-6 above γ_e P is positive definite, 1e-6 below it is not.
        EXPECT_GT(min_eigenvalue(two_channel_P(m, J, M, gamma_w, *g * (1 + 1e-6))), 0.0) << q.transpose();
        EXPECT_LT(min_eigenvalue(two_channel_P(m, J, M, gamma_w, *g * (1 - 1e-6))), 0.0) << q.transpose();
        ++checked;
      }
    }
    EXPECT_GT(checked, 60);
  }
}

TEST(TwoChannel, GammaEIsTheLargestGeneralisedEigenvalueByAnotherSolver) {
  // γ_e² = λ_max(b_e b_eᵀ, A')/2 from Eigen's generalised symmetric solver, against the rank-one
  // Cholesky formula of gamma_e_min.
  const DissipationModel m = model(kGainA);
  DissipationModel known = m;
  known.loop = TargetVelocity::known;
  const TwoLinkArm arm{ArmParameters{}};
  for (const Vec2& q : random_configurations(30, 24)) {
    const Mat2 J = arm.jacobian(q), M = arm.mass_matrix(q);
    const auto g_known = gamma_min(known, J, M);
    if (!g_known) continue;
    const double gamma_w = 1.5 * *g_known;
    const Mat4 B_w = estimated_loop_B_w(m, J, M);
    const Mat4 A = dissipation_Q(m, J) - half_output_weight(m) - B_w * B_w.transpose() / (2 * gamma_w * gamma_w);
    const Vec4 b = estimation_error_B(m, J, M);
    Eigen::GeneralizedSelfAdjointEigenSolver<Mat4> es(b * b.transpose(), A, Eigen::EigenvaluesOnly);
    const double expected = std::sqrt(0.5 * es.eigenvalues().maxCoeff());
    // Two algorithms on a matrix pencil whose condition is ~1e4 here: 1e-9 relative.
    EXPECT_NEAR(*gamma_e_min(m, J, M, gamma_w), expected, 1e-9 * expected) << q.transpose();
  }
}

TEST(TwoChannel, NoGammaEAtOrBelowTheKnownLoopsGamma) {
  // γ_w below γ_min of the known loop leaves A' indefinite: no γ_e can help.
  const DissipationModel m = model(kGainA);
  DissipationModel known = m;
  known.loop = TargetVelocity::known;
  const TwoLinkArm arm{ArmParameters{}};
  const Vec2 q(1.5, -1.4);
  const Mat2 J = arm.jacobian(q), M = arm.mass_matrix(q);
  const double g = *gamma_min(known, J, M);
  EXPECT_FALSE(gamma_e_min(m, J, M, 0.99 * g).has_value());
  EXPECT_TRUE(gamma_e_min(m, J, M, 1.01 * g).has_value());
  // and γ_e falls as γ_w grows: the w-channel takes less of Q − ½εᵀε.
  EXPECT_GT(*gamma_e_min(m, J, M, 1.01 * g), *gamma_e_min(m, J, M, 2 * g));
}

TEST(TwoChannel, BoundsTheUnknownLoopsGammaThroughEvEqualsPdot) {
  // With ṗ̂ = 0 the two-channel inequality at (γ_w, γ_e) gives the unknown loop's single-channel one at
  // γ = √(γ_w² + γ_e²). So γ_min of the unknown loop (its physical channel, computed here by another
  // solver) is at most √(γ_w² + γ_e(q; γ_w)²) for every γ_w: an independent check of b_e's size.
  const DissipationModel m = model(kGainA);
  DissipationModel known = m;
  known.loop = TargetVelocity::known;
  DissipationModel unknown = m;
  unknown.loop = TargetVelocity::unknown;
  const TwoLinkArm arm{ArmParameters{}};
  double tightest = 0;
  for (const Vec2& q : random_configurations(30, 25)) {
    const Mat2 J = arm.jacobian(q), M = arm.mass_matrix(q);
    const auto g_known = gamma_min(known, J, M);
    if (!g_known) continue;
    const Mat4 B = dissipation_B(unknown, J, M) * kPhysical;
    const Mat4 A = dissipation_Q(m, J) - half_output_weight(m);
    Eigen::GeneralizedSelfAdjointEigenSolver<Mat4> es(B * B.transpose(), A, Eigen::EigenvaluesOnly);
    const double g_unknown = std::sqrt(0.5 * es.eigenvalues().maxCoeff());
    double best = std::numeric_limits<double>::infinity();
    for (double f = 1.001; f < 1e4; f *= 1.05) {
      const double gw = f * *g_known;
      const double ge = *gamma_e_min(m, J, M, gw);
      best = std::min(best, std::hypot(gw, ge));
      EXPECT_LE(g_unknown, std::hypot(gw, ge) * (1 + 1e-9)) << q.transpose() << " gamma_w = " << gw;
    }
    tightest = std::max(tightest, g_unknown / best);
  }
  // How close the best split comes to the unknown loop's γ (1 would be no loss from two weights).
  std::printf("max over q of gamma_unknown / min over gamma_w of hypot(gamma_w, gamma_e) = %.4f\n", tightest);
}

// The paper's Gain A with a disturbance and a target moving along `amplitude` (a sine, so that the
// estimation error never dies out), on a fine output grid.
Scenario moving_target(const std::string& file, const std::string& amplitude, TargetVelocity loop) {
  const std::string name = loop == TargetVelocity::estimated ? "estimated" : "unknown";
  Scenario sc = load_scenario_file(file, {"controller.target_velocity=" + name, "disturbance.force=[0.4, -0.3]",
                                          "disturbance.interval=[0.5, 1.5]", "simulation.duration=2",
                                          "simulation.output_rate=1000", "initial.dq=[0.2, -0.1]"});
  sc.plant.target = TargetMotion{};
  sc.plant.target.kind = TargetMotionKind::sine;
  sc.plant.target.position = Vec2(0.3, 0.3);
  const auto comma = amplitude.find(',');
  sc.plant.target.amplitude = Vec2(std::stod(amplitude.substr(0, comma)), std::stod(amplitude.substr(comma + 1)));
  sc.plant.target.frequency = 0.5;
  sc.controller.target = sc.plant.target;
  return sc;
}

struct Mismatch {
  double worst = 0;       // max |V̇ − (−xᵀQx + xᵀB_w w + xᵀb_e e)|
  double scale = 0;       // max of |xᵀQx| + |xᵀB_w w| + |xᵀb_e e|
  double e_scale = 0;     // max |xᵀb_e e|: the error channel really is exercised
  std::size_t checked = 0;
};

// V̇ at each output sample of the run by central differences along the flow: V(t + τ, x + τ ẋ) with
// ẋ = (q̇, q̈) the loop's own at the sample, whose τ-derivative at 0 is V̇ along the trajectory
// through (t, x), by the five-point stencil. Differences of the sampled V (test_dissipation.cpp)
// carry the dense output's interpolation error, which limits them to ~1e-3; these do not.
// `unrestricted`: b_e with both components of e_v (K_xy in full), as if the controller fed ṗ̂_wo,x
// forward too.
Mismatch dissipation_mismatch(const Scenario& sc, bool unrestricted) {
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult r = simulate(sc, loop);
  EXPECT_EQ(r.status, RunStatus::ok);
  const DissipationModel m = DissipationModel::from(sc.controller, sc.weights, sc.controller.target_velocity);
  const TwoLinkArm& arm = loop.controller().arm();
  const double h = 5e-5;  // [s]
  Mismatch out;
  LoopSample at;
  for (const LoopSample& s : r.samples) {
    // V at (t + τ, x + τ ẋ).
    auto V = [&](double tau) {
      const LoopState x{s.q[0] + tau * s.dq[0], s.q[1] + tau * s.dq[1], s.dq[0] + tau * s.ddq[0],
                        s.dq[1] + tau * s.ddq[1], 0, 0, 0};
      loop.evaluate(s.t + tau, x, s.tau, at);
      return at.V;
    };
    const double vdot = (8 * (V(h) - V(-h)) - (V(2 * h) - V(-2 * h))) / (12 * h);
    Vec4 xs, w;
    xs << s.xi, s.s;
    w << s.d, s.dp_wo;
    const Vec2 e = s.dp_wo - s.dp_wo_hat;  // ṗ̂ = 0 for the unknown loop
    const Mat2 J = arm.jacobian(s.q), M = arm.mass_matrix(s.q);
    const double q_term = xs.dot(dissipation_Q(m, J) * xs);
    const double w_term = xs.dot(estimated_loop_B_w(m, J, M) * kPhysical * w);
    double e_term = xs.dot(estimation_error_B(m, J, M)) * e[1];
    if (unrestricted) {
      const Mat2 Kxy = Vec2(m.k_ex, m.camera_scale).asDiagonal();
      e_term = s.xi.dot(-M * m.K_p.asDiagonal() * J.transpose() * m.K_Fc.asDiagonal() * Kxy * e);
    }
    out.worst = std::max(out.worst, std::abs(vdot - (-q_term + w_term + e_term)));
    out.scale = std::max(out.scale, std::abs(q_term) + std::abs(w_term) + std::abs(e_term));
    out.e_scale = std::max(out.e_scale, std::abs(e_term));
    ++out.checked;
  }
  return out;
}

TEST(TwoChannel, EqualityHoldsAlongTheContinuousEstimatedLoop) {
  // Tolerance 1e-9 of the terms' size: the stencil's truncation h⁴/30 |V⁽⁵⁾|, with V varying on the
  // loop's fastest time constant τ ≈ 5 ms at most, is (h/τ)⁴/30 ≈ 3e-10 of |V̇| for h = 50 µs; its
  // rounding, V's evaluation error (~1e-15 of its largest terms) over h, is ~1e-11 of the scale. A
  // wrong b_e (a missing factor, the wrong gain component) is off by O(1) of the error term, which
  // is itself ≥ 1e-3 of the scale.
  for (const std::string& file : {kGainA, kGainB}) {
    const Mismatch r = dissipation_mismatch(moving_target(file, "0,0.02", TargetVelocity::estimated), false);
    std::printf("%s: max |V̇ - (-xᵀQx + xᵀB_w w + xᵀb_e e)| = %.3g of %.3g (error term up to %.3g), %zu samples\n",
                file.c_str(), r.worst, r.scale, r.e_scale, r.checked);
    EXPECT_LT(r.worst, 1e-9 * r.scale) << file;
    EXPECT_GT(r.e_scale, 1e-3 * r.scale) << file;
    EXPECT_GT(r.checked, 1000u);
  }
}

TEST(TwoChannel, OnlyTheFedForwardComponentOfTheErrorEnters) {
  // A target moving along X_w and Y_w: the controller feeds forward ẏ̂_wo alone, so e_v,x has no
  // channel. b_e with e_v,y matches; b_e with the whole of K_xy e_v does not.
  const Scenario sc = moving_target(kGainA, "0.01,0.02", TargetVelocity::estimated);
  const Mismatch y_only = dissipation_mismatch(sc, false);
  EXPECT_LT(y_only.worst, 1e-9 * y_only.scale);
  const Mismatch both = dissipation_mismatch(sc, true);
  EXPECT_GT(both.worst, 1e-3 * both.scale);
  std::printf("target along X and Y: mismatch %.3g (e_v,y), %.3g (K_xy e_v), of %.3g\n", y_only.worst, both.worst,
              y_only.scale);
}

TEST(TwoChannel, TheUnknownLoopSatisfiesItWithTheErrorEqualToTheVelocity) {
  // The unknown loop is the estimated one with ṗ̂ ≡ 0: its run obeys the same equality with e_v = ṗ_wo.
  const Mismatch r = dissipation_mismatch(moving_target(kGainA, "0,0.02", TargetVelocity::unknown), false);
  EXPECT_LT(r.worst, 1e-9 * r.scale);
  EXPECT_GT(r.e_scale, 1e-3 * r.scale);
}

TEST(TwoChannel, RegionScanTakesTheLargestGammaEAndCountsTheUncertifiable) {
  const Scenario sc = load_scenario_file(kGainA);
  const DissipationModel m = DissipationModel::from(sc.controller, sc.weights, TargetVelocity::estimated);
  const TwoLinkArm arm(sc.controller.arm);
  JointRegion region = sc.region;
  region.n = {7, 9};
  DissipationModel known = m;
  known.loop = TargetVelocity::known;
  const ConfigurationScan k = scan_region(known, arm, region, std::nullopt);
  ASSERT_TRUE(k.gamma_min().has_value());
  const TwoChannelScan s = scan_two_channel(m, arm, region, 1.01 * *k.gamma_min());
  ASSERT_TRUE(s.gamma_e().has_value());
  double largest = 0;
  for (std::size_t i = 0; i < region.size(); ++i) {
    const Vec2 q = region.point(i);
    largest = std::max(largest, *gamma_e_min(m, arm.jacobian(q), arm.mass_matrix(q), s.gamma_w));
  }
  EXPECT_EQ(*s.gamma_e(), largest);
  EXPECT_EQ(s.used, region.size());
  // Below the known loop's γ over the region some points have no γ_e, and the scan says where.
  const TwoChannelScan low = scan_two_channel(m, arm, region, 0.99 * *k.gamma_min());
  EXPECT_GT(low.not_certifiable, 0u);
  EXPECT_FALSE(low.gamma_e().has_value());
  EXPECT_TRUE(low.worst_uncertifiable_q.has_value());
}

}  // namespace
}  // namespace visforce
