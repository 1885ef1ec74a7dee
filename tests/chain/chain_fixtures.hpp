#pragma once
// The chain layer's tests' loops: a shipped scenario, and its loop on models/two_link.urdf.
#include <string>

#include <gtest/gtest.h>

#include "robot/robot_fixtures.hpp"
#include "visforce/chain/chain_scenario.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce::test {

inline Eigen::VectorXd vec(const Vec2& v) { return Eigen::VectorXd(v); }

inline Scenario paper(const std::string& name) {
  return load_scenario_file(std::string(VISFORCE_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

// The scenario's loop with models/two_link.urdf as both the plant's and the controller's arm. The
// scenario's arm must be the file's (ArmParameters' defaults) with its gravity along −Y_w.
inline ChainClosedLoop two_link_chain_loop(const Scenario& sc) {
  const ArmParameters defaults;
  EXPECT_EQ(sc.plant.arm.lengths, defaults.lengths);
  EXPECT_EQ(sc.plant.arm.masses, defaults.masses);
  EXPECT_EQ(sc.plant.arm.com, defaults.com);
  EXPECT_EQ(sc.plant.arm.inertia, defaults.inertia);
  const RobotDescription d{model_path("two_link.urdf"), "base_link", "link2", "tool", "camera_optical",
                           Eigen::Vector3d(0, -sc.plant.arm.gravity, 0)};
  return make_chain_loop(sc, PlanarChain(RobotModel::from_urdf(d)));
}

}  // namespace visforce::test
