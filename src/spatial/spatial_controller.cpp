#include "visforce/spatial/spatial_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"

namespace visforce {
namespace {

void check_gain(double v, const std::string& name) {
  if (!(std::isfinite(v) && v > 0)) throw std::invalid_argument(name + " = " + format_shortest(v) + ": must be finite and > 0");
}

void check_joint_gains(const Eigen::VectorXd& v, int n, const std::string& name) {
  if (v.size() != n) {
    throw std::invalid_argument(name + ": has " + std::to_string(v.size()) + " entries, must have one per joint (" +
                                std::to_string(n) + ")");
  }
  for (Eigen::Index i = 0; i < v.size(); ++i) check_gain(v[i], name + "[" + std::to_string(i) + "]");
}

}  // namespace

SpatialController::SpatialController(WallTask task, const SpatialControllerParameters& p)
    : task_(std::move(task)), p_(p) {
  check_joint_gains(p.K_xi, task_.dof(), "K_xi");
  check_joint_gains(p.K_p, task_.dof(), "K_p");
  check_gain(p.k_F, "k_F");
  check_gain(p.K_c[0], "K_c[0]");
  check_gain(p.K_c[1], "K_c[1]");
  check_gain(p.k_R, "k_R");
  if (p.image == ImageSource::predicted && p.target_velocity != TargetVelocity::estimated) {
    throw std::invalid_argument("image = predicted: needs target_velocity = estimated (the prediction is the observer's)");
  }
  K_Fc_ << p.k_F, p.K_c[0], p.K_c[1], p.k_R, p.k_R, p.k_R;
}

SpatialControllerOutput SpatialController::make_output() const {
  SpatialControllerOutput out(task_.make_data());
  const Eigen::Index n = task_.dof();
  for (Eigen::VectorXd* v : {&out.JtKs, &out.u_d, &out.du_d, &out.xi, &out.u_xi, &out.tau}) *v = Eigen::VectorXd::Zero(n);
  return out;
}

void SpatialController::update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                               const Eigen::Vector3d& p_o, const Eigen::Vector2d& v_o, const Eigen::Vector3d& F,
                               SpatialControllerOutput& out) const noexcept {
  WallTaskData& d = out.task;
  task_.evaluate(q, dq, p_o, d);
  // The force error from the measured force, not from the controller's model of the wall.
  d.s[0] = task_.parameters().wall.normal.dot(F) - task_.parameters().desired_force;
  law(q, dq, v_o, F, out);
}

void SpatialController::update_from_measurements(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                 const Eigen::Ref<const Eigen::VectorXd>& dq, double s_F,
                                          const Eigen::Vector2d& s_c, const Eigen::Vector2d& v_o,
                                          const Eigen::Vector3d& F, SpatialControllerOutput& out) const noexcept {
  WallTaskData& d = out.task;
  // J_y, J̇_y, K and the frames do not depend on the target: any point of its plane will do.
  task_.evaluate(q, dq, task_.parameters().target_plane.point, d);
  d.s[0] = s_F;
  d.s.segment<2>(1) = s_c;
  law(q, dq, v_o, F, out);
}

void SpatialController::law(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                            const Eigen::Vector2d& v_o, const Eigen::Vector3d& F,
                            SpatialControllerOutput& out) const noexcept {
  WallTaskData& d = out.task;
  out.K_Fc_s = K_Fc_.cwiseProduct(d.s);
  out.JtKs.noalias() = d.J_y.transpose() * out.K_Fc_s;
  out.u_d = p_.K_p.cwiseProduct(out.JtKs);
  const Eigen::Vector2d v = p_.target_velocity == TargetVelocity::unknown ? Eigen::Vector2d::Zero() : v_o;
  out.ds.noalias() = -d.K * (d.J_y * dq);
  out.ds.noalias() += task_.target_input() * v;
  out.du_d.noalias() = d.dJ_y.transpose() * out.K_Fc_s;
  out.du_d.noalias() += d.J_y.transpose() * K_Fc_.cwiseProduct(out.ds);
  out.du_d = p_.K_p.cwiseProduct(out.du_d);
  out.xi = dq - out.u_d;
  out.u_xi = -p_.K_xi.cwiseProduct(out.xi);

  const RobotModel& model = task_.model();
  RobotData& r = d.robot;
  const Eigen::MatrixXd& M = model.mass_matrix(q, r);
  out.tau.noalias() = M * out.du_d;
  out.tau += out.u_xi + out.JtKs;
  out.tau += model.coriolis_times(q, dq, out.u_d, r);
  out.tau += model.gravity(q, r);
  out.tau.noalias() -= d.J_tool.topRows<3>().transpose() * F;
}

}  // namespace visforce
