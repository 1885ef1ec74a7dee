#pragma once
// MuJoCo's compile of a URDF arm, written back as MJCF: what every URDF arm's plant model shares
// (the planar chain's, mujoco_chain_plant.hpp, and the three-dimensional loop's,
// mujoco_spatial_plant.hpp).
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "mujoco/model_parts.hpp"
#include "visforce/core/robot_description.hpp"

namespace visforce::mujoco_detail {

/// The URDF as MuJoCo is to compile it: without comments, shapes (the plant needs neither: the
/// inertials give the dynamics, the tip the contact; meshes would need files beside it) or the
/// file's own <mujoco> extension, with a compiler line that keeps fixed links as bodies of their own
/// and takes the file's inertials (docs/models.md).
std::string urdf_for_mujoco(const std::filesystem::path& file);

/// MuJoCo's compile of the URDF (urdf_for_mujoco), checked as check_urdf_model does against the
/// chain's n joints `joints`, with MuJoCo's handlers and its warnings dropped.
MjModelPtr compile_urdf(const RobotDescription& robot, int n, const std::vector<std::string>& joints);

/// The <actuator> section: one motor per joint of `urdf`, tau1..taun (gear 1, no control limit).
std::string mjcf_motors(const mjModel* urdf);

/// Body b's name, or "body<b>" when it has none.
std::string body_name(const mjModel* m, int b);
/// A quaternion (w, x, y, z) to 17 digits.
std::string quat_text(const mjtNum* q);

/// What MuJoCo's compile of the URDF must be for the plant to be the chain's arm of n joints named
/// `joints` (in order): no other moving joint, hinges or slides without damping, friction, armature or
/// reference position, the base link fixed at the world's origin. Throws std::invalid_argument naming
/// the file and the rule.
void check_urdf_model(const mjModel* m, const RobotDescription& robot, int n, const std::vector<std::string>& joints);

/// The pose of body `b`'s frame composed with `offset`, in the frame of its ancestor `weld` (a body
/// it is welded to): the product of the fixed bodies' poses from there.
Eigen::Isometry3d pose_in_weld(const mjModel* m, int b, int weld, const Eigen::Isometry3d& offset);

/// The origin of body `tool`'s frame in the frame of its ancestor `weld`, as MJCF text.
std::string tool_position(const mjModel* m, int tool, int weld);

/// Body `b` of the URDF's model and its subtree as MJCF at indentation depth `depth`, every number to
/// 17 digits, with no joint limit, damping, armature or friction; `inside[b]` goes into body b.
void write_body(std::string& x, const mjModel* m, int b, int depth, const std::vector<std::string>& inside);

}  // namespace visforce::mujoco_detail
