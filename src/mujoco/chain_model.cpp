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

// What MuJoCo's URDF compiler is told (its <mujoco> extension, docs/models.md): fixed links stay
// bodies of their own (the tool and camera frames are read from them), the inertials are the file's,
// never the shapes' or a balanced tensor's.
constexpr const char* kUrdfCompiler =
    "<mujoco><compiler fusestatic=\"false\" inertiafromgeom=\"false\" balanceinertia=\"false\"/></mujoco>";

// Removes every element <tag ...>...</tag> (and <tag .../>) from the text.
void erase_elements(std::string& text, const std::string& tag) {
  const std::string open = "<" + tag, close = "</" + tag + ">";
  for (auto begin = text.find(open); begin != std::string::npos; begin = text.find(open, begin)) {
    const char after = begin + open.size() < text.size() ? text[begin + open.size()] : '\0';
    if (after != '>' && after != '/' && after != ' ' && after != '\n' && after != '\t') {
      begin += open.size();  // another tag that starts with this name
      continue;
    }
    const auto head_end = text.find('>', begin);
    if (head_end == std::string::npos) return;
    auto end = head_end + 1;
    if (text[head_end - 1] != '/') {
      const auto c = text.find(close, head_end);
      if (c == std::string::npos) return;
      end = c + close.size();
    }
    text.erase(begin, end - begin);
  }
}

// The URDF as MuJoCo is to compile it: without comments, shapes (the plant needs neither: the
// inertials give the dynamics, the tip the contact; meshes would need files beside it) or the file's
// own <mujoco> extension, with kUrdfCompiler instead.
std::string urdf_for_mujoco(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot read the URDF");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  for (auto b = text.find("<!--"); b != std::string::npos; b = text.find("<!--", b)) {
    const auto e = text.find("-->", b);
    text.erase(b, e == std::string::npos ? std::string::npos : e + 3 - b);
  }
  for (const char* tag : {"visual", "collision", "mujoco"}) erase_elements(text, tag);
  const auto robot = text.find("<robot");
  if (robot == std::string::npos) throw std::invalid_argument(file.string() + ": no <robot> element");
  text.insert(text.find('>', robot) + 1, kUrdfCompiler);
  return text;
}

std::string body_name(const mjModel* m, int b) {
  const char* name = mj_id2name(m, mjOBJ_BODY, b);
  return name ? name : "body" + std::to_string(b);
}

std::string quat(const mjtNum* q) {
  return format_exact(q[0]) + " " + format_exact(q[1]) + " " + format_exact(q[2]) + " " + format_exact(q[3]);
}

// What MuJoCo's compile of the URDF must be for the plant to be the chain's arm.
void check_urdf_model(const mjModel* m, const UrdfArm& u, const std::vector<std::string>& joints) {
  const std::string file = u.robot.urdf.string() + ": ";
  if (m->nv != u.dof || m->nq != u.dof || m->njnt != u.dof) {
    throw std::invalid_argument(file + "MuJoCo's model of the URDF has " + std::to_string(m->nv) +
                                " degrees of freedom, the chain " + u.robot.base + " -> " + u.robot.tip + " " +
                                std::to_string(u.dof) + ": the MuJoCo plant needs every moving joint on the chain");
  }
  for (int j = 0; j < m->njnt; ++j) {
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    if (!name || joints[static_cast<std::size_t>(j)] != name) {
      throw std::invalid_argument(file + "MuJoCo orders the joints otherwise than the chain (joint " +
                                  std::to_string(j) + " is '" + (name ? name : "") + "', the chain's '" +
                                  joints[static_cast<std::size_t>(j)] + "')");
    }
    const auto refuse = [&](const char* what, double v) {
      throw std::invalid_argument(file + "joint '" + name + "' has " + what + " " + format_shortest(v) +
                                  ": the chain's model of the arm has none, so the MuJoCo plant refuses it "
                                  "rather than drop it (docs/mujoco-plant.md)");
    };
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) {
      throw std::invalid_argument(file + "joint '" + name + "' is neither a hinge nor a slide in MuJoCo's model");
    }
    const int dof = m->jnt_dofadr[j];
    if (m->dof_damping[dof] != 0) refuse("damping (<dynamics damping>)", m->dof_damping[dof]);
    if (m->dof_frictionloss[dof] != 0) refuse("friction (<dynamics friction>)", m->dof_frictionloss[dof]);
    if (m->dof_armature[dof] != 0) refuse("armature", m->dof_armature[dof]);
    if (m->qpos0[m->jnt_qposadr[j]] != 0) refuse("a reference position", m->qpos0[m->jnt_qposadr[j]]);
  }
  const int base = id_of(m, mjOBJ_BODY, u.robot.base.c_str());
  const bool at_origin = m->body_weldid[base] == 0 && [&] {
    // The base's pose in the world: the product of its welded ancestors' poses, at qpos0.
    for (int b = base; b != 0; b = m->body_parentid[b]) {
      const mjtNum* p = m->body_pos + 3 * b;
      const mjtNum* q = m->body_quat + 4 * b;
      if (p[0] != 0 || p[1] != 0 || p[2] != 0 || q[0] != 1 || q[1] != 0 || q[2] != 0 || q[3] != 0) return false;
    }
    return true;
  }();
  if (!at_origin) {
    throw std::invalid_argument(file + "base link '" + u.robot.base +
                                "' is not fixed at the URDF's root frame: the MuJoCo plant takes the base frame "
                                "for MuJoCo's world");
  }
}

