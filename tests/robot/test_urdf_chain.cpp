// The urdfdom → KDL conversion (src/robot/urdf_chain.cpp) through RobotModel::from_urdf: the joints it
// takes and their limits, the inertia it builds, and the files, links and joints it refuses (each
// named in the message).
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "robot/robot_fixtures.hpp"
#include "visforce/robot/robot_model.hpp"

namespace visforce {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A chain base → a (joint ja) → b (joint jb) with the given joint tags; b carries `b_inertial`.
std::string two_joint_urdf(const std::string& ja, const std::string& jb, const std::string& extra = "",
                           const std::string& b_inertial = "") {
  return R"(<?xml version="1.0"?>
<robot name="t">
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/><origin xyz="0.1 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b">)" + b_inertial + R"(</link>
  <joint name="ja" )" + ja + R"(<parent link="base"/><child link="a"/></joint>
  <joint name="jb" )" + jb + R"(<parent link="a"/><child link="b"/><origin xyz="0.2 0 0"/></joint>
)" + extra + "</robot>\n";
}

const std::string kRevolute = R"(type="revolute"><axis xyz="0 0 1"/><limit lower="-1" upper="2" velocity="3" effort="4"/>)";

RobotModel load(const std::filesystem::path& file, const std::string& base = "base", const std::string& tip = "b",
                const std::string& tool = "", const std::string& camera = "") {
  return RobotModel::from_urdf({file, base, tip, tool, camera, Eigen::Vector3d::Zero()});
}

// The message of the std::invalid_argument that loading throws ("" when it does not throw).
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(UrdfChain, LimitsAreTheUrdfsAndContinuousIsUnbounded) {
  const auto file = test::write_urdf("limits", two_joint_urdf(kRevolute, R"(type="continuous"><axis xyz="0 0 1"/><limit velocity="5" effort="6"/>)"));
  const RobotModel model = load(file);
  ASSERT_EQ(model.dof(), 2);
  EXPECT_EQ(model.joint_names(), (std::vector<std::string>{"ja", "jb"}));
  const JointLimits a = model.limits()[0], b = model.limits()[1];
  EXPECT_EQ(a.lower, -1.0);
  EXPECT_EQ(a.upper, 2.0);
  EXPECT_EQ(a.velocity, 3.0);
  EXPECT_EQ(a.effort, 4.0);
  EXPECT_EQ(b.lower, -kInf);
  EXPECT_EQ(b.upper, kInf);
  EXPECT_EQ(b.velocity, 5.0);
  EXPECT_EQ(b.effort, 6.0);
}

TEST(UrdfChain, TheRepositorysArmsLoad) {
  const RobotModel two = test::two_link_urdf();
  EXPECT_EQ(two.joint_names(), (std::vector<std::string>{"q1", "q2"}));
  EXPECT_EQ(two.limits()[0].lower, -kInf);  // continuous
  const RobotModel three = test::three_link_urdf();
  EXPECT_EQ(three.dof(), 3);
  EXPECT_EQ(three.limits()[2].upper, 2.6180);
  EXPECT_EQ(three.limits()[0].effort, 30.0);
}

TEST(UrdfChain, TheWamLoadsAsASevenJointChain) {
  VISFORCE_REQUIRE_WAM();
  const RobotModel wam = test::wam_urdf();
  EXPECT_EQ(wam.dof(), 7);
  EXPECT_EQ(wam.joint_names().front(), "/j1");
  EXPECT_EQ(wam.joint_names().back(), "/j7");
  EXPECT_EQ(wam.limits()[3].lower, -0.9);  // /j4's, as the file gives it
  EXPECT_EQ(wam.limits()[3].upper, 3.1);
  // From its world link: the fixed joint /j0 adds no degree of freedom.
  EXPECT_EQ(load(test::kWamUrdf, "world", "/wam7").dof(), 7);
}

// A prismatic joint: its Jacobian column is its axis (in the base frame) with no rotation.
TEST(UrdfChain, PrismaticJointsMoveAlongTheirAxis) {
  const auto file = test::write_urdf(
      "prismatic", two_joint_urdf(kRevolute, R"(type="prismatic"><axis xyz="0 3 4"/><limit lower="0" upper="0.5" velocity="1" effort="10"/>)"));
  const RobotModel model = load(file);
  RobotData data = model.make_data();
  const Eigen::Vector2d q(0.7, 0.2);
  const auto& J = model.jacobian(RobotFrame::tool, q, data);
  // jb's axis (0, 0.6, 0.8) in link a, turned by q_a = 0.7 about z.
  const Eigen::Vector3d axis = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(0, 0.6, 0.8);
  EXPECT_LT((J.col(1).head(3) - axis).norm(), 1e-15);
  EXPECT_LT(J.col(1).tail(3).norm(), 1e-15);
  // The tip sits at a's end plus q_b along the axis.
  const Eigen::Vector3d p = model.frame_pose(RobotFrame::tool, q, data).p;
  EXPECT_LT((p - (Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(0.2, 0, 0) + 0.2 * axis)).norm(), 1e-15);
}

