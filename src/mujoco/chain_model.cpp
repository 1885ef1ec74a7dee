// The MuJoCo model of a scenario's URDF arm: MuJoCo's compile of the URDF, written back as MJCF with
// the wall, the tip and the target of the two-link plant.
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/format.hpp"
#include "mujoco/mjcf_parts.hpp"
#include "mujoco/model_parts.hpp"
#include "mujoco/urdf_mjcf.hpp"
#include "visforce/mujoco/mujoco_chain_plant.hpp"
#include "visforce/config.hpp"
#include "visforce/mujoco/mujoco_handlers.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/robot/robot_model.hpp"
#endif

namespace visforce {
namespace {

using mujoco_detail::id_of;
using mujoco_detail::mjcf_vec3;
using mujoco_detail::MjModelPtr;
using mujoco_detail::body_name;
using mujoco_detail::tool_position;
using mujoco_detail::write_body;

// The plant's MJCF from MuJoCo's compile of the URDF, with solref's direct stiffness S.
std::string chain_mjcf_text(const Scenario& sc, const mjModel* urdf, int tool, int tip_body, int camera, double S) {
  const UrdfArm& u = *sc.urdf_arm;
  const double x0 = sc.plant.wall.rest_point[0];
  const std::string arm_group = " group=\"" + std::to_string(kArmGeomGroup) + "\"";
  const std::string at = tool_position(urdf, tool, tip_body);
  std::string x;
  x += "<!-- visforce plant of scenario '" + sc.name + "': the URDF arm " + u.robot.urdf.filename().string() + " (" +
       u.robot.base + " -> " + u.robot.tip + ", " + std::to_string(u.dof) + " joints) as MuJoCo " +
       mj_versionString() + " compiles it,\n";
  x += "     written back with every number to 17 digits and no joint limit, damping, armature or friction,\n";
  x += "     pushing with a tip sphere at the tool frame '" + u.robot.tool + "' on a frictionless compliant wall\n";
  x += "     (eq. 8) of stiffness k_ex = " + format_exact(sc.plant.wall.stiffness[0]) + " N/m with surface at x0 = " +
       format_exact(x0) + " m. The plane lies one tip radius in front\n";
  x += "     of x0; solref's direct stiffness S = k_ex (1 - d) A, A = body_invweight0 of the tip's body '" +
       body_name(urdf, tip_body) + "',\n";
  x += "     makes the steady contact force k_ex (x0 - x). Torques: one motor per joint (gear 1). The\n";
  x += "     eye-in-hand camera sits on the camera frame '" + u.robot.camera + "'. -->\n";
  x += "<mujoco model=\"visforce_" + sc.name + "\">\n";
  x += "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  x += mujoco_detail::mjcf_option(sc, u.robot.gravity[0], u.robot.gravity[1], u.robot.gravity[2]);
  x += mujoco_detail::mjcf_visual(sc);
  x += "  <worldbody>\n";
  x += mujoco_detail::mjcf_light_and_background(sc);
  x += "    <!-- the wall: solid for x < x0, normal +X_w -->\n";
  x += mujoco_detail::mjcf_wall(x0, S);
  // In the body the tool is fixed to, indented as its children would be (the text stays valid at
  // any depth).
  std::string tip_text = "      <!-- the tool frame's origin: force sensor and contact point -->\n";
  tip_text += "      <site name=\"end_effector\" pos=\"" + at + "\" size=\"0.004\"/>\n";
  tip_text += mujoco_detail::mjcf_tip("      ", at, S, arm_group);
  std::vector<std::string> inside(static_cast<std::size_t>(urdf->nbody));
  inside[static_cast<std::size_t>(tip_body)] = tip_text;
  // The frame's z is the optical axis and x, y the image's (u right, v down); a MuJoCo camera looks
  // along its −z with its y up: x_cam = x, y_cam = −y.
  inside[static_cast<std::size_t>(camera)] +=
      "      <!-- the eye-in-hand camera: the optical axis along the frame's z, the image's x and y its x and y -->\n";
  inside[static_cast<std::size_t>(camera)] += mujoco_detail::mjcf_camera("      ", "0 0 0", "1 0 0 0 -1 0", sc);
  for (int b = 1; b < urdf->nbody; ++b) {
    if (urdf->body_parentid[b] == 0) write_body(x, urdf, b, 0, inside);
  }
  x += "    <!-- the target: a disc whose face lies on the target plane, z_wo below the camera; moved each step -->\n";
  x += mujoco_detail::mjcf_target(sc);
  x += "  </worldbody>\n";
  x += mujoco_detail::mjcf_motors(urdf);
  x += "</mujoco>\n";
  return x;
}

}  // namespace

MujocoChainModel::MujocoChainModel(const Scenario& sc) : MujocoScene(sc.plant.wall) {
  if (!sc.urdf_arm) throw std::invalid_argument("the MuJoCo model of a URDF arm: the scenario has no arm.urdf");
  const UrdfArm& u = *sc.urdf_arm;
  n_ = u.dof;
  // The chain's joints, in order, as the robot layer names them (the URDF's names).
  const MjModelPtr urdf = mujoco_detail::compile_urdf(u.robot, u.dof, RobotModel::from_urdf(u.robot).joint_names());
  const int tool = id_of(urdf.get(), mjOBJ_BODY, u.robot.tool.c_str());
  const int tip_body = urdf->body_weldid[tool];
  const int camera = id_of(urdf.get(), mjOBJ_BODY, u.robot.camera.c_str());
  const mjModel* m = urdf.get();
  build([&](double S) { return chain_mjcf_text(sc, m, tool, tip_body, camera, S); }, sc.plant.wall.stiffness[0],
        body_name(m, tip_body));
  camera_body_ = id_of(model(), mjOBJ_BODY, u.robot.camera.c_str());
  if (model()->nu != n_) throw std::runtime_error("MuJoCo model of the URDF arm: one motor per joint expected");
}

void MujocoChainModel::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  mjData* d = data();
  for (int i = 0; i < n_; ++i) {
    d->qpos[i] = q[i];
    d->qvel[i] = dq[i];
  }
}

}  // namespace visforce
