#pragma once
// A serial arm of any number of joints, loaded from URDF and computed on KDL: M(q), C(q, q̇)v, g(q) of
// (1) and the named frames' poses, Jacobians and J̇q̇ (docs/robot-model.md). Built with
// VISFORCE_WITH_URDF (VISFORCE_HAS_URDF); KDL and urdfdom stay inside the library.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "visforce/core/robot_description.hpp"

namespace visforce {

/// A joint's limits from the URDF: position [rad or m] (±inf for a continuous joint), velocity
/// [rad/s or m/s] and effort [N m or N] (+inf when the URDF gives none).
struct JointLimits {
  double lower = 0;
  double upper = 0;
  double velocity = 0;
  double effort = 0;
};

/// The named frames of a RobotModel.
enum class RobotFrame {
  tool,    ///< where the contact force acts
  camera,  ///< the camera's optical frame: z along the optical axis, x and y the image axes (x right, y down)
};

/// A frame's pose in the base frame: p_b = R p_f + p.
struct FramePose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< the frame's axes in the base frame
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< its origin in the base frame [m]
};

class RobotModel;

/// The workspace of one RobotModel: KDL's solvers and every buffer, sized once by
/// RobotModel::make_data(). Its fields hold the last results of the model's functions; a RobotData
/// serves one thread. Dimensions for n joints.
class RobotData {
 public:
  RobotData(RobotData&&) noexcept;
  RobotData& operator=(RobotData&&) noexcept;
  ~RobotData();

  Eigen::MatrixXd M;   ///< inertia matrix M(q) of (1), n × n [kg m^2 (revolute)]
  Eigen::MatrixXd C;   ///< Christoffel matrix C(q, q̇) of (1), n × n [kg m^2/s]
  Eigen::VectorXd Cv;  ///< C(q, q̇) v, n [N m]
  Eigen::VectorXd h;   ///< the bias h(x) = C(q, x) x, n [N m]
  Eigen::VectorXd g;   ///< gravity vector g(q) of (1), n [N m]
  FramePose pose;      ///< the last frame's pose
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;  ///< geometric Jacobian, 6 × n: rows v (3) [m/s], ω (3) [rad/s]
  Eigen::Matrix<double, 6, 1> dJdq;            ///< J̇(q, q̇) q̇: rows v̇ (3) [m/s^2], ω̇ (3) [rad/s^2]
  Eigen::Matrix<double, 6, Eigen::Dynamic> dJ; ///< J̇(q, q̇), 6 × n: rows as J's, per second

 private:
  friend class RobotModel;
  struct Solvers;
  explicit RobotData(std::unique_ptr<Solvers> solvers, int n);
  std::unique_ptr<Solvers> solvers_;
};

/// A serial arm: immutable once loaded; every compute function is const, writes into a RobotData
/// made by make_data() and returns a reference to its result there. Nothing in them allocates or
/// throws; q, q̇ and v must have n entries (checked by assert in debug builds only).
///
/// Frames: everything is in the base frame (the `base` link's), in SI units. A Jacobian J (6 × n)
/// maps q̇ to the frame's twist at its origin, (v, ω) = J q̇, v the origin's velocity and ω the
/// frame's angular velocity, both in base coordinates (KDL's hybrid representation); columns of
/// joints after the frame's link are zero.
class RobotModel {
 public:
  /// Loads the chain base → tip of the URDF. Throws std::invalid_argument naming the file and the
  /// link or joint when: the file is missing or does not parse; a link is not in the file; base is
  /// not an ancestor of tip; a joint of the chain is floating, planar or mimics another; the tool or
  /// camera link is not a link of the chain or fixed (through fixed joints) to one; gravity is not
  /// finite. Links fixed to the chain's links count in their inertia; links moved by joints off
  /// the chain do not.
  static RobotModel from_urdf(const RobotDescription& description);

  RobotModel(const RobotModel&);
  RobotModel& operator=(const RobotModel&);
  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  ~RobotModel();

  /// The number of joints n (movable joints of the chain).
  int dof() const;
  const RobotDescription& description() const;
  /// The movable joints' names and limits, in chain order (q's order).
  const std::vector<std::string>& joint_names() const;
  const std::vector<JointLimits>& limits() const;

  /// The origins of the chain's links in the base frame at q: the base's, each segment's link's (a
  /// URDF link's frame is its joint's) and the tool frame's, a point equal to the one before it left
  /// out: the polyline a drawing of the arm follows. Allocates: for figures, not the hot path.
  std::vector<Eigen::Vector3d> link_origins(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// A workspace for this model (allocates; make it once, outside the hot path).
  RobotData make_data() const;

  /// M(q) of (1) (Property 1: symmetric positive definite), into data.M.
  const Eigen::MatrixXd& mass_matrix(const Eigen::Ref<const Eigen::VectorXd>& q, RobotData& data) const;
  /// The bias h(x) = C(q, x) x: the recursive Newton–Euler torques at velocity x, no acceleration and
  /// no gravity. Into data.h.
  const Eigen::VectorXd& bias(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& x,
                              RobotData& data) const;
  /// C(q, q̇) v for the Christoffel matrix of (1), into data.Cv, from two biases:
  ///   C(q, q̇) v = ¼ [h(q̇ + v) − h(q̇ − v)].
  /// Why: h(x) = B(x, x) with B(x, y)_i = Σ_jk c_ijk x_j y_k, whose Christoffel symbols
  /// c_ijk = ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) are symmetric in j and k; so B is a symmetric
  /// bilinear form, B(a + b, a + b) − B(a − b, a − b) = 4 B(a, b), and B(q̇, v) = C(q, q̇) v with
  /// C_ij = Σ_k c_ijk q̇_k, the C of Property 2 (Ṁ − 2C skew-symmetric).
  const Eigen::VectorXd& coriolis_times(const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                                        const Eigen::Ref<const Eigen::VectorXd>& v, RobotData& data) const;
  /// The matrix C(q, q̇) itself, column i = C(q, q̇) e_i (2n biases), into data.C.
  const Eigen::MatrixXd& coriolis(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                                  RobotData& data) const;
  /// g(q) of (1) for the description's gravity, into data.g.
  const Eigen::VectorXd& gravity(const Eigen::Ref<const Eigen::VectorXd>& q, RobotData& data) const;

  /// The frame's pose in the base frame, into data.pose.
  const FramePose& frame_pose(RobotFrame frame, const Eigen::Ref<const Eigen::VectorXd>& q, RobotData& data) const;
  /// Its geometric Jacobian (6 × n, base frame, at the frame's origin), into data.J.
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian(RobotFrame frame, const Eigen::Ref<const Eigen::VectorXd>& q,
                                                           RobotData& data) const;
  /// J̇(q, q̇) q̇ of that Jacobian (the frame origin's acceleration and the frame's angular
  /// acceleration at q̈ = 0), into data.dJdq.
  const Eigen::Matrix<double, 6, 1>& jacobian_derivative_times_velocity(RobotFrame frame,
                                                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                                                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                                        RobotData& data) const;
  /// J̇(q, q̇) itself (6 × n, the time derivative of jacobian() along q̇), into data.dJ: the law's
  /// u̇_d needs J̇ᵀ applied to a task vector, not only J̇q̇.
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian_derivative(RobotFrame frame,
                                                                      const Eigen::Ref<const Eigen::VectorXd>& q,
                                                                      const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                                      RobotData& data) const;

 private:
  struct Impl;
  explicit RobotModel(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

}  // namespace visforce
