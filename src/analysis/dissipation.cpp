#include "visforce/analysis/dissipation.hpp"

#include <cmath>

#include <Eigen/Eigenvalues>

namespace visforce {

DissipationModel DissipationModel::from(const ControllerParameters& c, const OutputWeights& w, TargetVelocity loop) {
  DissipationModel m;
  m.K_xi = c.K_xi;
  m.K_p = c.K_p;
  m.K_Fc = c.K_Fc;
  m.eps_xi = w.eps_xi;
  m.eps_s = w.eps_s;
  m.k_ex = c.k_ex;
  m.camera_scale = c.camera.focal_length / c.camera.depth;
  m.loop = loop;
  return m;
}

Mat4 dissipation_Q(const DissipationModel& m, const Mat2& J_p) {
  const Mat2 KFc = m.K_Fc.asDiagonal();
  Mat4 Q = Mat4::Zero();
  Q.topLeftCorner<2, 2>() = m.K_xi.asDiagonal();
  Q.bottomRightCorner<2, 2>() = KFc * J_p * m.K_p.asDiagonal() * J_p.transpose() * KFc;
  return Q;
}

Mat4 dissipation_B(const DissipationModel& m, const Mat2& J_p, const Mat2& M) {
  const Mat2 KFc = m.K_Fc.asDiagonal();
  Mat4 B = Mat4::Zero();
  B.topLeftCorner<2, 2>() = J_p.transpose();
  B.bottomRightCorner<2, 2>() = KFc;
  if (m.loop == TargetVelocity::unknown) {
    // The torque the implementable controller leaves out, −M K_p J_pᵀ K_Fc K_xy ṗ_wo, enters V̇ as ξᵀ(·).
    const Mat2 Kxy = Vec2(m.k_ex, m.camera_scale).asDiagonal();
    B.topRightCorner<2, 2>() = -M * m.K_p.asDiagonal() * J_p.transpose() * KFc * Kxy;
  }
  return B;
}

Mat4 half_output_weight(const DissipationModel& m) {
  Vec4 e;
  e << m.eps_xi, m.eps_s;
  return (0.5 * e.cwiseAbs2()).asDiagonal();
}

Mat4 theorem2_P(const DissipationModel& m, const Mat2& J_p, const Mat2& M, double gamma) {
  const Mat4 B = dissipation_B(m, J_p, M);
  return dissipation_Q(m, J_p) - half_output_weight(m) - (B * B.transpose()) / (2.0 * gamma * gamma);
}

double min_eigenvalue(const Mat4& P) {
  Eigen::SelfAdjointEigenSolver<Mat4> es(P, Eigen::EigenvaluesOnly);
  return es.eigenvalues()[0];
}

std::optional<double> gamma_min(const DissipationModel& m, const Mat2& J_p, const Mat2& M) {
  const Mat4 A = dissipation_Q(m, J_p) - half_output_weight(m);
  Eigen::LLT<Mat4> llt(A);
  if (llt.info() != Eigen::Success || min_eigenvalue(A) <= 0.0) return std::nullopt;
  const Mat4 B = dissipation_B(m, J_p, M);
  const Mat4 G = B * B.transpose();
  // λ_max(G, A) = λ_max(L⁻¹ G L⁻ᵀ) with A = L Lᵀ.
  const Mat4 Linv = llt.matrixL().solve(Mat4::Identity());
  const Mat4 S = Linv * G * Linv.transpose();
  Eigen::SelfAdjointEigenSolver<Mat4> es(0.5 * (S + S.transpose()), Eigen::EigenvaluesOnly);
  const double lambda_max = std::max(0.0, es.eigenvalues()[3]);
  return std::sqrt(0.5 * lambda_max);
}

}  // namespace visforce
