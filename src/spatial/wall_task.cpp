#include "visforce/spatial/wall_task.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"

namespace visforce {
namespace {

constexpr double kTolerance = 1e-9;  // unit vectors and rotations as a user writes them, to 9 digits

std::string vector_text(const Eigen::Vector3d& v) {
  return "[" + format_shortest(v[0]) + ", " + format_shortest(v[1]) + ", " + format_shortest(v[2]) + "]";
}

void check_unit(const Eigen::Vector3d& n, const std::string& name) {
  if (!n.allFinite() || std::abs(n.norm() - 1.0) > kTolerance) {
    throw std::invalid_argument(name + " = " + vector_text(n) + ": must be a unit vector (|n| = 1 to 1e-9)");
  }
}

void check_positive(double v, const std::string& name) {
  if (!(std::isfinite(v) && v > 0)) throw std::invalid_argument(name + " = " + format_shortest(v) + ": must be finite and > 0");
}

Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0;
  return m;
}

}  // namespace

WallTask::WallTask(RobotModel model, const WallTaskParameters& p) : model_(std::move(model)), p_(p), n_(model_.dof()) {
  check_unit(p.wall.normal, "wall.normal");
  check_unit(p.target_plane.normal, "target_plane.normal");
  if (!p.wall.point.allFinite()) throw std::invalid_argument("wall.point = " + vector_text(p.wall.point) + ": must be finite");
  if (!p.target_plane.point.allFinite()) {
    throw std::invalid_argument("target_plane.point = " + vector_text(p.target_plane.point) + ": must be finite");
  }
  const Eigen::Matrix3d& R = p.R_d;
  if (!R.allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > kTolerance ||
      std::abs(R.determinant() - 1.0) > kTolerance) {
    throw std::invalid_argument("R_d: must be a rotation (R_dᵀ R_d = I and det R_d = 1 to 1e-9)");
  }
  if ((R.col(2) + p.target_plane.normal).cwiseAbs().maxCoeff() > kTolerance) {
    throw std::invalid_argument("R_d's z axis = " + vector_text(R.col(2)) +
                                ": must be −target_plane.normal (the camera looks at the target plane)");
  }
  check_positive(p.stiffness, "stiffness");
  check_positive(p.focal_length, "focal_length");
  check_positive(p.reference_depth, "reference_depth");
  if (!std::isfinite(p.desired_force)) throw std::invalid_argument("desired_force = " + format_shortest(p.desired_force) + ": must be finite");
  if (!p.desired_image.allFinite()) throw std::invalid_argument("desired_image: must be finite");
}

WallTaskData WallTask::make_data() const {
  WallTaskData d(model_.make_data());
  for (TaskJacobian6* J : {&d.J_tool, &d.J_cam, &d.dJ_tool, &d.dJ_cam, &d.J_y, &d.dJ_y}) *J = TaskJacobian6::Zero(6, n_);
  return d;
}

Eigen::Matrix<double, 6, 2> WallTask::target_input() const {
  Eigen::Matrix<double, 6, 2> B = Eigen::Matrix<double, 6, 2>::Zero();
  B.block<2, 2>(1, 0) = (p_.focal_length / p_.reference_depth) * Eigen::Matrix2d::Identity();
  return B;
}

Eigen::Vector2d WallTask::rotate_image(const Eigen::Vector2d& f, const Eigen::Matrix3d& R_c, const Eigen::Matrix3d& R_d,
                                       double focal_length) noexcept {
  // K⁻¹[f; 1] is the target's bearing in the camera's frame; R_dᵀR_c turns it into R_d's.
  const Eigen::Vector3d m = R_d.transpose() * R_c * Eigen::Vector3d(f[0] / focal_length, f[1] / focal_length, 1.0);
  return focal_length * Eigen::Vector2d(m[0] / m[2], m[1] / m[2]);
}

Eigen::Vector2d WallTask::frame_image_error(const Eigen::Vector2d& f, const FramePose& camera) const noexcept {
  const double h = p_.target_plane.normal.dot(camera.p - p_.target_plane.point);
  return (h / p_.reference_depth) * rotate_image(f, camera.R, p_.R_d, p_.focal_length) - p_.desired_image;
}

Eigen::Vector2d WallTask::frame_target(const Eigen::Vector2d& f, const FramePose& camera) const noexcept {
  const Eigen::Vector3d r = camera.p - p_.target_plane.point;
  const double h = p_.target_plane.normal.dot(r);
  return p_.R_d.leftCols<2>().transpose() * r + (h / p_.focal_length) * rotate_image(f, camera.R, p_.R_d, p_.focal_length);
}

