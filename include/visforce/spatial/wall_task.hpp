#pragma once
// The three-dimensional visual force task of docs/three-d.md on a serial arm from URDF: a wall of any
// orientation pressed along its normal, a target on a plane (the wall's, or the planar special case's
// own) centred in the virtual image of a camera aligned with that plane, and the camera's orientation
// held at R_d. Its error s = [s_F; s_c; e_R] ∈ R⁶, the task Jacobian J_y (6 × n), J̇_y, K(q) and B_o of
// ṡ = −K(q) J_y q̇ + B_o v_o.
#include <utility>

#include <Eigen/Core>

#include "visforce/core/wall.hpp"
#include "visforce/robot/robot_model.hpp"

namespace visforce {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using TaskJacobian6 = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// A plane: its unit normal and one of its points, in Σ_w.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< [m]
};

struct WallTaskParameters {
  /// The wall's surface at rest; its normal points out of the wall, into the arm's free space.
  Plane wall;
  double stiffness = 200.0;  ///< k_e along the normal [N/m]
  ContactModel contact = ContactModel::bilateral;
  /// The plane the target moves in (docs/three-d.md: the wall's own in the three-dimensional task).
  Plane target_plane;
  /// R_d = [x_d y_d z_d], the camera's desired orientation in Σ_w: z_d = −target_plane.normal, x_d and
  /// y_d the virtual image's axes and the target's two directions of motion.
  Eigen::Matrix3d R_d = Eigen::Matrix3d::Identity();
  double focal_length = 1000.0;     ///< λ [px]
  double reference_depth = 0.5;     ///< z_d: s_c is in pixels at this height above the target plane [m]
  double desired_force = 10.0;      ///< F_d, the desired normal force [N]
  Eigen::Vector2d desired_image = Eigen::Vector2d::Zero();  ///< c_d [px]
};

/// Everything the task holds at one state, and the arm's workspace. Made by WallTask::make_data();
/// filling it never allocates.
struct WallTaskData {
  explicit WallTaskData(RobotData data) : robot(std::move(data)) {}

  RobotData robot;
  FramePose tool, camera;             ///< (R, p) of the tool frame and the camera's optical frame
  TaskJacobian6 J_tool, J_cam;        ///< their geometric Jacobians (v; ω), 6 × n
  TaskJacobian6 dJ_tool, dJ_cam;      ///< J̇(q, q̇), 6 × n
  Eigen::Vector3d omega_body = Eigen::Vector3d::Zero();  ///< ω_c^b = R_cᵀ J_ω q̇ [rad/s]
  double penetration = 0;             ///< δ = nᵀ(p_w − p_t) [m]
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< F = k_e δ n (unilateral: 0 for δ < 0) [N]
  double height = 0;                  ///< h = n_oᵀ(p_c − p_o): the camera above the target plane [m]
  Eigen::Vector2d image = Eigen::Vector2d::Zero();          ///< f, the real image [px]
  double image_depth = 0;             ///< Z = z_cᵀ(p_o − p_c) [m]
  Eigen::Vector2d virtual_image = Eigen::Vector2d::Zero();  ///< c = (λ/h) Tᵀ(p_o − p_c) [px]
  Eigen::Matrix3d R_e = Eigen::Matrix3d::Identity();        ///< R_dᵀ R_c
  Eigen::Vector3d e_R = Eigen::Vector3d::Zero();            ///< sk(R_e)^∨
  double phi = 0;                     ///< φ(R_e) = ½ tr(I − R_e)
  Vector6d s = Vector6d::Zero();      ///< [s_F; s_c; e_R]: [N; px; px; 1; 1; 1]
  TaskJacobian6 J_y, dJ_y;            ///< 6 × n and its time derivative
  Eigen::Matrix<double, 6, 6> K = Eigen::Matrix<double, 6, 6>::Zero();  ///< blockdiag(k_e, λ/z_d I₂, E(R_e))
};

/// The task of docs/three-d.md on one arm. Immutable; evaluate() is allocation-free and noexcept.
class WallTask {
 public:
  /// Throws std::invalid_argument naming the parameter when a normal is not a unit vector (to 1e-9),
  /// R_d is not a rotation (RᵀR = I and det R = 1 to 1e-9), z_d ≠ −target_plane.normal (to 1e-9), or
  /// k_e, λ, z_d are not finite and positive, F_d or c_d not finite.
  WallTask(RobotModel model, const WallTaskParameters& parameters);

  const RobotModel& model() const { return model_; }
  const WallTaskParameters& parameters() const { return p_; }
  int dof() const { return n_; }
  WallTaskData make_data() const;

  /// Every field of `data` at (q, q̇) with the target at p_o (a point of the target plane).
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                const Eigen::Vector3d& p_o, WallTaskData& data) const noexcept;

  /// s_c of a camera frame: its image f [px] turned into the virtual image by the rotation homography
  /// with the camera's pose at capture, c = rotate_image(f, R_c, R_d, λ), and scaled by the height
  /// h = n_oᵀ(p_c − p_w,o) at capture: (h/z_d) c − c_d. Equals s_c of evaluate() for the exact image.
  Eigen::Vector2d frame_image_error(const Eigen::Vector2d& f, const FramePose& camera) const noexcept;

  /// The target the frame f [px] shows, in the target plane's coordinates Tᵀ(p_o − point): the ray
  /// through f from the camera's pose at capture meets the known plane there,
  /// Tᵀ(p_c − point) + (h/λ) c with c the virtual image of f and h the camera's height. The target
  /// observer's measurement (docs/three-d.md, "The target observer").
  Eigen::Vector2d frame_target(const Eigen::Vector2d& f, const FramePose& camera) const noexcept;
  /// s_c of a target at plane coordinates u seen from `camera`: (λ/z_d)(u − Tᵀ(p_c − point)) − c_d, the
  /// image error evaluate() gives for that target (the predicted image of the estimated loop).
  Eigen::Vector2d target_image_error(const Eigen::Vector2d& u, const FramePose& camera) const noexcept;

  /// B_o (6 × 2): ṡ's response to the target's velocity v_o in the plane's directions (x_d, y_d).
  Eigen::Matrix<double, 6, 2> target_input() const;

  /// The virtual image of the real image f by the rotation homography K R_dᵀ R_c K⁻¹ (K = diag(λ, λ, 1)):
  /// the image of a camera at the same centre with orientation R_d. Needs no depth.
  static Eigen::Vector2d rotate_image(const Eigen::Vector2d& f, const Eigen::Matrix3d& R_c, const Eigen::Matrix3d& R_d,
                                      double focal_length) noexcept;
  /// sk(R)^∨ = ½ (R − Rᵀ)^∨.
  static Eigen::Vector3d skew_part(const Eigen::Matrix3d& R) noexcept;
  /// E(R_e) = ½ (tr(R_e) I − R_eᵀ): ė_R = E(R_e) ω_c^b.
  static Eigen::Matrix3d orientation_rate_map(const Eigen::Matrix3d& R_e) noexcept;

 private:
  RobotModel model_;
  WallTaskParameters p_;
  int n_;
};

}  // namespace visforce
