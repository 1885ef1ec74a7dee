// MuJoCo's compile of a URDF arm, written back as MJCF (urdf_mjcf.hpp).
#include "mujoco/urdf_mjcf.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/format.hpp"
#include "mujoco/mjcf_parts.hpp"
#include "mujoco/model_parts.hpp"
#include "visforce/mujoco/mujoco_handlers.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"

namespace visforce::mujoco_detail {
namespace {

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

}  // namespace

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

std::string quat_text(const mjtNum* q) {
  return format_exact(q[0]) + " " + format_exact(q[1]) + " " + format_exact(q[2]) + " " + format_exact(q[3]);
}

// What MuJoCo's compile of the URDF must be for the plant to be the chain's arm.
void check_urdf_model(const mjModel* m, const RobotDescription& robot, int n, const std::vector<std::string>& joints) {
  const std::string file = robot.urdf.string() + ": ";
  if (m->nv != n || m->nq != n || m->njnt != n) {
    throw std::invalid_argument(file + "MuJoCo's model of the URDF has " + std::to_string(m->nv) +
                                " degrees of freedom, the chain " + robot.base + " -> " + robot.tip + " " +
                                std::to_string(n) + ": the MuJoCo plant needs every moving joint on the chain");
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
  const int base = id_of(m, mjOBJ_BODY, robot.base.c_str());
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
    throw std::invalid_argument(file + "base link '" + robot.base +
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
       quat_text(m->body_quat + 4 * b) + "\">\n";
  if (m->body_mass[b] > 0) {
    const mjtNum* I = m->body_inertia + 3 * b;
    x += indent + "  <inertial pos=\"" + mjcf_vec3(m->body_ipos[3 * b], m->body_ipos[3 * b + 1], m->body_ipos[3 * b + 2]) +
         "\" quat=\"" + quat_text(m->body_iquat + 4 * b) + "\" mass=\"" + format_exact(m->body_mass[b]) +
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

MjModelPtr compile_urdf(const RobotDescription& robot, int n, const std::vector<std::string>& joints) {
  MjModelPtr urdf;
  {
    const HandlerScope handlers;
    urdf.reset(compile_mjcf(urdf_for_mujoco(robot.urdf)));
    take_mujoco_warnings();
  }
  check_urdf_model(urdf.get(), robot, n, joints);
  return urdf;
}

std::string mjcf_motors(const mjModel* urdf) {
  std::string x = "  <actuator>\n";
  for (int j = 0; j < urdf->njnt; ++j) {
    x += "    <motor name=\"tau" + std::to_string(j + 1) + "\" joint=\"" + mj_id2name(urdf, mjOBJ_JOINT, j) +
         "\" gear=\"1\" ctrllimited=\"false\"/>\n";
  }
  return x + "  </actuator>\n";
}

Eigen::Isometry3d pose_in_weld(const mjModel* m, int b, int weld, const Eigen::Isometry3d& offset) {
  Eigen::Isometry3d pose = offset;
  for (int c = b; c != weld; c = m->body_parentid[c]) {
    const mjtNum* p = m->body_pos + 3 * c;
    const mjtNum* q = m->body_quat + 4 * c;
    Eigen::Isometry3d link = Eigen::Isometry3d::Identity();
    link.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    link.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    pose = link * pose;
  }
  return pose;
}

}  // namespace visforce::mujoco_detail
