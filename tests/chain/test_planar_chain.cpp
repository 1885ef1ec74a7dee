// PlanarChain: the planar task's quantities of a URDF arm against the closed-form TwoLinkArm, against
// finite differences of itself, the planarity check, and its forward dynamics against (3).
#include "visforce/chain/planar_chain.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "finite_difference.hpp"
#include "robot/robot_fixtures.hpp"
#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"

namespace visforce {
namespace {

// The closed form and KDL compute the same O(1) quantities by different sums: they agree to a few
// ulps (robot/test_robot_model.cpp measures ~1e-15); 1e-12 leaves a factor of 100-1000.
constexpr double kAgreement = 1e-12;

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

TEST(PlanarChain, TwoLinkUrdfIsTheClosedFormsTask) {
  ArmParameters p;
  p.gravity = test::kGravity;
  const TwoLinkArm arm(p);
  const PlanarChain chain(test::two_link_urdf());
  PlanarChainData d = chain.make_data();
  std::mt19937_64 rng(261);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-2.0, 2.0);
  for (int k = 0; k < 1000; ++k) {
    const Vec2 q(angle(rng), angle(rng)), dq(rate(rng), rate(rng)), tau(rate(rng), rate(rng));
    ArmData a;
    arm.compute(q, dq, a);
    chain.controller_terms(q, dq, d);
    // On the paper's arm the tool is the camera: J_y = J_tool = J_cam = J_p, and θ = q1 + q2.
    EXPECT_LT((d.p_tool - a.p_wc).cwiseAbs().maxCoeff(), kAgreement);
    EXPECT_LT((d.p_cam - a.p_wc).cwiseAbs().maxCoeff(), kAgreement);
    EXPECT_LT(std::abs(d.cos_theta - a.c12) + std::abs(d.sin_theta - a.s12), kAgreement);
    EXPECT_LT(max_abs(d.J_y - a.J_p), kAgreement);
    EXPECT_LT(max_abs(d.J_tool - a.J_p), kAgreement);
    EXPECT_LT(max_abs(d.dJ_y - a.dJ_p), kAgreement);
    EXPECT_LT(max_abs(d.M - a.M), kAgreement);
    EXPECT_LT(max_abs(d.g - a.g), kAgreement);
    EXPECT_LT(max_abs(chain.coriolis_times(q, dq, tau, d) - a.C * tau), kAgreement);
    // (3): q̈ = M⁻¹(τ − C q̇ − g); M⁻¹ of M ~ 0.1 kg m² scales the rounding by ~10-100.
    const Vec2 ddq = TwoLinkArm::forward_dynamics(a, dq, tau);
    EXPECT_LT(max_abs(chain.forward_dynamics(q, dq, tau, d) - ddq), 1e-10 * (1.0 + ddq.cwiseAbs().maxCoeff()));
  }
}

// J_y and J̇_y of the three-link arm by central differences (finite_difference.hpp: ~1e-9 of O(1)).
TEST(PlanarChain, ThreeLinkTaskJacobianByFiniteDifferences) {
  const PlanarChain chain(test::three_link_urdf());
  PlanarChainData d = chain.make_data();
  std::mt19937_64 rng(262);
  std::uniform_real_distribution<double> angle(-2.5, 2.5), rate(-2.0, 2.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d q(angle(rng), angle(rng), angle(rng)), dq(rate(rng), rate(rng), rate(rng));
    chain.controller_terms(q, dq, d);
    const Eigen::Matrix<double, 2, Eigen::Dynamic> J_y = d.J_y, dJ_y = d.dJ_y;
    // y = (x_tool, y_cam): the task coordinates whose rates J_y gives.
    const auto task = [&](const Eigen::Vector3d& qq) {
      chain.kinematics(qq, d);
      return Vec2(d.p_tool[0], d.p_cam[1]);
    };
    for (int j = 0; j < 3; ++j) {
      const Vec2 column = fd::derivative([&](double t) { return task(q + t * Eigen::Vector3d::Unit(j)); }, 0.0);
      EXPECT_LT((J_y.col(j) - column).cwiseAbs().maxCoeff(), 1e-7);
    }
    const Eigen::Matrix<double, 2, 3> dJ = fd::derivative(
        [&](double t) {
          chain.kinematics(q + t * dq, d);
          return Eigen::Matrix<double, 2, 3>(d.J_y);
        },
        0.0);
    EXPECT_LT(max_abs(dJ_y - dJ), 1e-7);
    // θ is the image's rotation: on this arm of revolute joints about Z_w, q1 + q2 + q3.
    chain.kinematics(q, d);
    EXPECT_NEAR(std::atan2(d.sin_theta, d.cos_theta), std::remainder(q.sum(), 2 * M_PI), 1e-12);
  }
}

TEST(PlanarChain, ForwardDynamicsAllocatesNothing) {
  const PlanarChain chain(test::three_link_urdf());
  PlanarChainData d = chain.make_data();
  const Eigen::Vector3d q(0.3, -0.5, 0.9), dq(0.2, 0.1, -0.4), tau(0.5, -0.2, 0.1);
  double sink = 0;
  AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    chain.controller_terms(q, dq, d);
    sink += chain.coriolis_times(q, dq, tau, d)[0];
    sink += chain.forward_dynamics(q, dq, tau, d)[2];
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

std::string refusal(const RobotModel& model) {
  try {
    PlanarChain chain(model);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PlanarChain, RefusesANonPlanarArm) {
  const std::string panda = refusal(RobotModel::from_urdf({test::model_path("panda.urdf"), "panda_link0",
                                                           "panda_link8", "", "", Eigen::Vector3d::Zero()}));
  // The Panda's second joint turns about Y_w at q = 0: the message names it and the rule.
  EXPECT_NE(panda.find("joint panda_joint2"), std::string::npos) << panda;
  EXPECT_NE(panda.find("out of the X_w-Y_w plane"), std::string::npos) << panda;
}

TEST(PlanarChain, RefusesACameraThatDoesNotLookAtThePlane) {
  // The tool frame's z is +Z_w, not the optical axis −Z_w of the paper's camera.
  const std::string m = refusal(RobotModel::from_urdf({test::model_path("two_link.urdf"), "base_link", "link2", "tool",
                                                       "tool", Eigen::Vector3d::Zero()}));
  EXPECT_NE(m.find("camera frame tool's optical axis is (0, 0, 1)"), std::string::npos) << m;
}

TEST(PlanarChain, RefusesASingleJoint) {
  const std::string m = refusal(RobotModel::from_urdf({test::model_path("two_link.urdf"), "base_link", "link1", "link1",
                                                       "link1", Eigen::Vector3d::Zero()}));
  EXPECT_NE(m.find("the chain has 1 joints"), std::string::npos) << m;
}

}  // namespace
}  // namespace visforce
