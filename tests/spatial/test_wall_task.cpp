// WallTask (docs/three-d.md) on the Panda: its virtual image against the rotation homography of the
// real image, ṡ = −K(q) J_y q̇ + B_o v_o, φ̇ = e_Rᵀω_c^b and J̇_y against central differences along a
// motion, the planar special case against PlanarChain on models/two_link.urdf, and its validation.
#include "visforce/spatial/wall_task.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "finite_difference.hpp"
#include "robot/robot_fixtures.hpp"
#include "visforce/chain/planar_chain.hpp"
#include "visforce/core/camera.hpp"

namespace visforce {
namespace {

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// A wall under the Panda's flange, where its camera looks at the ready pose (a table, tilted 20°
// about X_w and 10° about the tilted Y): its normal points up, towards the arm; the camera's desired
// x axis is level.
WallTaskParameters tilted_wall() {
  WallTaskParameters p;
  const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(0.17, Eigen::Vector3d::UnitY())).toRotationMatrix();
  const Eigen::Vector3d n = tilt * Eigen::Vector3d::UnitZ();
  p.wall = {n, Eigen::Vector3d(0.45, 0.0, 0.1)};
  p.target_plane = p.wall;
  const Eigen::Vector3d z_d = -n;
  const Eigen::Vector3d x_d = Eigen::Vector3d::UnitY().cross(z_d).normalized();
  p.R_d.col(0) = x_d;
  p.R_d.col(1) = z_d.cross(x_d);
  p.R_d.col(2) = z_d;
  p.stiffness = 5000.0;
  p.reference_depth = 0.3;
  p.desired_force = 10.0;
  p.desired_image = Eigen::Vector2d(12.0, -7.0);
  return p;
}

// A seeded state near the Panda's ready pose (the flange looking down), and a target on the target
// plane.
struct State {
  Eigen::VectorXd q, dq;
  Eigen::Vector3d p_o;
  Eigen::Vector2d v_o;
};

State random_state(std::mt19937_64& rng, const WallTaskParameters& p) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s;
  s.q.resize(7);
  s.dq.resize(7);
  const double ready[] = {0.0, -0.3, 0.0, -2.2, 0.0, 1.6, 0.8};
  for (int i = 0; i < 7; ++i) {
    s.q[i] = ready[i] + 0.3 * u(rng);
    s.dq[i] = 0.8 * u(rng);
  }
  const Eigen::Matrix<double, 3, 2> T = p.R_d.leftCols<2>();
  s.p_o = p.target_plane.point + T * Eigen::Vector2d(0.2 * u(rng), 0.2 * u(rng));
  s.v_o = Eigen::Vector2d(0.1 * u(rng), 0.1 * u(rng));
  return s;
}

TEST(WallTask, TheVirtualImageIsTheHomographyOfTheRealOne) {
  const WallTask task(test::panda_urdf(), tilted_wall());
  WallTaskData d = task.make_data();
  std::mt19937_64 rng(2701);
  int seen = 0;
  for (int k = 0; k < 200; ++k) {
    const State s = random_state(rng, task.parameters());
    task.evaluate(s.q, s.dq, s.p_o, d);
    if (d.image_depth <= 0.05) continue;  // the target behind (or at) the real camera has no image
    ++seen;
    // Two routes to c: the homography of the real pixels, and (λ/h)Tᵀ(p_o − p_c). Pixels of a few
    // hundred through two divisions: rounding of ~1e-13 relative; 1e-9 px is far above it.
    const Eigen::Vector2d c = WallTask::rotate_image(d.image, d.camera.R, task.parameters().R_d, 1000.0);
    EXPECT_LT((c - d.virtual_image).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + d.virtual_image.norm())) << k;
    // At h = z_d the image rows of s are the virtual image error.
    const Eigen::Vector2d s_c = (d.height / 0.3) * d.virtual_image - task.parameters().desired_image;
    EXPECT_LT((s_c - d.s.segment<2>(1)).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + s_c.norm())) << k;
  }
  EXPECT_GT(seen, 150);
}