// The inertial's rotation: a diagonal tensor in a turned inertial frame gives the same M as its
// rotated full tensor R diag Rᵀ written out in the link frame.
TEST(UrdfChain, TheInertialFramesRotationTurnsTheTensor) {
  const std::string jb = R"(type="revolute"><axis xyz="0 1 0"/><limit lower="-3" upper="3" velocity="1" effort="1"/>)";
  const std::string ja = R"(type="revolute"><axis xyz="1 0 0"/><limit lower="-3" upper="3" velocity="1" effort="1"/>)";
  const double rx = 0.3, ry = -0.5, rz = 1.1;
  const auto turned = test::write_urdf("turned", two_joint_urdf(ja, jb, "",
      R"(<inertial><mass value="2"/><origin xyz="0.1 0.05 -0.02" rpy="0.3 -0.5 1.1"/><inertia ixx="0.03" iyy="0.02" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)"));
  // URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const Eigen::Matrix3d I = R * Eigen::Vector3d(0.03, 0.02, 0.01).asDiagonal() * R.transpose();
  char tensor[400];
  std::snprintf(tensor, sizeof tensor,
                R"(<inertial><mass value="2"/><origin xyz="0.1 0.05 -0.02"/><inertia ixx="%.17g" iyy="%.17g" izz="%.17g" ixy="%.17g" ixz="%.17g" iyz="%.17g"/></inertial>)",
                I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
  const auto full = test::write_urdf("full_tensor", two_joint_urdf(ja, jb, "", tensor));
  const RobotModel a = load(turned), b = load(full);
  RobotData da = a.make_data(), db = b.make_data();
  for (const Eigen::Vector2d& q : {Eigen::Vector2d(0.2, -0.4), Eigen::Vector2d(1.3, 0.9)}) {
    const Eigen::MatrixXd Ma = a.mass_matrix(q, da);
    // Entries ~0.05 kg m^2; the two tensors differ by the rounding of R (1e-16).
    EXPECT_LT((Ma - b.mass_matrix(q, db)).cwiseAbs().maxCoeff(), 1e-14);
    // And the rotation matters: without it M differs.
    EXPECT_GT(std::abs(Ma(1, 1) - (0.02 + 2 * (0.1 * 0.1 + 0.02 * 0.02))), 1e-4);
  }
}

// A link fixed to the tip off the chain (a payload) counts in the inertia, as when it is the tip.
TEST(UrdfChain, LinksFixedToTheChainCountInItsInertia) {
  const std::string payload = R"(
  <link name="payload"><inertial><mass value="0.5"/><origin xyz="0 0.03 0"/><inertia ixx="0.001" iyy="0.002" izz="0.003" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="jp" type="fixed"><parent link="b"/><child link="payload"/><origin xyz="0.1 0 0" rpy="0 0 0.4"/></joint>
)";
  const auto file = test::write_urdf("payload", two_joint_urdf(kRevolute, kRevolute, payload,
      R"(<inertial><mass value="1"/><origin xyz="0.05 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)"));
  const RobotModel to_b = load(file, "base", "b"), to_payload = load(file, "base", "payload");
  EXPECT_EQ(to_payload.dof(), 2);
  RobotData d1 = to_b.make_data(), d2 = to_payload.make_data();
  const Eigen::Vector2d q(0.4, 1.2);
  EXPECT_LT((to_b.mass_matrix(q, d1) - to_payload.mass_matrix(q, d2)).cwiseAbs().maxCoeff(), 1e-15);
  // Without the payload M would be smaller by more than its mass times a lever arm squared.
  const auto bare = test::write_urdf("bare", two_joint_urdf(kRevolute, kRevolute, "",
      R"(<inertial><mass value="1"/><origin xyz="0.05 0 0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)"));
  const RobotModel without = load(bare);
  RobotData d3 = without.make_data();
  EXPECT_GT(to_b.mass_matrix(q, d1)(1, 1) - without.mass_matrix(q, d3)(1, 1), 0.5 * 0.1 * 0.1);
}

// ---------------------------------------------------------------------------------------------
// Refusals: each names the file and the link or joint.

TEST(UrdfChain, AMissingFileIsNamed) {
  const std::string m = refusal([] { load("/nonexistent/arm.urdf"); });
  EXPECT_NE(m.find("/nonexistent/arm.urdf"), std::string::npos) << m;
  EXPECT_NE(m.find("cannot read"), std::string::npos) << m;
}

TEST(UrdfChain, ADeviceIsNotReadForever) {
  // /dev/zero opens and never ends: it must be refused before it is read.
  const std::string m = refusal([] { load("/dev/zero"); });
  EXPECT_NE(m.find("/dev/zero: is not a regular file"), std::string::npos) << m;
}

TEST(UrdfChain, AFileThatDoesNotParseIsNamedWithUrdfdomsReason) {
  const auto broken = test::write_urdf("broken", "<robot name=\"x\"><link name=\"a\"></robot>");
  std::string m = refusal([&] { load(broken); });
  EXPECT_NE(m.find(broken.string()), std::string::npos) << m;
  EXPECT_NE(m.find("urdfdom cannot parse it"), std::string::npos) << m;
  // A joint whose child is not a link: urdfdom's own words follow.
  const auto dangling = test::write_urdf("dangling", two_joint_urdf(kRevolute, kRevolute, R"(<joint name="jx" type="fixed"><parent link="b"/><child link="ghost"/></joint>)"));
  m = refusal([&] { load(dangling); });
  EXPECT_NE(m.find("urdfdom cannot parse it: "), std::string::npos) << m;
}

TEST(UrdfChain, AnUnknownLinkIsNamedWithTheFilesLinks) {
  const auto file = test::write_urdf("unknown", two_joint_urdf(kRevolute, kRevolute));
  std::string m = refusal([&] { load(file, "base", "hand"); });
  EXPECT_NE(m.find("tip link 'hand' is not in the URDF (its links: a, b, base)"), std::string::npos) << m;
  EXPECT_NE(m.find(file.string()), std::string::npos) << m;
  m = refusal([&] { load(file, "root"); });
  EXPECT_NE(m.find("base link 'root' is not in the URDF"), std::string::npos) << m;
  m = refusal([&] { load(file, "base", "b", "flange"); });
  EXPECT_NE(m.find("tool link 'flange' is not in the URDF"), std::string::npos) << m;
  m = refusal([&] { load(file, "base", "b", "", "eye"); });
  EXPECT_NE(m.find("camera link 'eye' is not in the URDF"), std::string::npos) << m;
}

TEST(UrdfChain, ABaseThatIsNotAnAncestorOfTheTipIsRefused) {
  const auto file = test::write_urdf("order", two_joint_urdf(kRevolute, kRevolute));
  const std::string m = refusal([&] { load(file, "b", "a"); });
  EXPECT_NE(m.find("base link 'b' is not an ancestor of tip link 'a'"), std::string::npos) << m;
}

TEST(UrdfChain, FloatingPlanarAndMimicJointsAreRefusedByName) {
  const auto floating = test::write_urdf("floating", two_joint_urdf(R"(type="floating">)", kRevolute));
  std::string m = refusal([&] { load(floating); });
  EXPECT_NE(m.find("joint 'ja' (floating, link 'base' to 'a'): floating joints are not supported"), std::string::npos) << m;
  const auto planar = test::write_urdf("planar", two_joint_urdf(kRevolute, R"(type="planar"><axis xyz="0 0 1"/>)"));
  m = refusal([&] { load(planar); });
  EXPECT_NE(m.find("joint 'jb' (planar, link 'a' to 'b'): planar joints are not supported"), std::string::npos) << m;
  const auto mimic = test::write_urdf("mimic", two_joint_urdf(kRevolute, R"(type="revolute"><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="ja" multiplier="2"/>)"));
  m = refusal([&] { load(mimic); });
  EXPECT_NE(m.find("joint 'jb' (revolute, link 'a' to 'b') mimics joint 'ja': mimic joints are not supported"), std::string::npos) << m;
  // Off the chain they do not matter: the chain base → a has no planar joint.
  EXPECT_EQ(load(planar, "base", "a").dof(), 1);
}

TEST(UrdfChain, AFrameOffTheChainIsRefused) {
  const std::string branch = R"(
  <link name="side"/>
  <joint name="js" type="revolute"><parent link="a"/><child link="side"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <link name="mount"/>
  <joint name="jm" type="fixed"><parent link="a"/><child link="mount"/></joint>
)";
  const auto file = test::write_urdf("branch", two_joint_urdf(kRevolute, kRevolute, branch));
  const std::string m = refusal([&] { load(file, "base", "b", "", "side"); });
  EXPECT_NE(m.find("camera link 'side' is neither a link of the chain 'base' .. 'b' nor fixed to one: joint 'js' (revolute) moves it off the chain"),
            std::string::npos)
      << m;
  // A link fixed to a chain link is a frame: its Jacobian has the one joint before it.
  const RobotModel model = load(file, "base", "b", "mount");
  RobotData data = model.make_data();
  const auto& J = model.jacobian(RobotFrame::tool, Eigen::Vector2d(0.1, 0.2), data);
  EXPECT_EQ(J.col(1).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(J(5, 0), 1.0, 1e-15);
}

TEST(UrdfChain, NonFiniteGravityIsRefused) {
  const auto file = test::write_urdf("gravity", two_joint_urdf(kRevolute, kRevolute));
  const std::string m = refusal([&] {
    RobotModel::from_urdf({file, "base", "b", "", "", Eigen::Vector3d(0, std::nan(""), 0)});
  });
  EXPECT_NE(m.find("gravity[1] = nan: must be finite"), std::string::npos) << m;
}

}  // namespace
}  // namespace visforce
