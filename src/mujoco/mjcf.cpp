// The MJCF text of a scenario's plant: two hinges about Z_w, explicit inertials, motors, the tip
// sphere, the wall plane, the target disc and what the rendered camera needs to see it.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "core/format.hpp"
#include "mujoco/mjcf_parts.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"

namespace visforce {

using mujoco_detail::mjcf_vec3;

std::string mjcf_text(const Scenario& sc, double S) {
  const ArmParameters& a = sc.plant.arm;
  const WallParameters& w = sc.plant.wall;
  const double x0 = w.rest_point[0];
  const std::string arm_group = " group=\"" + std::to_string(kArmGeomGroup) + "\"";

  std::string x;
  x += "<!-- visforce plant of scenario '" + sc.name + "': two-link planar arm (eqs. 1-3) with an eye-in-hand\n";
  x += "     camera at the end-effector, pushing on a frictionless compliant wall (eq. 8) of stiffness\n";
  x += "     k_ex = " + format_exact(w.stiffness[0]) + " N/m with surface at x0 = " + format_exact(x0) + " m.\n";
  x += "     The plane lies one tip radius in front of x0, so MuJoCo's penetration is x0 - x of the\n";
  x += "     end-effector; solref's direct stiffness S = k_ex (1 - d) A, A = body_invweight0 of link2,\n";
  x += "     makes the steady contact force k_ex (x0 - x). Torques: motors tau1, tau2 (gear 1). -->\n";
  x += "<mujoco model=\"visforce_" + sc.name + "\">\n";
  x += "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  x += mujoco_detail::mjcf_option(sc, 0.0, -a.gravity, 0.0);
  x += mujoco_detail::mjcf_visual(sc);
  x += "  <worldbody>\n";
  x += mujoco_detail::mjcf_light_and_background(sc);
  x += "    <!-- the wall: solid for x < x0, normal +X_w -->\n";
  x += mujoco_detail::mjcf_wall(x0, S);
  x += "    <body name=\"link1\" pos=\"0 0 0\">\n";
  x += "      <joint name=\"q1\" type=\"hinge\" axis=\"0 0 1\" pos=\"0 0 0\" damping=\"0\" armature=\"0\"/>\n";
  x += "      <inertial pos=\"" + mjcf_vec3(a.com[0], 0.0, 0.0) + "\" mass=\"" + format_exact(a.masses[0]) + "\" diaginertia=\"" +
       mjcf_vec3(a.inertia[0], a.inertia[0], a.inertia[0]) + "\"/>\n";
  x += "      <geom name=\"link1\" type=\"capsule\" fromto=\"0 0 0 " + mjcf_vec3(a.lengths[0], 0.0, 0.0) +
       "\" size=\"0.008\" rgba=\"0.3 0.5 0.8 1\" contype=\"0\" conaffinity=\"0\"" + arm_group + "/>\n";
  x += "      <body name=\"link2\" pos=\"" + mjcf_vec3(a.lengths[0], 0.0, 0.0) + "\">\n";
  x += "        <joint name=\"q2\" type=\"hinge\" axis=\"0 0 1\" pos=\"0 0 0\" damping=\"0\" armature=\"0\"/>\n";
  x += "        <inertial pos=\"" + mjcf_vec3(a.com[1], 0.0, 0.0) + "\" mass=\"" + format_exact(a.masses[1]) + "\" diaginertia=\"" +
       mjcf_vec3(a.inertia[1], a.inertia[1], a.inertia[1]) + "\"/>\n";
  x += "        <geom name=\"link2\" type=\"capsule\" fromto=\"0 0 0 " + mjcf_vec3(a.lengths[1], 0.0, 0.0) +
       "\" size=\"0.008\" rgba=\"0.3 0.8 0.5 1\" contype=\"0\" conaffinity=\"0\"" + arm_group + "/>\n";
  x += "        <!-- the end-effector: camera, force sensor and contact point -->\n";
  x += "        <site name=\"end_effector\" pos=\"" + mjcf_vec3(a.lengths[1], 0.0, 0.0) + "\" size=\"0.004\"/>\n";
  x += mujoco_detail::mjcf_tip("        ", mjcf_vec3(a.lengths[1], 0.0, 0.0), S, arm_group);
  x += "        <!-- looking along -Z_w, x and y of the image along the link's: f of (4) -->\n";
  x += mujoco_detail::mjcf_camera("        ", mjcf_vec3(a.lengths[1], 0.0, 0.0), "1 0 0 0 1 0", sc);
  x += "      </body>\n";
  x += "    </body>\n";
  x += "    <!-- the target: a disc whose face lies on the target plane, z_wo below the camera; moved each step -->\n";
  x += mujoco_detail::mjcf_target(sc);
  x += "  </worldbody>\n";
  x += "  <actuator>\n";
  x += "    <motor name=\"tau1\" joint=\"q1\" gear=\"1\" ctrllimited=\"false\"/>\n";
  x += "    <motor name=\"tau2\" joint=\"q2\" gear=\"1\" ctrllimited=\"false\"/>\n";
  x += "  </actuator>\n";
  x += "</mujoco>\n";
  return x;
}

}  // namespace visforce
