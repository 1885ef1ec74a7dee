#include "visforce/chain/chain_two_channel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "visforce/chain/chain_certificate.hpp"

namespace visforce {
namespace {

// Q − ½εᵀε − B_w B_wᵀ/(2γ_w²): A' of chain_gamma_e_min.
Eigen::MatrixXd chain_A_prime(const ChainDissipationModel& m, const TaskJacobian& J_y, const TaskJacobian& J_tool,
                              const Eigen::MatrixXd& M, double gamma_w) {
  const Eigen::MatrixXd B_w = chain_estimated_loop_B_w(m, J_y, J_tool, M);
  return chain_dissipation_Q(m, J_y) - chain_half_output_weight(m) - (B_w * B_w.transpose()) / (2.0 * gamma_w * gamma_w);
}

}  // namespace

Eigen::VectorXd chain_estimation_error_B(const ChainDissipationModel& m, const TaskJacobian& J_y, const Eigen::MatrixXd& M) {
  // The controller's ṡ_c differs from ṡ by K_xy diag(0, 1)(ṗ̂_wo − ṗ_wo) = −(0, (λ/z_wo) e_v,y), so its
  // torque M u̇_d, u̇_d ∋ K_p J_yᵀ K_Fc ṡ_c, leaves −M K_p J_yᵀ K_Fc (0, (λ/z_wo) e_v,y) in the ξ-row.
  const Eigen::Index n = J_y.cols();
  const Vec2 KFc_Kxy_ey(0.0, m.K_Fc[1] * m.camera_scale);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 2);
  b.head(n) = -M * m.K_p.asDiagonal() * J_y.transpose() * KFc_Kxy_ey;
  return b;
}

Eigen::MatrixXd chain_estimated_loop_B_w(const ChainDissipationModel& m, const TaskJacobian& J_y,
                                         const TaskJacobian& J_tool, const Eigen::MatrixXd& M) {
  ChainDissipationModel known = m;
  known.loop = TargetVelocity::known;
  return chain_dissipation_B(known, J_y, J_tool, M);
}

Eigen::MatrixXd chain_two_channel_P(const ChainDissipationModel& m, const TaskJacobian& J_y, const TaskJacobian& J_tool,
                                    const Eigen::MatrixXd& M, double gamma_w, double gamma_e) {
  const Eigen::VectorXd b = chain_estimation_error_B(m, J_y, M);
  return chain_A_prime(m, J_y, J_tool, M, gamma_w) - (b * b.transpose()) / (2.0 * gamma_e * gamma_e);
}

std::optional<double> chain_gamma_e_min(const ChainDissipationModel& m, const TaskJacobian& J_y,
                                        const TaskJacobian& J_tool, const Eigen::MatrixXd& M, double gamma_w) {
  const Eigen::MatrixXd A = chain_A_prime(m, J_y, J_tool, M, gamma_w);
  const Eigen::LLT<Eigen::MatrixXd> llt(A);
  if (llt.info() != Eigen::Success || smallest_eigenvalue(A) <= 0.0) return std::nullopt;
  // λ_max(b bᵀ, A') = bᵀA'⁻¹b = ‖L⁻¹b‖² with A' = L Lᵀ.
  const Eigen::VectorXd y = llt.matrixL().solve(chain_estimation_error_B(m, J_y, M));
  return std::sqrt(0.5 * y.squaredNorm());
}

ChainTwoChannelScan scan_chain_two_channel(const ChainDissipationModel& m, const PlanarChain& arm,
                                           const std::vector<Eigen::VectorXd>& configurations, double min_det,
                                           double gamma_w) {
  ChainTwoChannelScan s;
  s.gamma_w = gamma_w;
  double worst_a = std::numeric_limits<double>::infinity();
  const ConfigurationCounts counts =
      visit_configurations(arm, configurations, min_det, [&](const Eigen::VectorXd& q, const PlanarChainData& d) {
        if (const auto g = chain_gamma_e_min(m, d.J_y, d.J_tool, d.M, gamma_w)) {
          if (!s.gamma_e_certifiable || *g > *s.gamma_e_certifiable) {
            s.gamma_e_certifiable = *g;
            s.gamma_e_worst_q = q;
          }
        } else {
          ++s.not_certifiable;
          const double a = smallest_eigenvalue(chain_A_prime(m, d.J_y, d.J_tool, d.M, gamma_w));
          if (a < worst_a) {
            worst_a = a;
            s.worst_uncertifiable_q = q;
          }
        }
      });
  s.used = counts.used;
  s.excluded = counts.excluded;
  s.min_manipulability = counts.min_manipulability;
  return s;
}

}  // namespace visforce
