// Theorem 2 over a set of configurations: the joint-space grid and the scans.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "visforce/analysis/certificate.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce {
namespace {

DissipationModel gain_b(TargetVelocity loop) {
  const Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_b.yaml");
  return DissipationModel::from(sc.controller, sc.weights, loop);
}

// The largest root λ of det(G − λA) = 0 for 2×2 symmetric G ⪰ 0, A ≻ 0: the quadratic
// det(A) λ² − (a11 g22 + a22 g11 − 2 a12 g12) λ + det(G) = 0, solved by hand.
double largest_generalised_eigenvalue(const Mat2& G, const Mat2& A) {
  const double a = A.determinant();
  const double b = -(A(0, 0) * G(1, 1) + A(1, 1) * G(0, 0) - 2 * A(0, 1) * G(0, 1));
  const double c = G.determinant();
  return (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
}

TEST(Certificate, GridIncludesBothEnds) {
  JointRegion r;
  r.q1 = {-1.0, 2.0};
  r.q2 = {-3.0, -0.5};
  r.n = {4, 6};
  EXPECT_EQ(r.size(), 24u);
  EXPECT_EQ(r.point(0), Vec2(-1.0, -3.0));
  EXPECT_EQ(r.point(23), Vec2(2.0, -0.5));
  EXPECT_DOUBLE_EQ(r.point(6)[0], 0.0);  // the second q1 row: -1 + 3/3
}

TEST(Certificate, KnownLoopGammaMinMatchesTheBlockDiagonalClosedForm) {
  // For the known loop P is block diagonal, so γ_min² = max over the blocks of λ_max(G_i, A_i)/2,
  // with the 2×2 generalised eigenvalues from the characteristic quadratic: an independent route.
  const DissipationModel m = gain_b(TargetVelocity::known);
  const TwoLinkArm arm{ArmParameters{}};
  for (double q1 : {1.4, 1.55, 1.7}) {
    for (double q2 : {-1.7, -1.3, -1.05}) {
      const Vec2 q(q1, q2);
      const Mat2 J = arm.jacobian(q);
      const Mat2 KFc = m.K_Fc.asDiagonal();
      const Mat2 A1 = Mat2(m.K_xi.asDiagonal()) - 0.5 * Mat2(m.eps_xi.cwiseAbs2().asDiagonal());
      const Mat2 A2 = KFc * J * m.K_p.asDiagonal() * J.transpose() * KFc - 0.5 * Mat2(m.eps_s.cwiseAbs2().asDiagonal());
      const double l = std::max(largest_generalised_eigenvalue(J.transpose() * J, A1),
                                largest_generalised_eigenvalue(KFc * KFc, A2));
      const auto g = gamma_min(m, J, arm.mass_matrix(q));
      ASSERT_TRUE(g.has_value());
      // Two closed forms of the same number: agreement to rounding (1e-10 relative).
      EXPECT_NEAR(*g, std::sqrt(0.5 * l), 1e-10 * *g) << q.transpose();
    }
  }
}

TEST(Certificate, SingularConfigurationsAreExcludedAndCounted) {
  JointRegion r;
  r.q1 = {0.0, 1.0};
  r.q2 = {-std::numbers::pi, 0.0};  // both ends singular: sin q2 = 0
  r.n = {3, 5};
  r.min_det = 1e-3;
  const ConfigurationScan s = scan_region(gain_b(TargetVelocity::known), TwoLinkArm{ArmParameters{}}, r, 2.92);
  EXPECT_EQ(s.excluded, 6u);  // q2 = -π and q2 = 0, for each of 3 values of q1
  EXPECT_EQ(s.used, 9u);
  EXPECT_LT(s.min_abs_det_J, 1e-15);  // sin(π) in floating point
}

TEST(Certificate, NoGammaIsReportedAsNotCertifiableNeverAsInfinity) {
  DissipationModel m = gain_b(TargetVelocity::known);
  m.K_xi = Vec2(1.0, 1.0);  // below ½ ε_ξ² = 2: no configuration is certifiable
  JointRegion r;
  r.q1 = {1.4, 1.7};
  r.q2 = {-1.7, -1.05};
  r.n = {4, 4};
  const ConfigurationScan s = scan_region(m, TwoLinkArm{ArmParameters{}}, r, 2.92);
  EXPECT_EQ(s.not_certifiable, 16u);
  EXPECT_FALSE(s.gamma_min().has_value());
  EXPECT_FALSE(s.gamma_min_certifiable.has_value());
  ASSERT_TRUE(s.worst_uncertifiable_q.has_value());
  EXPECT_FALSE(s.holds());
}

TEST(Certificate, HoldsExactlyWhenTheGivenGammaIsAtLeastTheRegionsGammaMin) {
  const DissipationModel m = gain_b(TargetVelocity::known);
  JointRegion r;
  r.q1 = {1.4, 1.7};
  r.q2 = {-1.7, -1.05};
  r.n = {7, 9};
  const TwoLinkArm arm{ArmParameters{}};
  const auto g = scan_region(m, arm, r, std::nullopt).gamma_min();
  ASSERT_TRUE(g.has_value());
  // 1e-6 either side of γ_min: clear of the eigen-solver's rounding (see test_dissipation).
  EXPECT_TRUE(scan_region(m, arm, r, *g * (1 + 1e-6)).holds());
  EXPECT_FALSE(scan_region(m, arm, r, *g * (1 - 1e-6)).holds());
}

}  // namespace
}  // namespace visforce