// The tool frame's origin in the frame of the body it is fixed to (`weld`): the product of the fixed
// bodies' poses from there.
std::string tool_position(const mjModel* m, int tool, int weld) {
  mjtNum p[3] = {0, 0, 0};
  for (int b = tool; b != weld; b = m->body_parentid[b]) {
    mjtNum turned[3];
    mju_rotVecQuat(turned, p, m->body_quat + 4 * b);
    for (int k = 0; k < 3; ++k) p[k] = turned[k] + m->body_pos[3 * b + k];
  }
  return mjcf_vec3(p[0], p[1], p[2]);
}

// Body `b` of the URDF's model and its subtree as MJCF, every number to 17 digits; `inside[b]` goes
// into body b (the tip into the tool's body, the camera into the camera frame's).
void write_body(std::string& x, const mjModel* m, int b, int depth, const std::vector<std::string>& inside) {
  const std::string indent(static_cast<std::size_t>(4 + 2 * depth), ' ');
  x += indent + "<body name=\"" + body_name(m, b) + "\" pos=\"" +
       mjcf_vec3(m->body_pos[3 * b], m->body_pos[3 * b + 1], m->body_pos[3 * b + 2]) + "\" quat=\"" +
       quat(m->body_quat + 4 * b) + "\">\n";
  if (m->body_mass[b] > 0) {
    const mjtNum* I = m->body_inertia + 3 * b;
    x += indent + "  <inertial pos=\"" + mjcf_vec3(m->body_ipos[3 * b], m->body_ipos[3 * b + 1], m->body_ipos[3 * b + 2]) +
         "\" quat=\"" + quat(m->body_iquat + 4 * b) + "\" mass=\"" + format_exact(m->body_mass[b]) +
         "\" diaginertia=\"" + mjcf_vec3(I[0], I[1], I[2]) + "\"/>\n";
  }
  for (int j = m->body_jntadr[b]; j >= 0 && j < m->body_jntadr[b] + m->body_jntnum[b]; ++j) {
    const mjtNum* p = m->jnt_pos + 3 * j;
    const mjtNum* a = m->jnt_axis + 3 * j;
    x += indent + "  <joint name=\"" + mj_id2name(m, mjOBJ_JOINT, j) + "\" type=\"" +
         (m->jnt_type[j] == mjJNT_SLIDE ? "slide" : "hinge") + "\" pos=\"" + mjcf_vec3(p[0], p[1], p[2]) + "\" axis=\"" +
         mjcf_vec3(a[0], a[1], a[2]) + "\" limited=\"false\" damping=\"0\" armature=\"0\" frictionloss=\"0\"/>\n";
  }
  x += inside[static_cast<std::size_t>(b)];
  for (int c = b + 1; c < m->nbody; ++c) {
    if (m->body_parentid[c] == b) write_body(x, m, c, depth + 1, inside);
  }
  x += indent + "</body>\n";
}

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
  x += "  <actuator>\n";
  for (int j = 0; j < urdf->njnt; ++j) {
    x += "    <motor name=\"tau" + std::to_string(j + 1) + "\" joint=\"" + mj_id2name(urdf, mjOBJ_JOINT, j) +
         "\" gear=\"1\" ctrllimited=\"false\"/>\n";
  }
  x += "  </actuator>\n";
  x += "</mujoco>\n";
  return x;
}

}  // namespace

MujocoChainModel::MujocoChainModel(const Scenario& sc) : MujocoScene(sc.plant.wall) {
  if (!sc.urdf_arm) throw std::invalid_argument("the MuJoCo model of a URDF arm: the scenario has no arm.urdf");
  const UrdfArm& u = *sc.urdf_arm;
  n_ = u.dof;
  MjModelPtr urdf;
  {
    const mujoco_detail::HandlerScope handlers;
    urdf.reset(compile_mjcf(urdf_for_mujoco(u.robot.urdf)));
    take_mujoco_warnings();
  }
  // The chain's joints, in order, as the robot layer names them (the URDF's names).
  check_urdf_model(urdf.get(), u, RobotModel::from_urdf(u.robot).joint_names());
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
