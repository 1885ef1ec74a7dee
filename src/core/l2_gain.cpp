#include "visforce/core/l2_gain.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace visforce {

double smallest_eigenvalue(const Eigen::MatrixXd& P) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P, Eigen::EigenvaluesOnly);
  return es.eigenvalues()[0];
}

std::optional<double> smallest_l2_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  Eigen::LLT<Eigen::MatrixXd> llt(A);
  if (llt.info() != Eigen::Success || smallest_eigenvalue(A) <= 0.0) return std::nullopt;
  // λ_max(G, A) = λ_max(L⁻¹ G L⁻ᵀ) with A = L Lᵀ, G = B Bᵀ: L⁻¹B's largest singular value squared.
  const Eigen::MatrixXd LB = llt.matrixL().solve(B);
  const Eigen::MatrixXd S = LB * LB.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (S + S.transpose()), Eigen::EigenvaluesOnly);
  const double lambda_max = std::max(0.0, es.eigenvalues()[S.rows() - 1]);
  return std::sqrt(0.5 * lambda_max);
}

}  // namespace visforce
