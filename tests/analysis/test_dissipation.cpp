// Theorem 2's matrices: P of (28), γ_min in closed form, and the dissipation equality
// V̇ = −xᵀQx + xᵀBw along simulated runs of both loops.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "visforce/analysis/dissipation.hpp"
#include "visforce/io/scenario_file.hpp"
#include "random_configurations.hpp"

namespace visforce {
namespace {

using test::random_configurations;

DissipationModel paper_gain_a(TargetVelocity loop) {
  const Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml");
  return DissipationModel::from(sc.controller, sc.weights, loop);
}

TEST(Dissipation, KnownLoopPEqualsEquation28) {
  const DissipationModel m = paper_gain_a(TargetVelocity::known);
  const TwoLinkArm arm{ArmParameters{}};
  for (const Vec2& q : random_configurations(50, 11)) {
    const Mat2 J = arm.jacobian(q), M = arm.mass_matrix(q);
    const double gamma = 5.54;
    // (28), written out block by block from the paper.
    const Mat2 Kxi = m.K_xi.asDiagonal(), Kp = m.K_p.asDiagonal(), KFc = m.K_Fc.asDiagonal();
    const Mat2 exi = m.eps_xi.asDiagonal(), es = m.eps_s.asDiagonal();
    Mat4 P28 = Mat4::Zero();
    P28.topLeftCorner<2, 2>() = Kxi - 0.5 * exi.transpose() * exi - J.transpose() * J / (2 * gamma * gamma);
    P28.bottomRightCorner<2, 2>() = KFc.transpose() * J * Kp * J.transpose() * KFc - 0.5 * es.transpose() * es -
                                    KFc.transpose() * KFc / (2 * gamma * gamma);
    // Same arithmetic in another order: agreement to a few ulps of the largest entry.
    EXPECT_LE((theorem2_P(m, J, M, gamma) - P28).cwiseAbs().maxCoeff(), 1e-12 * P28.cwiseAbs().maxCoeff());
  }
}

TEST(Dissipation, UnknownLoopBHasTheOmittedTorqueBlock) {
  const DissipationModel m = paper_gain_a(TargetVelocity::unknown);
  const TwoLinkArm arm{ArmParameters{}};
  const Vec2 q(1.5, -1.4);
  const Mat2 J = arm.jacobian(q), M = arm.mass_matrix(q);
  const Mat4 B = dissipation_B(m, J, M);
  const Mat2 expected = -M * m.K_p.asDiagonal() * J.transpose() * m.K_Fc.asDiagonal() *
                        Vec2(m.k_ex, m.camera_scale).asDiagonal();
  EXPECT_LE((B.topRightCorner<2, 2>() - expected).cwiseAbs().maxCoeff(), 1e-12 * expected.cwiseAbs().maxCoeff());
  const Mat4 B_known = dissipation_B(paper_gain_a(TargetVelocity::known), J, M);
  const Mat2 top_right = B_known.topRightCorner<2, 2>();
  EXPECT_EQ(top_right.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Dissipation, PIsSingularAtGammaMinAndDefiniteAbove) {
  for (const TargetVelocity loop : {TargetVelocity::known, TargetVelocity::unknown}) {
    const DissipationModel m = paper_gain_a(loop);
    const TwoLinkArm arm{ArmParameters{}};
    for (const Vec2& q : random_configurations(40, 12)) {
      const Mat2 J = arm.jacobian(q), M = arm.mass_matrix(q);
      const auto g = gamma_min(m, J, M);
      if (!g) continue;
      const double scale = (dissipation_Q(m, J) - half_output_weight(m)).cwiseAbs().maxCoeff();
      // At γ_min the smallest eigenvalue vanishes; the eigen-solvers' error is ~1e-13 of the scale.
      EXPECT_NEAR(min_eigenvalue(theorem2_P(m, J, M, *g)), 0.0, 1e-9 * scale) << q.transpose();
      // 1e-6 above γ_min P is positive definite, 1e-6 below it is not.
      EXPECT_GT(min_eigenvalue(theorem2_P(m, J, M, *g * (1 + 1e-6))), 0.0) << q.transpose();
      EXPECT_LT(min_eigenvalue(theorem2_P(m, J, M, *g * (1 - 1e-6))), 0.0) << q.transpose();
    }
  }
}

TEST(Dissipation, NoGammaWhenQMinusOutputWeightIsIndefinite) {
  DissipationModel m = paper_gain_a(TargetVelocity::known);
  m.K_xi = Vec2(1.0, 5.0);  // K_ξ1 = 1 < ½ ε_ξ1² = 2: no γ can help
  const TwoLinkArm arm{ArmParameters{}};
  const Vec2 q(1.5, -1.4);
  EXPECT_FALSE(gamma_min(m, arm.jacobian(q), arm.mass_matrix(q)).has_value());
}

// V̇ (central differences of the sampled V) against −xᵀQx + xᵀBw at the samples.
double max_dissipation_mismatch(const Scenario& sc, bool physical_target_channel, double* vdot_scale) {
  const ClosedLoop loop = make_closed_loop(sc);
  const SimulationResult r = simulate(loop, initial_state(sc), sc.simulation);
  EXPECT_EQ(r.status, RunStatus::ok);
  const DissipationModel m = DissipationModel::from(sc.controller, sc.weights, sc.controller.target_velocity);
  const TwoLinkArm& arm = loop.controller().arm();
  std::vector<double> breaks;
  sc.plant.target.breakpoints(sc.simulation.duration, breaks);
  sc.plant.disturbance.breakpoints(sc.simulation.duration, breaks);
  const double h = 1.0 / sc.simulation.output_rate;
  double worst = 0, scale = 0;
  for (std::size_t k = 1; k + 1 < r.samples.size(); ++k) {
    const LoopSample& s = r.samples[k];
    bool near_break = false;
    for (double b : breaks) near_break |= std::abs(s.t - b) < 2.5 * h;  // V̇ jumps there
    if (near_break) continue;
    const double vdot = (r.samples[k + 1].V - r.samples[k - 1].V) / (2 * h);
    Vec4 x, w;
    x << s.xi, s.s;
    w << s.d, s.dp_wo;
    const Mat2 J = arm.jacobian(s.q), M = arm.mass_matrix(s.q);
    Mat4 B = dissipation_B(m, J, M);
    if (physical_target_channel) B = B * Vec4(1, 1, 0, 1).asDiagonal();  // docs/paper-notes.md, item 6
    const double predicted = -x.dot(dissipation_Q(m, J) * x) + x.dot(B * w);
    worst = std::max(worst, std::abs(vdot - predicted));
    scale = std::max(scale, std::abs(predicted));
  }
  *vdot_scale = scale;
  return worst;
}

Scenario disturbed_gain_a(TargetVelocity loop, const std::string& target_velocity) {
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml",
                            {"controller.target_velocity=" + std::string(loop == TargetVelocity::known ? "known" : "unknown"),
                             "disturbance.force=[0.4, -0.3]", "disturbance.interval=[0.5, 1.5]",
                             "target.velocity=" + target_velocity, "simulation.duration=3",
                             "simulation.output_rate=10000"});
}

TEST(Dissipation, EqualityHoldsAlongBothLoopsWithDisturbance) {
  for (const TargetVelocity loop : {TargetVelocity::known, TargetVelocity::unknown}) {
    double scale = 0;
    const double err = max_dissipation_mismatch(disturbed_gain_a(loop, "[0, 0.05]"), false, &scale);
    // Central differences at h = 1e-4 s: truncation h²/6 |V⃛| with V varying on the loop's fastest
    // time constant (~5 ms for Gain A), and interpolation error of the dense output (rtol 1e-9):
    // together below 1e-3 of the largest |V̇|.
    EXPECT_LT(err, 1e-3 * scale) << (loop == TargetVelocity::known ? "known" : "unknown");
    std::printf("max |V̇ - (-xᵀQx + xᵀBw)| = %.3g, max |V̇| = %.3g\n", err, scale);
    EXPECT_GT(scale, 1e-3);  // the run really is disturbed
  }
}

TEST(Dissipation, TargetMotionAlongTheWallNormalEntersOnlyThroughTheImage) {
  // A target moving along X_w: the paper's B (K_xy ṗ_wo) predicts an effect on s1 that the physics
  // does not have; the physical channel blockdiag(I, diag(0, 1)) matches, the paper's does not.
  for (const TargetVelocity loop : {TargetVelocity::known, TargetVelocity::unknown}) {
    double scale = 0;
    const Scenario sc = disturbed_gain_a(loop, "[0.02, 0.05]");
    const double physical = max_dissipation_mismatch(sc, true, &scale);
    EXPECT_LT(physical, 1e-3 * scale);
    const double paper = max_dissipation_mismatch(sc, false, &scale);
    EXPECT_GT(paper, 1e-2 * scale);
    std::printf("target along X: |V̇ - predicted| = %.3g (physical B), %.3g (paper's B), max |V̇| = %.3g\n",
                physical, paper, scale);
  }
}

}  // namespace
}  // namespace visforce
