// The storage function V (23), the output ν = N x and supply rate uᵀν of Lemma 1, and (27):
// with the inputs (26) the supply is −xᵀNᵀKNx.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/LU>

#include "visforce/core/arm.hpp"
#include "visforce/core/storage.hpp"

namespace {

using namespace visforce;

const TwoLinkArm kArm{ArmParameters{}};
const Vec2 kK_Fc{10.0, 0.1}, kK_xi{0.1, 0.1}, kK_p{1.0, 0.1};
constexpr double kKex = 200.0, kScale = 2000.0;  // k_ex [N/m], λ/z_wo [px/m]

Vec2 random_vec(std::mt19937& rng, double r) {
  std::uniform_real_distribution<double> u(-r, r);
  return Vec2(u(rng), u(rng));
}

Vec2 random_q(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  return Vec2(u(rng), u(rng));
}

TEST(StorageFunction, NonNegativeAndZeroOnlyAtOrigin) {
  std::mt19937 rng(1);
  for (int n = 0; n < 1000; ++n) {
    const Mat2 M = kArm.mass_matrix(random_q(rng));
    const Vec2 xi = random_vec(rng, 10.0), s = random_vec(rng, 300.0);
    EXPECT_EQ(storage_function(M, Vec2::Zero(), Vec2::Zero(), kK_Fc, kKex, kScale), 0.0);
    // Strictly positive off the origin, also when only one block or one component is non-zero.
    EXPECT_GT(storage_function(M, xi, s, kK_Fc, kKex, kScale), 0.0);
    EXPECT_GT(storage_function(M, xi, Vec2::Zero(), kK_Fc, kKex, kScale), 0.0);
    EXPECT_GT(storage_function(M, Vec2::Zero(), Vec2(s[0], 0.0), kK_Fc, kKex, kScale), 0.0);
    EXPECT_GT(storage_function(M, Vec2::Zero(), Vec2(0.0, s[1]), kK_Fc, kKex, kScale), 0.0);
    // V = ½ xᵀ blockdiag(M, K_Fc K_xy⁻¹) x; rounding of a sum of a few positive products.
    Vec4 x;
    x << xi, s;
    Mat4 P = Mat4::Zero();
    P.topLeftCorner<2, 2>() = M;
    P(2, 2) = kK_Fc[0] / kKex;
    P(3, 3) = kK_Fc[1] / kScale;
    const double V = storage_function(M, xi, s, kK_Fc, kKex, kScale);
    EXPECT_NEAR(V, 0.5 * x.dot(P * x), 1e-13 * V);
  }
}

TEST(StorageSupply, Eq27WithInputs26) {
  std::mt19937 rng(2);
  const Mat4 K = gain_matrix(kK_xi, kK_p);
  for (int n = 0; n < 1000; ++n) {
    const Mat2 J = kArm.jacobian(random_q(rng));
    const Vec2 xi = random_vec(rng, 10.0), s = random_vec(rng, 300.0);
    Vec4 x;
    x << xi, s;
    const Mat4 N = passivity_output_matrix(J, kK_Fc);
    EXPECT_LE((passivity_output(J, kK_Fc, xi, s) - N * x).cwiseAbs().maxCoeff(), 1e-12 * (N * x).norm());
    // u = −K N x of (26), i.e. u_ξ = −K_ξ ξ and u_d = K_p J_pᵀ K_Fc s.
    const Vec4 u = -K * N * x;
    EXPECT_LE((u.tail<2>() - kK_p.cwiseProduct(J.transpose() * kK_Fc.cwiseProduct(s))).norm(), 1e-12 * u.norm());
    const double uv = supply_rate(J, kK_Fc, xi, s, u.head<2>(), u.tail<2>());
    const double expected = -x.dot(N.transpose() * K * N * x);
    // Rounding only: both sides are sums of a few products of size |ν|ᵀK|ν|.
    EXPECT_NEAR(uv, expected, 1e-12 * std::abs(expected));
    EXPECT_LE(uv, 0.0);  // K > 0: the supply with (26) is dissipative
  }
}

TEST(StorageOutputMatrix, NonsingularIffJacobianNonsingular) {
  std::mt19937 rng(3);
  for (int n = 0; n < 1000; ++n) {
    const Vec2 q = random_q(rng);
    const Mat2 J = kArm.jacobian(q);
    const Mat4 N = passivity_output_matrix(J, kK_Fc);
    // det N = det(−J_pᵀ K_Fc) = det J_p · k_F k_c (2×2: the sign of −I² cancels).
    const double detJ = kArm.jacobian_determinant(q);
    EXPECT_NEAR(N.determinant(), detJ * kK_Fc[0] * kK_Fc[1], 1e-12);
    EXPECT_NEAR(N.determinant(), (-J.transpose() * kK_Fc.asDiagonal()).determinant(), 1e-14);
  }
  // At the singular configurations q2 = 0 (stretched) and q2 = π (folded) N loses rank.
  for (const double q2 : {0.0, std::numbers::pi, -0.5, 1.2}) {
    const Mat2 J = kArm.jacobian(Vec2(0.7, q2));
    const Eigen::FullPivLU<Mat4> lu(passivity_output_matrix(J, kK_Fc));
    const bool singular = std::abs(kArm.jacobian_determinant(Vec2(0.7, q2))) < 1e-12;
    EXPECT_EQ(lu.rank(), singular ? 3 : 4) << "q2 = " << q2;
  }
}

}  // namespace
