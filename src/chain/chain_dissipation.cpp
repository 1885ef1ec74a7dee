#include "visforce/chain/chain_dissipation.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace visforce {

Eigen::MatrixXd chain_dissipation_Q(const ChainDissipationModel& m, const TaskJacobian& J_y) {
  const Eigen::Index n = J_y.cols();
  const Mat2 KFc = m.K_Fc.asDiagonal();
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n + 2, n + 2);
  Q.topLeftCorner(n, n) = m.K_xi.asDiagonal();
  Q.bottomRightCorner(2, 2) = KFc * J_y * m.K_p.asDiagonal() * J_y.transpose() * KFc;
  return Q;
}

Eigen::MatrixXd chain_dissipation_B(const ChainDissipationModel& m, const TaskJacobian& J_y, const TaskJacobian& J_tool,
                                    const Eigen::MatrixXd& M) {
  const Eigen::Index n = J_y.cols();
  const Mat2 KFc = m.K_Fc.asDiagonal();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n + 2, 4);
  // The disturbance is a force on the tool: ξᵀ J_toolᵀ d.
  B.topLeftCorner(n, 2) = J_tool.transpose();
  B.bottomRightCorner(2, 2) = KFc;
  if (m.loop == TargetVelocity::unknown) {
    // The torque the implementable controller leaves out, −M K_p J_yᵀ K_Fc K_xy ṗ_wo, enters V̇ as ξᵀ(·).
    const Mat2 Kxy = Vec2(m.k_ex, m.camera_scale).asDiagonal();
    B.topRightCorner(n, 2) = -M * m.K_p.asDiagonal() * J_y.transpose() * KFc * Kxy;
  }
  return B;
}

Eigen::MatrixXd chain_half_output_weight(const ChainDissipationModel& m) {
  Eigen::VectorXd e(m.eps_xi.size() + 2);
  e << m.eps_xi, m.eps_s;
  return (0.5 * e.cwiseAbs2()).asDiagonal();
}

Eigen::MatrixXd chain_theorem2_P(const ChainDissipationModel& m, const TaskJacobian& J_y, const TaskJacobian& J_tool,
                                 const Eigen::MatrixXd& M, double gamma) {
  const Eigen::MatrixXd B = chain_dissipation_B(m, J_y, J_tool, M);
  return chain_dissipation_Q(m, J_y) - chain_half_output_weight(m) - (B * B.transpose()) / (2.0 * gamma * gamma);
}

std::optional<double> chain_gamma_min(const ChainDissipationModel& m, const TaskJacobian& J_y,
                                      const TaskJacobian& J_tool, const Eigen::MatrixXd& M) {
  const Eigen::MatrixXd A = chain_dissipation_Q(m, J_y) - chain_half_output_weight(m);
  return smallest_l2_gain(A, chain_dissipation_B(m, J_y, J_tool, M));
}

}  // namespace visforce
