// RobotModel against the closed-form TwoLinkArm, against finite differences of itself, and against
// the physical identities (Properties 1 and 2 of the paper), on the repository's arms and the WAM.
#include "visforce/robot/robot_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "finite_difference.hpp"
#include "robot/robot_fixtures.hpp"
#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"

namespace visforce {
namespace {

using test::kGravity;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;

constexpr int kStates = 1000;

// A seeded state: angles over a full turn (or the joint's range), rates and v up to 2 rad/s.
struct State {
  Eigen::VectorXd q, dq, v;
};

State random_state(const RobotModel& model, std::mt19937_64& rng) {
  const int n = model.dof();
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  State s{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    const JointLimits& l = model.limits()[i];
    const double lo = std::isfinite(l.lower) ? l.lower : -std::numbers::pi;
    const double hi = std::isfinite(l.upper) ? l.upper : std::numbers::pi;
    s.q[i] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * unit(rng);
    s.dq[i] = 2.0 * unit(rng);
    s.v[i] = 2.0 * unit(rng);
  }
  return s;
}

double max_abs(const Eigen::MatrixXd& m) { return m.size() ? m.cwiseAbs().maxCoeff() : 0.0; }

// ---------------------------------------------------------------------------------------------
// models/two_link.urdf against TwoLinkArm.

// Every quantity is O(1) (M ≈ 0.4 kg m^2, h ≈ 0.05 |q̇|^2 ≤ 0.7 N m, g ≈ 4.4 N m, J ≈ 0.6 m,
// J̇q̇ ≈ 0.6 |q̇|^2 ≤ 10 m/s^2) and both sides are a few dozen floating-point operations from the same
// inputs, so they agree to a few ulps of that scale, ~1e-15; 1e-12 is the bound and leaves a
// factor of ~100-1000 for the longer recursive sums of KDL and C v's difference of two biases (whose
// rounding is that of h, ~1e-16, divided by nothing).
constexpr double kAgreement = 1e-12;

TEST(RobotModelTwoLink, AgreesWithTheClosedFormAtSeededStates) {
  ArmParameters p;
  p.gravity = kGravity;
  const TwoLinkArm arm(p);
  const RobotModel model = test::two_link_urdf();
  ASSERT_EQ(model.dof(), 2);
  RobotData data = model.make_data();
  std::mt19937_64 rng(26);
  double dM = 0, dCv = 0, dg = 0, dJ = 0, dJdq = 0, dJdot = 0;
  for (int k = 0; k < kStates; ++k) {
    const State s = random_state(model, rng);
    const Vec2 q = s.q, dq = s.dq, v = s.v;
    dM = std::max(dM, max_abs(model.mass_matrix(s.q, data) - arm.mass_matrix(q)));
    dCv = std::max(dCv, max_abs(model.coriolis_times(s.q, s.dq, s.v, data) - arm.coriolis(q, dq) * v));
    dg = std::max(dg, max_abs(model.gravity(s.q, data) - arm.gravity(q)));
    const Matrix6X& J = model.jacobian(RobotFrame::tool, s.q, data);
    dJ = std::max(dJ, max_abs(J.topRows(2) - arm.jacobian(q)));
    // The planar arm's other rows: no motion along Z_w, rotation about Z_w alone at θ̇ = q̇1 + q̇2.
    EXPECT_LT(max_abs(J.row(2)), kAgreement);
    EXPECT_LT(max_abs(J.middleRows(3, 2)), kAgreement);
    EXPECT_LT(std::abs(J(5, 0) - 1.0) + std::abs(J(5, 1) - 1.0), kAgreement);
    const auto& a = model.jacobian_derivative_times_velocity(RobotFrame::tool, s.q, s.dq, data);
    dJdq = std::max(dJdq, max_abs(a.head(2) - arm.jacobian_derivative(q, dq) * dq));
    dJdot = std::max(dJdot, max_abs(model.jacobian_derivative(RobotFrame::tool, s.q, s.dq, data).topRows(2) -
                                    arm.jacobian_derivative(q, dq)));
  }
  // The figures docs/robot-model.md quotes.
  std::printf("two_link.urdf vs TwoLinkArm over %d states: max|dM| %.3g, max|dCv| %.3g, max|dg| %.3g, "
              "max|dJ_p| %.3g, max|dJdot_p qdot| %.3g, max|dJdot_p| %.3g\n",
              kStates, dM, dCv, dg, dJ, dJdq, dJdot);
  EXPECT_LT(dM, kAgreement);
  EXPECT_LT(dCv, kAgreement);
  EXPECT_LT(dg, kAgreement);
  EXPECT_LT(dJ, kAgreement);
  EXPECT_LT(dJdq, kAgreement);
  EXPECT_LT(dJdot, kAgreement);
}

// The drawing's polyline: base, elbow and end-effector of the closed form; on the three-link arm, base,
// its two inner joints and the tool, each link's length from the one before.
TEST(RobotModelLinks, LinkOriginsAreTheJointsAndTheTool) {
  const TwoLinkArm arm{ArmParameters{}};
  const Vec2 q(0.4, 1.3);
  const auto two = test::two_link_urdf().link_origins(q);
  ASSERT_EQ(two.size(), 3u);
  EXPECT_EQ(two[0], Eigen::Vector3d::Zero());
  EXPECT_LT((two[1].head(2) - 0.3 * Vec2(std::cos(q[0]), std::sin(q[0]))).norm(), 1e-15);
  EXPECT_LT((two[2].head(2) - arm.end_effector(q)).norm(), 1e-15);
  const RobotModel three = test::three_link_urdf();
  const auto p = three.link_origins(Eigen::Vector3d(0.2, 1.0, -1.1));
  ASSERT_EQ(p.size(), 4u);
  const double lengths[] = {0.3, 0.25, 0.15};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR((p[i + 1] - p[i]).norm(), lengths[i], 1e-15) << "link " << i + 1;
  RobotData d = three.make_data();
  EXPECT_LT((p[3] - three.frame_pose(RobotFrame::tool, Eigen::Vector3d(0.2, 1.0, -1.1), d).p).norm(), 1e-15);
}

TEST(RobotModelTwoLink, ToolAndCameraFramesAreThePapers) {
  const TwoLinkArm arm{ArmParameters{}};
  const Camera camera{CameraParameters{}};
  const double depth = CameraParameters{}.depth, lambda = CameraParameters{}.focal_length;
  const RobotModel model = test::two_link_urdf();
  RobotData data = model.make_data();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> target(-0.5, 0.5);
  for (int k = 0; k < kStates; ++k) {
    const State s = random_state(model, rng);
    const Vec2 q = s.q;
    const double theta = q[0] + q[1];
    // The tool: at p_wc in the plane, its x along link 2 (R(θ) about Z_w).
    const FramePose tool = model.frame_pose(RobotFrame::tool, s.q, data);
    EXPECT_LT(max_abs(tool.p.head(2) - arm.end_effector(q)), kAgreement);
    EXPECT_LT(std::abs(tool.p.z()), kAgreement);
    const Eigen::Matrix3d R_theta = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_LT(max_abs(tool.R - R_theta), kAgreement);
    // The camera: a target point z_wo below the camera (src/mujoco/mjcf.cpp) projects through the
    // optical frame's pinhole, u = λ x_c / z_c right and v = λ y_c / z_c down, onto the paper's
    // f = (u, −v) of (4).
    const FramePose cam = model.frame_pose(RobotFrame::camera, s.q, data);
    const Vec2 p_wo(target(rng), target(rng));
    const Eigen::Vector3d P_c = cam.R.transpose() * (Eigen::Vector3d(p_wo[0], p_wo[1], -depth) - cam.p);
    EXPECT_NEAR(P_c.z(), depth, kAgreement) << "the target plane lies z_wo ahead along the optical axis";
    const Vec2 f_optical(lambda * P_c.x() / P_c.z(), -lambda * P_c.y() / P_c.z());
    // f is in pixels, ~1e3 per metre: the same relative bound.
    EXPECT_LT(max_abs(f_optical - camera.image(theta, arm.end_effector(q), p_wo)), 1e3 * kAgreement);
  }
}

// ---------------------------------------------------------------------------------------------
// Properties of any arm: the three-link planar arm and the WAM.

// Property 1: M symmetric positive definite. Property 2: Ṁ − 2C skew-symmetric for the C that
// coriolis() returns, with Ṁ = d/dt M(q + t q̇) by central differences (step 1e-6): the difference's
// error is ~h²|M'''||q̇|³ + eps|M|/h ≈ 1e-12 + 2e-10 |M| (tests/finite_difference.hpp), so
// |N + Nᵀ| ≤ 1e-7 (1 + max|M|) holds with three orders of margin, while a wrong C (KDL's bias split
// any other way, or C v for a v other than the column's) misses it by O(|Ṁ|) ~ 0.1-1.
void check_properties(const RobotModel& model, std::uint64_t seed, int states) {
  RobotData data = model.make_data();
  std::mt19937_64 rng(seed);
  for (int k = 0; k < states; ++k) {
    const State s = random_state(model, rng);
    const Eigen::MatrixXd M = model.mass_matrix(s.q, data);
    const double scale = 1.0 + max_abs(M);
    EXPECT_LT(max_abs(M - M.transpose()), 1e-12 * scale);
    const double lowest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff();
    EXPECT_GT(lowest, 0.0) << "M not positive definite at state " << k;
    const Eigen::MatrixXd dM = fd::derivative(
        [&](double t) { return Eigen::MatrixXd(model.mass_matrix(s.q + t * s.dq, data)); }, 0.0);
    const Eigen::MatrixXd N = dM - 2.0 * model.coriolis(s.q, s.dq, data);
    EXPECT_LT(max_abs(N + N.transpose()), 1e-7 * scale) << "Ṁ − 2C not skew at state " << k;
    // C v: linear in v, equal to the matrix's product (both to the rounding of O(1) sums).
    const Eigen::MatrixXd C = model.coriolis(s.q, s.dq, data);
    const Eigen::VectorXd Cv = model.coriolis_times(s.q, s.dq, s.v, data);
    EXPECT_LT(max_abs(Cv - C * s.v), 1e-12 * scale);
    const Eigen::VectorXd w = s.dq.reverse();
    const Eigen::VectorXd Cw = model.coriolis_times(s.q, s.dq, w, data);
    const Eigen::VectorXd Cvw = model.coriolis_times(s.q, s.dq, Eigen::VectorXd(2.0 * s.v - 3.0 * w), data);
    EXPECT_LT(max_abs(Cvw - (2.0 * Cv - 3.0 * Cw)), 1e-11 * scale);
    // C(q, q̇) q̇ is the bias.
    EXPECT_LT(max_abs(model.coriolis_times(s.q, s.dq, s.dq, data) - model.bias(s.q, s.dq, data)), 1e-12 * scale);
  }
}

TEST(RobotModelProperties, ThreeLinkArm) { check_properties(test::three_link_urdf(), 3, kStates); }

TEST(RobotModelProperties, BarrettWam) {
  VISFORCE_REQUIRE_WAM();
  check_properties(test::wam_urdf(), 7, kStates);
}

// g(q) is the gradient of the potential energy: for a planar arm under −Y_w, Σ m_i g y_i(q). On the
// three-link arm, from the URDF's own numbers (masses, centres at mid-length).
TEST(RobotModelProperties, GravityIsThePotentialsGradientOnTheThreeLinkArm) {
  const RobotModel model = test::three_link_urdf();
  RobotData data = model.make_data();
  const double m[3] = {1.0, 0.8, 0.5}, l[3] = {0.3, 0.25, 0.15};
  auto potential = [&](const Eigen::VectorXd& q) {
    double P = 0, y = 0, angle = 0;
    for (int i = 0; i < 3; ++i) {
      angle += q[i];
      P += m[i] * kGravity * (y + 0.5 * l[i] * std::sin(angle));
      y += l[i] * std::sin(angle);
    }
    return P;
  };
  std::mt19937_64 rng(9);
  for (int k = 0; k < 100; ++k) {
    const State s = random_state(model, rng);
    const Eigen::VectorXd g = model.gravity(s.q, data);
    for (int j = 0; j < 3; ++j) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(3, j);
      const double dP = fd::derivative([&](double t) { return potential(s.q + t * e); }, 0.0);
      // P ≈ 10 J: the central difference is good to ~2e-10 × 10 (tests/finite_difference.hpp).
      EXPECT_NEAR(g[j], dP, 1e-7);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The frames: J by differences of the pose, J̇q̇ by differences of J along q̇.

Eigen::Vector3d unskew(const Eigen::Matrix3d& S) { return {S(2, 1), S(0, 2), S(1, 0)}; }

// Pose and J are O(1) (lengths under 1.5 m): the central differences' error is ~2e-10 (step 1e-6), so
// 1e-7 leaves a wide margin; a column in the wrong frame or at the wrong point is off by O(0.1).
void check_frame_derivatives(const RobotModel& model, RobotFrame frame, std::uint64_t seed) {
  RobotData data = model.make_data();
  const int n = model.dof();
  std::mt19937_64 rng(seed);
  for (int k = 0; k < 200; ++k) {
    const State s = random_state(model, rng);
    const Matrix6X J = model.jacobian(frame, s.q, data);
    const Eigen::Matrix3d R = model.frame_pose(frame, s.q, data).R;
    for (int j = 0; j < n; ++j) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, j);
      const Eigen::Vector3d dp =
          fd::derivative([&](double t) { return Eigen::Vector3d(model.frame_pose(frame, s.q + t * e, data).p); }, 0.0);
      const Eigen::Matrix3d dR =
          fd::derivative([&](double t) { return Eigen::Matrix3d(model.frame_pose(frame, s.q + t * e, data).R); }, 0.0);
      // Ṙ = [ω]× R, so ω = unskew(Ṙ Rᵀ).
      EXPECT_LT((J.col(j).head(3) - dp).cwiseAbs().maxCoeff(), 1e-7) << "column " << j;
      EXPECT_LT((J.col(j).tail(3) - unskew(dR * R.transpose())).cwiseAbs().maxCoeff(), 1e-7) << "column " << j;
    }
    // J̇q̇ = d/dt J(q + t q̇) q̇; J̇q̇ ≈ |J''||q̇|² ≲ 10, its difference good to ~1e-9.
    const Eigen::Matrix<double, 6, 1> dJdq =
        model.jacobian_derivative_times_velocity(frame, s.q, s.dq, data);
    const Eigen::Matrix<double, 6, 1> fd_dJdq = fd::derivative(
        [&](double t) { return Eigen::Matrix<double, 6, 1>(model.jacobian(frame, s.q + t * s.dq, data) * s.dq); }, 0.0);
    EXPECT_LT((dJdq - fd_dJdq).cwiseAbs().maxCoeff(), 1e-7);
    // J̇ = d/dt J(q + t q̇), the same scale as J̇q̇; and J̇ q̇ must be the solver's J̇q̇ to rounding.
    const Matrix6X dJ = model.jacobian_derivative(frame, s.q, s.dq, data);
    const Matrix6X fd_dJ = fd::derivative([&](double t) { return Matrix6X(model.jacobian(frame, s.q + t * s.dq, data)); }, 0.0);
    EXPECT_LT((dJ - fd_dJ).cwiseAbs().maxCoeff(), 1e-7);
    EXPECT_LT((dJ * s.dq - dJdq).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(RobotModelFrames, ThreeLinkToolAndCamera) {
  const RobotModel model = test::three_link_urdf();
  check_frame_derivatives(model, RobotFrame::tool, 11);
  check_frame_derivatives(model, RobotFrame::camera, 12);
}

TEST(RobotModelFrames, WamTipAndAMidChainLink) {
  VISFORCE_REQUIRE_WAM();
  const RobotModel model = test::wam_urdf();
  check_frame_derivatives(model, RobotFrame::tool, 13);
  check_frame_derivatives(model, RobotFrame::camera, 14);
  // The camera is on /wam5: the joints after it (j6, j7) do not move it.
  RobotData data = model.make_data();
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3);
  EXPECT_EQ(max_abs(model.jacobian(RobotFrame::camera, q, data).rightCols(2)), 0.0);
  EXPECT_GT(max_abs(model.jacobian(RobotFrame::camera, q, data).leftCols(5)), 0.01);
}

// ---------------------------------------------------------------------------------------------
// The hot path.

TEST(RobotModelAllocation, ComputeAllocatesNothing) {
  const RobotModel model = test::three_link_urdf();
  RobotData data = model.make_data();
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(3, 0.4), dq = Eigen::VectorXd::Constant(3, -0.7);
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(3, 1.1);
  double sink = 0;
  AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    sink += model.mass_matrix(q, data)(0, 0);
    sink += model.coriolis_times(q, dq, v, data)[0];
    sink += model.coriolis(q, dq, data)(0, 1);
    sink += model.bias(q, dq, data)[1];
    sink += model.gravity(q, data)[2];
    for (RobotFrame f : {RobotFrame::tool, RobotFrame::camera}) {
      sink += model.frame_pose(f, q, data).p[0];
      sink += model.jacobian(f, q, data)(0, 0);
      sink += model.jacobian_derivative_times_velocity(f, q, dq, data)[1];
      sink += model.jacobian_derivative(f, q, dq, data)(1, 0);
    }
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

// Two workspaces of one model give the same results: the data hold every piece of state.
TEST(RobotModelAllocation, WorkspacesAreIndependent) {
  const RobotModel model = test::three_link_urdf();
  RobotData a = model.make_data(), b = model.make_data();
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(3, 0.4), q2 = Eigen::VectorXd::Constant(3, -1.0);
  const Eigen::MatrixXd Ma = model.mass_matrix(q, a);
  model.mass_matrix(q2, b);
  EXPECT_EQ(max_abs(model.mass_matrix(q, b) - Ma), 0.0);
}

}  // namespace
}  // namespace visforce

namespace visforce {
namespace {

// arm.tool_offset and camera_offset: the offset frame is the link's frame composed with the fixed
// transform, its Jacobian the link's with the lever arm, v = v_link + ω × (R_link p_offset), and
// J̇q̇ the time derivative of J q̇ along a step (central difference).
TEST(RobotModelOffsets, AnOffsetFrameIsItsLinksComposedWithTheTransform) {
  VISFORCE_REQUIRE_WAM();
  RobotDescription d = test::wam_urdf().description();
  d.camera = d.tip;
  RobotDescription shifted = d;
  shifted.camera_offset.translation() = Eigen::Vector3d(0.06, -0.01, 0.04);
  shifted.camera_offset.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const RobotModel plain = RobotModel::from_urdf(d), offset = RobotModel::from_urdf(shifted);
  RobotData a = plain.make_data(), b = offset.make_data();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd q(7), dq(7);
    for (int i = 0; i < 7; ++i) q[i] = u(rng), dq[i] = u(rng);
    const FramePose link = plain.frame_pose(RobotFrame::camera, q, a);
    const FramePose frame = offset.frame_pose(RobotFrame::camera, q, b);
    // Rounding of one more KDL frame product: 1e-15 of unit-size entries.
    EXPECT_LT((frame.p - (link.p + link.R * shifted.camera_offset.translation())).norm(), 1e-14) << k;
    EXPECT_LT((frame.R - link.R * shifted.camera_offset.linear()).norm(), 1e-14) << k;
    const Eigen::MatrixXd Jl = plain.jacobian(RobotFrame::camera, q, a);
    const Eigen::MatrixXd Jf = offset.jacobian(RobotFrame::camera, q, b);
    const Eigen::Vector3d r = link.R * shifted.camera_offset.translation();
    Eigen::MatrixXd expected = Jl;
    for (int i = 0; i < 7; ++i) expected.block<3, 1>(0, i) += Eigen::Vector3d(Jl.block<3, 1>(3, i)).cross(r);
    EXPECT_LT((Jf - expected).norm(), 1e-13) << k;
    // J̇q̇ against (J(q + h q̇) − J(q − h q̇)) q̇ / 2h: h = 1e-6 leaves O(h²) and 1e-10 of rounding.
    const double h = 1e-6;
    const Eigen::MatrixXd Jp = offset.jacobian(RobotFrame::camera, q + h * dq, b);
    const Eigen::MatrixXd Jm = offset.jacobian(RobotFrame::camera, q - h * dq, b);
    const Eigen::VectorXd fd = (Jp - Jm) * dq / (2 * h);
    const Eigen::Matrix<double, 6, 1> dJdq = offset.jacobian_derivative_times_velocity(RobotFrame::camera, q, dq, b);
    EXPECT_LT((dJdq - fd).norm(), 1e-7) << k;
  }
  RobotDescription bad = d;
  bad.tool_offset.linear() = 2.0 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(RobotModel::from_urdf(bad), std::invalid_argument);
}

}  // namespace
}  // namespace visforce
