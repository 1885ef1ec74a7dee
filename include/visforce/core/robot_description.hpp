#pragma once
// Which serial arm to load from URDF: plain data, so that a scenario (sim/scenario.hpp) can name one
// without the robot layer that loads it (robot/robot_model.hpp).
#include <filesystem>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace visforce {

/// What to load: a URDF file, the chain between two of its links, the links of the named frames and
/// gravity. Every link is named as in the URDF.
struct RobotDescription {
  std::filesystem::path urdf;  ///< the URDF file
  std::string base;            ///< the chain's first link: its frame is the base frame (Σ_w for the paper)
  std::string tip;             ///< the chain's last link; base must be its ancestor
  std::string tool;            ///< the tool frame's link (where the contact force acts): a chain link or fixed to one
  std::string camera;          ///< the camera's optical frame's link: a chain link or fixed to one
  /// Gravitational acceleration in the base frame [m/s^2]; g(q) is computed for it.
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  /// Fixed transforms from the tool's and the camera's link to the frame itself (identity: the link's
  /// own frame), for a URDF that has no link at the tool's tip or the camera's optical centre.
  Eigen::Isometry3d tool_offset = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d camera_offset = Eigen::Isometry3d::Identity();
};

}  // namespace visforce
