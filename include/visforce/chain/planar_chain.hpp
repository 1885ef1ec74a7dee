#pragma once
// A planar serial arm of any number of joints n >= 2, loaded from URDF (robot/robot_model.hpp), seen
// through the paper's planar task: the tool's X_w (the wall's normal, the force of (8)), the camera's
// position and image rotation in the X_w-Y_w plane (the image (4), the virtual image (7)) and the task
// Jacobian J_y that replaces J_p in (16)-(26) (docs/planar-chain.md).
#include <utility>

#include <Eigen/Core>
#include <Eigen/Cholesky>

#include "visforce/core/types.hpp"
#include "visforce/robot/robot_model.hpp"

namespace visforce {

/// Everything the planar task needs of the arm at one state, and the arm's own workspace. Made by
/// PlanarChain::make_data(); filling it never allocates.
struct PlanarChainData {
  // The factor is computed once here: an LLT never computed holds an indeterminate status, which
  // moving the data would read.
  explicit PlanarChainData(RobotData data) : robot(std::move(data)), llt(Eigen::MatrixXd::Identity(1, 1)) {}

  RobotData robot;
  Vec2 p_tool;      ///< the tool's origin in the X_w-Y_w plane [m]
  Vec2 p_cam;       ///< the camera's origin in the plane [m]
  double cos_theta = 1, sin_theta = 0;  ///< the image's rotation R(θ) of (7): its x axis in Σ_w
  Eigen::Matrix<double, 2, Eigen::Dynamic> J_tool;  ///< rows x, y of the tool's Jacobian [m/rad]
  Eigen::Matrix<double, 2, Eigen::Dynamic> J_cam;   ///< rows x, y of the camera's Jacobian [m/rad]
  /// J_y = [e_xᵀ J_tool; e_yᵀ J_cam]: ṡ = −K_xy J_y q̇ + K_o ṗ_wo generalises (18) (J_y = J_p when the
  /// tool is the camera, as on the paper's arm).
  Eigen::Matrix<double, 2, Eigen::Dynamic> J_y;
  Eigen::Matrix<double, 2, Eigen::Dynamic> dJ_y;  ///< J̇_y(q, q̇) [m/(rad s)]
  Eigen::MatrixXd M;   ///< M(q) of (1)
  Eigen::VectorXd g;   ///< g(q) of (1)
  Eigen::VectorXd Cv;  ///< the last C(q, q̇) v (coriolis_times) or bias C(q, q̇) q̇ (bias)
  Eigen::LLT<Eigen::MatrixXd> llt;  ///< M's Cholesky factor, for the forward dynamics
  Eigen::VectorXd ddq;              ///< the last forward dynamics' q̈
};

/// A serial arm that moves in the X_w-Y_w plane: every revolute joint turns about Z_w, every
/// prismatic joint slides in the plane, and the camera looks along −Z_w (as models/two_link.urdf's
/// camera_optical). Immutable; every compute function writes into a PlanarChainData and is
/// allocation-free and noexcept.
class PlanarChain {
 public:
  /// Throws std::invalid_argument naming the joint or frame when the arm is not planar in this
  /// sense, or has fewer than two joints. Checked at q = 0, which suffices: rotations about Z_w keep
  /// Z_w-axes along Z_w and in-plane axes in the plane, at every q.
  explicit PlanarChain(RobotModel model);

  const RobotModel& model() const { return model_; }
  int dof() const { return n_; }
  PlanarChainData make_data() const;

  /// Poses and Jacobians of the tool and the camera: p_tool, p_cam, R(θ), J_tool, J_cam, J_y.
  void kinematics(const Eigen::Ref<const Eigen::VectorXd>& q, PlanarChainData& data) const noexcept;
  /// kinematics(), and J̇_y, M and g: what the controller (19), (26) needs at (q, q̇).
  void controller_terms(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                        PlanarChainData& data) const noexcept;
  /// C(q, q̇) v into data.Cv (robot/robot_model.hpp: two recursive Newton–Euler passes).
  const Eigen::VectorXd& coriolis_times(const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                                        const Eigen::Ref<const Eigen::VectorXd>& v, PlanarChainData& data) const noexcept;
  /// Forward dynamics of (3) for n joints: q̈ = M⁻¹(τ_total − C q̇ − g), τ_total every generalised
  /// force on the joints. Computes M, the bias and g itself; into data.ddq (and data.M, data.g).
  const Eigen::VectorXd& forward_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                          const Eigen::Ref<const Eigen::VectorXd>& dq,
                                          const Eigen::Ref<const Eigen::VectorXd>& tau_total,
                                          PlanarChainData& data) const noexcept;

 private:
  RobotModel model_;
  int n_;
};

}  // namespace visforce
