#pragma once
// The robot layer's tests' models: the repository's URDFs, the WAM of Debian's dart-doc, and small
// URDFs written for one test.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "visforce/robot/robot_model.hpp"

namespace visforce::test {

inline std::filesystem::path model_path(const std::string& name) {
  return std::filesystem::path(VISFORCE_SOURCE_DIR) / "models" / name;
}

/// The paper's vertical plane: gravity along -Y_w.
inline constexpr double kGravity = 9.81;

inline RobotModel two_link_urdf() {
  return RobotModel::from_urdf({model_path("two_link.urdf"), "base_link", "link2", "tool", "camera_optical",
                                Eigen::Vector3d(0, -kGravity, 0)});
}

inline RobotModel three_link_urdf() {
  return RobotModel::from_urdf({model_path("three_link_planar.urdf"), "base_link", "link3", "tool", "camera_optical",
                                Eigen::Vector3d(0, -kGravity, 0)});
}

/// models/panda.urdf from its base to the flange, the probe's tip the tool; gravity along −Z_w.
inline RobotModel panda_urdf() {
  return RobotModel::from_urdf({model_path("panda.urdf"), "panda_link0", "panda_link8", "panda_tool", "panda_camera",
                                Eigen::Vector3d(0, 0, -kGravity)});
}

/// Debian's dart-doc ships it; a 7-DOF Barrett WAM nobody here wrote.
inline const std::filesystem::path kWamUrdf = "/usr/share/doc/dart/data/urdf/wam/wam.urdf";

/// Its chain /wam_base .. /wam7, gravity along -z of its base; the camera on /wam5, mid-chain, so that
/// a frame whose Jacobian has zero columns (the joints after its link) is exercised too.
inline RobotModel wam_urdf() {
  return RobotModel::from_urdf({kWamUrdf, "/wam_base", "/wam7", "/wam7", "/wam5", Eigen::Vector3d(0, 0, -kGravity)});
}

#define VISFORCE_REQUIRE_WAM()                                                                             \
  if (!std::filesystem::exists(::visforce::test::kWamUrdf))                                              \
  GTEST_SKIP() << "the Barrett WAM's URDF comes from Debian's dart-doc package (scripts/install-deps.sh test): " \
               << ::visforce::test::kWamUrdf << " is absent"

/// Writes `text` to a file of its own under the test's temporary folder and returns its path.
inline std::filesystem::path write_urdf(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "visforce_robot_tests";
  std::filesystem::create_directories(dir);
  const auto path = dir / (name + ".urdf");
  std::ofstream(path) << text;
  return path;
}

}  // namespace visforce::test