// The sampled loop's s_c of a frame (the homography of the frame's pixels with R_c at capture, then
// h/z_d) against evaluate()'s s_c, the metric form (λ/z_d)Tᵀ(p_o − p_c) − c_d: two derivations, equal
// to rounding (1e-9 px as above). With c_d ≠ 0 both subtract it.
TEST(WallTask, AFramesImageErrorIsTheTasksForTheExactImage) {
  WallTaskParameters p = tilted_wall();
  p.desired_image = Eigen::Vector2d(12.5, -7.0);
  const WallTask task(test::panda_urdf(), p);
  WallTaskData d = task.make_data();
  std::mt19937_64 rng(2702);
  int seen = 0;
  for (int k = 0; k < 200; ++k) {
    const State s = random_state(rng, task.parameters());
    task.evaluate(s.q, s.dq, s.p_o, d);
    if (d.image_depth <= 0.05) continue;
    ++seen;
    const Eigen::Vector2d s_c = task.frame_image_error(d.image, d.camera);
    EXPECT_LT((s_c - d.s.segment<2>(1)).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + s_c.norm())) << k;
  }
  EXPECT_GT(seen, 150);
}

TEST(WallTask, SRateIsMinusKJyQdotPlusBoVoByCentralDifferences) {
  for (const ContactModel contact : {ContactModel::bilateral, ContactModel::unilateral}) {
    WallTaskParameters p = tilted_wall();
    p.contact = contact;
    const WallTask task(test::panda_urdf(), p);
    WallTaskData d = task.make_data();
    const Eigen::Matrix<double, 3, 2> T = p.R_d.leftCols<2>();
    std::mt19937_64 rng(2702);
    for (int k = 0; k < 100; ++k) {
      const State st = random_state(rng, p);
      const auto s_at = [&](double t) {
        WallTaskData e = task.make_data();
        task.evaluate(st.q + t * st.dq, st.dq, st.p_o + t * T * st.v_o, e);
        return Vector6d(e.s);
      };
      const Vector6d fd = fd::derivative(s_at, 0.0);
      task.evaluate(st.q, st.dq, st.p_o, d);
      if (contact == ContactModel::unilateral && std::abs(d.penetration) < 1e-5) continue;  // the kink
      const Vector6d model = -d.K * d.J_y * st.dq + task.target_input() * st.v_o;
      // s reaches k_e δ ~ 1e3 N and λ/z_d Tᵀ r ~ 1e3 px: finite_difference.hpp's ~1e-9 of that scale.
      const double scale = 1.0 + max_abs(model);
      EXPECT_LT(max_abs(fd - model), 1e-6 * scale) << k << "\nfd " << fd.transpose() << "\nmodel " << model.transpose();
    }
  }
}

TEST(WallTask, PhiFallsAtERTimesTheBodyAngularVelocity) {
  // φ̇ = e_Rᵀω_c^b is what makes Lemma 1's orientation storage work (docs/three-d.md).
  const WallTask task(test::panda_urdf(), tilted_wall());
  WallTaskData d = task.make_data();
  std::mt19937_64 rng(2703);
  for (int k = 0; k < 100; ++k) {
    const State st = random_state(rng, task.parameters());
    const auto phi_at = [&](double t) {
      WallTaskData e = task.make_data();
      task.evaluate(st.q + t * st.dq, st.dq, st.p_o, e);
      return e.phi;
    };
    task.evaluate(st.q, st.dq, st.p_o, d);
    // φ and its rate are O(1): central differences to ~1e-9.
    EXPECT_NEAR(fd::derivative(phi_at, 0.0), d.e_R.dot(d.omega_body), 1e-7) << k;
    // and E(R_e)'s symmetric part has eigenvalues ½(1 + cos θ) twice and cos θ (the axis).
    const double cos_theta = 1.0 - d.phi;
    const Eigen::Matrix3d E = WallTask::orientation_rate_map(d.R_e);
    Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (E + E.transpose())).eigenvalues();
    std::sort(eig.data(), eig.data() + 3);
    const double a = std::min(cos_theta, 0.5 * (1 + cos_theta)), b = std::max(cos_theta, 0.5 * (1 + cos_theta));
    EXPECT_NEAR(eig[0], a, 1e-12) << k;
    EXPECT_NEAR(eig[2], b, 1e-12) << k;
  }
}

