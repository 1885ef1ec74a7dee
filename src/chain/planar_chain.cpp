#include "visforce/chain/planar_chain.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"

namespace visforce {
namespace {

// Axes are unit vectors from rotation matrices: 1e-9 is far above their rounding (~1e-16) and far
// below any tilt a model means (1e-9 rad over a 1 m link is a nanometre out of the plane).
constexpr double kAxisTolerance = 1e-9;

std::string vector_text(const Eigen::Vector3d& v) {
  return "(" + format_shortest(v[0]) + ", " + format_shortest(v[1]) + ", " + format_shortest(v[2]) + ")";
}

void check_planar(const RobotModel& model) {
  const std::string& file = model.description().urdf.string();
  const int n = model.dof();
  if (n < 2) {
    throw std::invalid_argument(file + ": the chain has " + std::to_string(n) +
                                " joints: the paper's planar task needs at least 2");
  }
  RobotData data = model.make_data();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  for (const RobotFrame frame : {RobotFrame::tool, RobotFrame::camera}) {
    const char* name = frame == RobotFrame::tool ? "tool" : "camera";
    const auto& J = model.jacobian(frame, q, data);
    for (int j = 0; j < n; ++j) {
      // A revolute joint's column is (axis × r, axis), a prismatic joint's (axis, 0): planar when ω is
      // along Z_w and v lies in the plane.
      const Eigen::Vector3d v = J.col(j).head(3), w = J.col(j).tail(3);
      if (std::abs(w[0]) > kAxisTolerance || std::abs(w[1]) > kAxisTolerance || std::abs(v[2]) > kAxisTolerance) {
        throw std::invalid_argument(file + ": joint " + model.joint_names()[static_cast<std::size_t>(j)] +
                                    " moves the " + name + " out of the X_w-Y_w plane (twist v = " + vector_text(v) +
                                    ", w = " + vector_text(w) +
                                    "): the paper's planar task needs every joint axis along Z_w (revolute) or in "
                                    "the plane (prismatic); a three-dimensional arm needs a three-dimensional task");
      }
    }
  }
  const Eigen::Vector3d optical = model.frame_pose(RobotFrame::camera, q, data).R.col(2);
  if ((optical - Eigen::Vector3d(0, 0, -1)).norm() > kAxisTolerance) {
    throw std::invalid_argument(file + ": camera frame " + model.description().camera + "'s optical axis is " +
                                vector_text(optical) +
                                " at q = 0: the paper's camera looks along -Z_w at the target's plane (z along the "
                                "optical axis, as models/two_link.urdf's camera_optical)");
  }
}

}  // namespace

PlanarChain::PlanarChain(RobotModel model) : model_(std::move(model)), n_(model_.dof()) { check_planar(model_); }

PlanarChainData PlanarChain::make_data() const {
  PlanarChainData d(model_.make_data());
  d.J_tool.setZero(2, n_);
  d.J_cam.setZero(2, n_);
  d.J_y.setZero(2, n_);
  d.dJ_y.setZero(2, n_);
  d.M.setZero(n_, n_);
  d.g.setZero(n_);
  d.Cv.setZero(n_);
  d.llt.compute(Eigen::MatrixXd::Identity(n_, n_));  // sized for n, status set
  d.ddq.setZero(n_);
  return d;
}

void PlanarChain::kinematics(const Eigen::Ref<const Eigen::VectorXd>& q, PlanarChainData& d) const noexcept {
  const FramePose& tool = model_.frame_pose(RobotFrame::tool, q, d.robot);
  d.p_tool << tool.p[0], tool.p[1];
  d.J_tool = model_.jacobian(RobotFrame::tool, q, d.robot).topRows(2);
  const FramePose& cam = model_.frame_pose(RobotFrame::camera, q, d.robot);
  d.p_cam << cam.p[0], cam.p[1];
  // The optical x axis is the image's f_x direction; with the optical z along −Z_w it lies in the plane
  // at angle θ, and the optical y is −(−sin θ, cos θ): f = (λ/z)(x_cᵀ r, −y_cᵀ r) = (λ/z) Rᵀ(θ) r, (4).
  d.cos_theta = cam.R(0, 0);
  d.sin_theta = cam.R(1, 0);
  d.J_cam = model_.jacobian(RobotFrame::camera, q, d.robot).topRows(2);
  d.J_y.row(0) = d.J_tool.row(0);
  d.J_y.row(1) = d.J_cam.row(1);
}

void PlanarChain::controller_terms(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& dq, PlanarChainData& d) const noexcept {
  kinematics(q, d);
  d.dJ_y.row(0) = model_.jacobian_derivative(RobotFrame::tool, q, dq, d.robot).row(0);
  d.dJ_y.row(1) = model_.jacobian_derivative(RobotFrame::camera, q, dq, d.robot).row(1);
  d.M = model_.mass_matrix(q, d.robot);
  d.g = model_.gravity(q, d.robot);
}

const Eigen::VectorXd& PlanarChain::coriolis_times(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                   const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                   const Eigen::Ref<const Eigen::VectorXd>& v,
                                                   PlanarChainData& d) const noexcept {
  d.Cv = model_.coriolis_times(q, dq, v, d.robot);
  return d.Cv;
}

const Eigen::VectorXd& PlanarChain::forward_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                     const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                     const Eigen::Ref<const Eigen::VectorXd>& tau_total,
                                                     PlanarChainData& d) const noexcept {
  d.M = model_.mass_matrix(q, d.robot);
  d.g = model_.gravity(q, d.robot);
  d.Cv = model_.bias(q, dq, d.robot);
  d.llt.compute(d.M);
  d.ddq = tau_total - d.Cv - d.g;
  d.llt.solveInPlace(d.ddq);
  return d.ddq;
}

}  // namespace visforce