Eigen::Vector2d WallTask::target_image_error(const Eigen::Vector2d& u, const FramePose& camera) const noexcept {
  const Eigen::Vector2d camera_at = p_.R_d.leftCols<2>().transpose() * (camera.p - p_.target_plane.point);
  return (p_.focal_length / p_.reference_depth) * (u - camera_at) - p_.desired_image;
}

Eigen::Vector3d WallTask::skew_part(const Eigen::Matrix3d& R) noexcept {
  return 0.5 * Eigen::Vector3d(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
}

Eigen::Matrix3d WallTask::orientation_rate_map(const Eigen::Matrix3d& R_e) noexcept {
  return 0.5 * (R_e.trace() * Eigen::Matrix3d::Identity() - R_e.transpose());
}

void WallTask::evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                        const Eigen::Vector3d& p_o, WallTaskData& d) const noexcept {
  RobotData& r = d.robot;
  d.tool = model_.frame_pose(RobotFrame::tool, q, r);
  d.J_tool = model_.jacobian(RobotFrame::tool, q, r);
  d.dJ_tool = model_.jacobian_derivative(RobotFrame::tool, q, dq, r);
  d.camera = model_.frame_pose(RobotFrame::camera, q, r);
  d.J_cam = model_.jacobian(RobotFrame::camera, q, r);
  d.dJ_cam = model_.jacobian_derivative(RobotFrame::camera, q, dq, r);

  const Eigen::Vector3d& n = p_.wall.normal;
  const Eigen::Vector3d& n_o = p_.target_plane.normal;
  const Eigen::Matrix3d& R_c = d.camera.R;
  const Eigen::Matrix3d& R_d = p_.R_d;
  const double lambda = p_.focal_length, z_d = p_.reference_depth;

  // The wall: δ and F of docs/three-d.md.
  d.penetration = n.dot(p_.wall.point - d.tool.p);
  const bool touching = p_.contact == ContactModel::bilateral || d.penetration >= 0;
  d.force = touching ? Eigen::Vector3d(p_.stiffness * d.penetration * n) : Eigen::Vector3d::Zero();

  // The images: the real one, the virtual one of the camera at R_d, and the height h they need.
  const Eigen::Vector3d r_o = p_o - d.camera.p;
  d.image_depth = R_c.col(2).dot(r_o);
  d.image = (lambda / d.image_depth) * Eigen::Vector2d(R_c.col(0).dot(r_o), R_c.col(1).dot(r_o));
  d.height = n_o.dot(d.camera.p - p_.target_plane.point);
  const Eigen::Vector2d metric(R_d.col(0).dot(r_o), R_d.col(1).dot(r_o));  // Tᵀ(p_o − p_c)
  d.virtual_image = (lambda / d.height) * metric;

  d.R_e = R_d.transpose() * R_c;
  d.e_R = skew_part(d.R_e);
  d.phi = 0.5 * (3.0 - d.R_e.trace());

  d.s[0] = n.dot(d.force) - p_.desired_force;
  d.s.segment<2>(1) = (lambda / z_d) * metric - p_.desired_image;
  d.s.tail<3>() = d.e_R;

  // J_y = [nᵀ J_t,v; Tᵀ J_c,v; −R_cᵀ J_ω] and its derivative, with d/dt(−R_cᵀ J_ω) = ω̂ R_cᵀ J_ω − R_cᵀ J̇_ω.
  const auto J_omega = d.J_cam.bottomRows<3>();
  d.omega_body = R_c.transpose() * (J_omega * dq);
  d.J_y.row(0) = n.transpose() * d.J_tool.topRows<3>();
  d.J_y.middleRows<2>(1) = R_d.leftCols<2>().transpose() * d.J_cam.topRows<3>();
  d.J_y.bottomRows<3>() = -R_c.transpose() * J_omega;
  d.dJ_y.row(0) = n.transpose() * d.dJ_tool.topRows<3>();
  d.dJ_y.middleRows<2>(1) = R_d.leftCols<2>().transpose() * d.dJ_cam.topRows<3>();
  d.dJ_y.bottomRows<3>() = hat(d.omega_body) * R_c.transpose() * J_omega - R_c.transpose() * d.dJ_cam.bottomRows<3>();

  // K: out of contact the unilateral wall's force does not move (ṡ_F = 0).
  d.K.setZero();
  d.K(0, 0) = touching ? p_.stiffness : 0.0;
  d.K.block<2, 2>(1, 1) = (lambda / z_d) * Eigen::Matrix2d::Identity();
  d.K.bottomRightCorner<3, 3>() = orientation_rate_map(d.R_e);
}

}  // namespace visforce