TEST(WallTask, JyDotIsTheTimeDerivativeOfJy) {
  const WallTask task(test::panda_urdf(), tilted_wall());
  WallTaskData d = task.make_data();
  std::mt19937_64 rng(2704);
  for (int k = 0; k < 100; ++k) {
    const State st = random_state(rng, task.parameters());
    const auto J_at = [&](double t) {
      WallTaskData e = task.make_data();
      task.evaluate(st.q + t * st.dq, st.dq, st.p_o, e);
      return Eigen::Matrix<double, 6, 7>(e.J_y);
    };
    task.evaluate(st.q, st.dq, st.p_o, d);
    // J_y is O(1) m/rad and 1/rad: central differences to ~1e-9.
    EXPECT_LT(max_abs(fd::derivative(J_at, 0.0) - d.dJ_y), 1e-7) << k;
  }
}

TEST(WallTask, SIsZeroWhereTheToolPressesWithFdAndTheCameraSeesTheTargetAtCdWithROrientationRd) {
  // An independent construction of the goal: at the state reached by placing the camera at R_d,
  // height z_d above the plane and the target at c_d, s must vanish but for the force row, which is
  // k_e δ − F_d with the tool's own penetration.
  const WallTaskParameters p = tilted_wall();
  const WallTask task(test::panda_urdf(), p);
  WallTaskData d = task.make_data();
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.0, -0.3, 0.0, -2.2, 0.0, 1.6, 0.8).finished();
  task.evaluate(q, Eigen::VectorXd::Zero(7), p.target_plane.point, d);
  // Move the task's frames to the camera's pose: a target plane at height z_d below it, R_d = R_c.
  WallTaskParameters at = p;
  at.R_d = d.camera.R;
  at.target_plane = {-d.camera.R.col(2), d.camera.p + 0.3 * d.camera.R.col(2)};
  at.wall = at.target_plane;
  const Eigen::Vector3d p_o = at.target_plane.point + (0.3 / 1000.0) * at.R_d.leftCols<2>() * at.desired_image;
  const WallTask goal(test::panda_urdf(), at);
  goal.evaluate(q, Eigen::VectorXd::Zero(7), p_o, d);
  EXPECT_NEAR(d.height, 0.3, 1e-12);
  EXPECT_LT(d.s.tail<5>().cwiseAbs().maxCoeff(), 1e-9) << d.s.transpose();
  EXPECT_NEAR(d.phi, 0.0, 1e-15);
  EXPECT_NEAR(d.s[0], at.stiffness * d.penetration - at.desired_force, 1e-9);
  EXPECT_LT(max_abs(d.K.bottomRightCorner<3, 3>() - Eigen::Matrix3d::Identity()), 1e-15);  // E(I) = I
}

