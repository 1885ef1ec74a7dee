#include "visforce/spatial/spatial_dissipation.hpp"

#include "visforce/core/l2_gain.hpp"

namespace visforce {

SpatialDissipationModel SpatialDissipationModel::from(const SpatialController& c, const SpatialOutputWeights& w) {
  const WallTaskParameters& t = c.task().parameters();
  return {c.parameters().K_xi, c.parameters().K_p, c.K_Fc(),
          w.eps_xi,            w.eps_s,            t.focal_length / t.reference_depth,
          c.parameters().target_velocity};
}

Eigen::MatrixXd spatial_dissipation_Q(const SpatialDissipationModel& m, const TaskJacobian6& J_y) {
  const Eigen::Index n = J_y.cols();
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(n + 6, n + 6);
  Q.topLeftCorner(n, n) = m.K_xi.asDiagonal();
  Q.bottomRightCorner(6, 6) = m.K_Fc.asDiagonal() * J_y * m.K_p.asDiagonal() * J_y.transpose() * m.K_Fc.asDiagonal();
  return Q;
}

Eigen::MatrixXd spatial_dissipation_B(const SpatialDissipationModel& m, const TaskJacobian6& J_y,
                                      const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& J_tool_v,
                                      const Eigen::MatrixXd& M) {
  const Eigen::Index n = J_y.cols();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n + 6, 5);
  // The disturbance is a force on the tool: ξᵀ J_t,vᵀ d; the target moves the image rows alone,
  // s_cᵀ K_c v_o.
  B.topLeftCorner(n, 3) = J_tool_v.transpose();
  B.block(n + 1, 3, 2, 2) = m.K_Fc.segment<2>(1).asDiagonal();
  if (m.loop == TargetVelocity::unknown) {
    // The torque the implementable controller leaves out, −M K_p J_yᵀ K_Fc B_o v_o, enters V̇ as ξᵀ(·).
    Eigen::Matrix<double, 6, 2> B_o = Eigen::Matrix<double, 6, 2>::Zero();
    B_o.block<2, 2>(1, 0) = m.image_scale * Eigen::Matrix2d::Identity();
    B.topRightCorner(n, 2) = -M * m.K_p.asDiagonal() * J_y.transpose() * m.K_Fc.asDiagonal() * B_o;
  }
  return B;
}

namespace {

Eigen::MatrixXd half_output_weight(const SpatialDissipationModel& m) {
  Eigen::VectorXd e(m.eps_xi.size() + 6);
  e << m.eps_xi, m.eps_s;
  return (0.5 * e.cwiseAbs2()).asDiagonal();
}

}  // namespace

Eigen::MatrixXd spatial_theorem2_P(const SpatialDissipationModel& m, const TaskJacobian6& J_y,
                                   const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& J_tool_v,
                                   const Eigen::MatrixXd& M, double gamma) {
  const Eigen::MatrixXd B = spatial_dissipation_B(m, J_y, J_tool_v, M);
  return spatial_dissipation_Q(m, J_y) - half_output_weight(m) - (B * B.transpose()) / (2.0 * gamma * gamma);
}

std::optional<double> spatial_gamma_min(const SpatialDissipationModel& m, const TaskJacobian6& J_y,
                                        const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& J_tool_v,
                                        const Eigen::MatrixXd& M) {
  return smallest_l2_gain(spatial_dissipation_Q(m, J_y) - half_output_weight(m), spatial_dissipation_B(m, J_y, J_tool_v, M));
}

}  // namespace visforce