TEST(WallTask, OnTheTwoLinkUrdfTheForceAndImageRowsAreThePlanarChains) {
  // The paper's geometry (docs/three-d.md, the planar special case): the wall's normal X_w, the target
  // on a plane z_wo below the arm's, the camera looking along −Z_w with its y image direction Y_w.
  const PlanarChain chain(test::two_link_urdf());
  PlanarChainData c = chain.make_data();
  WallTaskParameters p;
  const double x0 = 0.3, z_wo = 0.5, k_ex = 200.0, lambda = 1000.0, F_d = 18.0, c_dy = 25.0;
  p.wall = {Eigen::Vector3d::UnitX(), Eigen::Vector3d(x0, 0, 0)};
  p.stiffness = k_ex;
  p.target_plane = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0, 0, -z_wo)};
  p.R_d.col(0) = -Eigen::Vector3d::UnitX();
  p.R_d.col(1) = Eigen::Vector3d::UnitY();
  p.R_d.col(2) = -Eigen::Vector3d::UnitZ();
  p.focal_length = lambda;
  p.reference_depth = z_wo;
  p.desired_force = F_d;
  p.desired_image = Eigen::Vector2d(0.0, c_dy);
  const WallTask task(test::two_link_urdf(), p);
  WallTaskData d = task.make_data();
  std::mt19937_64 rng(2705);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-2.0, 2.0), offset(-0.3, 0.3);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector2d q(angle(rng), angle(rng)), dq(rate(rng), rate(rng));
    const Eigen::Vector3d p_o(offset(rng), offset(rng), -z_wo);
    chain.controller_terms(q, dq, c);
    task.evaluate(q, dq, p_o, d);
    // Same KDL frames through two sums: a few ulps of O(1); 1e-12 as in tests/chain.
    EXPECT_LT(max_abs(d.J_y.row(0) - c.J_y.row(0)), 1e-12) << k;
    EXPECT_LT(max_abs(d.J_y.row(2) - c.J_y.row(1)), 1e-12) << k;
    EXPECT_LT(max_abs(d.dJ_y.row(0) - c.dJ_y.row(0)), 1e-12) << k;
    EXPECT_LT(max_abs(d.dJ_y.row(2) - c.dJ_y.row(1)), 1e-12) << k;
    EXPECT_NEAR(d.height, z_wo, 1e-12) << k;
    // s₁ = F_x − F_dx with the planar wall's F_x = k_ex (x0 − x); s₂ = c_y − c_dy, c_y = (λ/z_wo)(y_wo − y_cam).
    EXPECT_NEAR(d.s[0], k_ex * (x0 - c.p_tool[0]) - F_d, 1e-10) << k;
    EXPECT_NEAR(d.s[2], lambda / z_wo * (p_o[1] - c.p_cam[1]) - c_dy, 1e-9) << k;
    EXPECT_NEAR(d.K(0, 0), k_ex, 0.0);
    EXPECT_NEAR(d.K(2, 2), lambda / z_wo, 0.0);
    // A planar arm turns about Z_w only: the orientation rows about the image's x and y are zero.
    EXPECT_LT(max_abs(d.J_y.middleRows<2>(3)), 1e-12) << k;
  }
}

TEST(WallTask, EvaluateAllocatesNothing) {
  const WallTask task(test::panda_urdf(), tilted_wall());
  WallTaskData d = task.make_data();
  std::mt19937_64 rng(2706);
  const State st = random_state(rng, task.parameters());
  double sink = 0;
  AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    task.evaluate(st.q, st.dq, st.p_o, d);
    sink += d.s[0] + d.dJ_y(5, 6);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

std::string refusal(const WallTaskParameters& p) {
  try {
    WallTask task(test::panda_urdf(), p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(WallTask, RefusesParametersNamingTheRule) {
  WallTaskParameters p = tilted_wall();
  p.wall.normal *= 1.01;
  EXPECT_NE(refusal(p).find("wall.normal = "), std::string::npos) << refusal(p);
  EXPECT_NE(refusal(p).find("must be a unit vector"), std::string::npos);
  p = tilted_wall();
  p.R_d.col(0) *= -1.0;  // a reflection
  EXPECT_NE(refusal(p).find("R_d: must be a rotation"), std::string::npos) << refusal(p);
  p = tilted_wall();
  p.target_plane.normal = -p.target_plane.normal;
  EXPECT_NE(refusal(p).find("must be −target_plane.normal"), std::string::npos) << refusal(p);
  p = tilted_wall();
  p.reference_depth = 0.0;
  EXPECT_NE(refusal(p).find("reference_depth = 0: must be finite and > 0"), std::string::npos) << refusal(p);
  p = tilted_wall();
  p.desired_force = NAN;
  EXPECT_NE(refusal(p).find("desired_force"), std::string::npos) << refusal(p);
  EXPECT_EQ(refusal(tilted_wall()), "");
}

}  // namespace
}  // namespace visforce
