// The MuJoCo model of a three-dimensional scenario: MuJoCo's compile of the URDF, written back as
// MJCF with the wall of any orientation, the tip, the eye-in-hand camera and the target disc.
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "core/format.hpp"
#include "mujoco/mjcf_parts.hpp"
#include "mujoco/model_parts.hpp"
#include "mujoco/urdf_mjcf.hpp"
#include "visforce/mujoco/mujoco_handlers.hpp"
#include "visforce/mujoco/mujoco_spatial_plant.hpp"
#include "visforce/robot/robot_model.hpp"

namespace visforce {
namespace {

using mujoco_detail::body_name;
using mujoco_detail::id_of;
using mujoco_detail::mjcf_vec3;
using mujoco_detail::MjModelPtr;

std::string vec3(const Eigen::Vector3d& v) { return mjcf_vec3(v[0], v[1], v[2]); }

std::string quat_of(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return format_exact(q.w()) + " " + format_exact(q.x()) + " " + format_exact(q.y()) + " " + format_exact(q.z());
}

// The MJCF of a frame `name` of the arm: a site at `pose` (in the body it is welded to), and `extra`.
std::string frame_site(const char* name, const Eigen::Isometry3d& pose) {
  return "      <site name=\"" + std::string(name) + "\" pos=\"" + vec3(pose.translation()) + "\" quat=\"" +
         quat_of(pose.linear()) + "\" size=\"0.004\"/>\n";
}

struct Frames {
  int tool_body = -1, tip_body = -1, camera_body = -1, camera_weld = -1;
  Eigen::Isometry3d tool, camera;  ///< in tip_body's and camera_weld's frames
};

Frames frames_of(const mjModel* urdf, const RobotDescription& r) {
  Frames f;
  f.tool_body = id_of(urdf, mjOBJ_BODY, r.tool.c_str());
  f.tip_body = urdf->body_weldid[f.tool_body];
  f.camera_body = id_of(urdf, mjOBJ_BODY, r.camera.c_str());
  f.camera_weld = urdf->body_weldid[f.camera_body];
  f.tool = mujoco_detail::pose_in_weld(urdf, f.tool_body, f.tip_body, r.tool_offset);
  f.camera = mujoco_detail::pose_in_weld(urdf, f.camera_body, f.camera_weld, r.camera_offset);
  return f;
}

// The arm's links for a picture: a capsule from each body's origin to each child's, and from the
// tip's to the tool frame, massless and without contact (inertiafromgeom is false), in the arm's
// group that the eye-in-hand view hides.
void add_link_shapes(const mjModel* urdf, const Frames& f, std::vector<std::string>& inside) {
  constexpr const char* kLink = "\" size=\"0.035\" rgba=\"0.25 0.3 0.42 1\" contype=\"0\" conaffinity=\"0\" group=\"";
  const std::string group = std::to_string(kArmGeomGroup) + "\"/>\n";
  const auto capsule = [&](int b, const Eigen::Vector3d& to) {
    if (to.norm() < 1e-3) return;  // a frame at its parent's origin: nothing to draw
    inside[static_cast<std::size_t>(b)] += "      <geom type=\"capsule\" fromto=\"0 0 0 " + vec3(to) + kLink + group;
  };
  for (int c = 1; c < urdf->nbody; ++c) {
    const int b = urdf->body_parentid[c];
    if (b > 0) capsule(b, Eigen::Vector3d(urdf->body_pos[3 * c], urdf->body_pos[3 * c + 1], urdf->body_pos[3 * c + 2]));
  }
  capsule(f.tip_body, f.tool.translation());
}

std::string spatial_mjcf_text(const SpatialScenario& sc, const mjModel* urdf, const Frames& f, int dof, double S,
                              bool link_shapes = false) {
  const RobotDescription& r = sc.robot;
  const WallTaskParameters& p = sc.task;
  const Eigen::Vector3d& n = p.wall.normal;
  const std::string arm_group = " group=\"" + std::to_string(kArmGeomGroup) + "\"";
  std::string x;
  x += "<!-- visforce plant of the three-dimensional scenario '" + sc.name + "': the URDF arm " +
       r.urdf.filename().string() + " (" + r.base + " -> " + r.tip + ", " + std::to_string(dof) + " joints) as MuJoCo " +
       mj_versionString() + " compiles it,\n";
  x += "     written back with every number to 17 digits and no joint limit, damping, armature or friction,\n";
  x += "     pressing with a tip sphere at the tool frame '" + r.tool + "' on a frictionless compliant wall\n";
  x += "     of normal n = (" + vec3(n) + ") and stiffness k_e = " + format_exact(p.stiffness) + " N/m through the point\n";
  x += "     (" + vec3(p.wall.point) + ") m. The plane lies one tip radius behind that surface; solref's direct\n";
  x += "     stiffness S = k_e (1 - d) A, A = body_invweight0 of the tip's body '" + body_name(urdf, f.tip_body) + "',\n";
  x += "     makes the steady contact force k_e delta. Torques: one motor per joint (gear 1). The eye-in-hand\n";
  x += "     camera sits on the camera frame '" + r.camera + "' (docs/three-d.md, \"On MuJoCo\"). -->\n";
  x += "<mujoco model=\"visforce_" + sc.name + "\">\n";
  x += "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  x += mujoco_detail::mjcf_option(sc.mujoco, r.gravity[0], r.gravity[1], r.gravity[2]);
  x += mujoco_detail::mjcf_visual(kDefaultRenderedImageSize);
  if (link_shapes) {
    // A picture's light sky and floor (the eye-in-hand view hides the floor with the arm's group).
    x += "  <asset>\n    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"1 1 1\" rgb2=\"0.8 0.85 0.9\" "
         "width=\"64\" height=\"64\"/>\n  </asset>\n";
  }
  x += "  <worldbody>\n";
  if (link_shapes) {
    x += "    <geom name=\"floor\" type=\"plane\" size=\"3 3 0.01\" rgba=\"1 1 1 1\" contype=\"0\" "
         "conaffinity=\"0\" group=\"" + std::to_string(kArmGeomGroup) + "\"/>\n";
  }
  x += "    <!-- from the free side of the wall, along -n -->\n";
  x += "    <light name=\"light\" directional=\"true\" pos=\"" + vec3(p.wall.point + 2.0 * n) + "\" dir=\"" + vec3(-n) +
       "\" ambient=\"0.3 0.3 0.3\" diffuse=\"0.7 0.7 0.7\" specular=\"0 0 0\" castshadow=\"false\"/>\n";
  x += "    <!-- the wall: solid behind the surface, normal n -->\n";
  x += "    <geom name=\"wall\" type=\"plane\" pos=\"" + vec3(p.wall.point - kMujocoTipRadius * n) + "\" zaxis=\"" + vec3(n) +
       "\" size=\"0.6 0.6 0.01\" rgba=\"0.6 0.6 0.7 0.5\" contype=\"0\" conaffinity=\"1\" " +
       mujoco_detail::mjcf_contact(S) + "/>\n";
  std::vector<std::string> inside(static_cast<std::size_t>(urdf->nbody));
  std::string& tip = inside[static_cast<std::size_t>(f.tip_body)];
  tip += "      <!-- the tool frame: force sensor and contact point -->\n";
  tip += frame_site("end_effector", f.tool);
  tip += mujoco_detail::mjcf_tip("      ", vec3(f.tool.translation()), S, arm_group);
  // A MuJoCo camera looks along its −z with its y up: x_cam = x_c, y_cam = −y_c of the optical frame.
  std::string& cam = inside[static_cast<std::size_t>(f.camera_weld)];
  cam += "      <!-- the camera's optical frame: z the optical axis, x and y the image's -->\n";
  cam += frame_site("camera_frame", f.camera);
  const Eigen::Matrix3d& Rc = f.camera.linear();
  const Eigen::Vector3d cam_x = Rc.col(0), cam_y = -Rc.col(1);
  cam += mujoco_detail::mjcf_camera("      ", vec3(f.camera.translation()), vec3(cam_x) + " " + vec3(cam_y),
                                    p.focal_length, kDefaultRenderedImageSize);
  if (link_shapes) add_link_shapes(urdf, f, inside);
  for (int b = 1; b < urdf->nbody; ++b) {
    if (urdf->body_parentid[b] == 0) mujoco_detail::write_body(x, urdf, b, 0, inside);
  }
  x += "    <!-- the target: a disc whose face lies on the wall's rest surface; moved each step -->\n";
  const Eigen::Vector3d p_o = target_position(p, sc.plant.target, 0.0) - kTargetDiscHalfHeight * n;
  x += "    <body name=\"target\" mocap=\"true\" pos=\"" + vec3(p_o) + "\" zaxis=\"" + vec3(n) + "\">\n";
  x += "      <geom name=\"target\" type=\"cylinder\" size=\"" + format_exact(sc.target_radius) + " " +
       format_exact(kTargetDiscHalfHeight) + "\" rgba=\"0.9 0.1 0.1 1\" contype=\"0\" conaffinity=\"0\"/>\n";
  x += "    </body>\n";
  x += "  </worldbody>\n";
  x += mujoco_detail::mjcf_motors(urdf);
  x += "</mujoco>\n";
  return x;
}

}  // namespace

MujocoSpatialModel::MujocoSpatialModel(const SpatialScenario& sc, bool link_shapes) {
  const RobotModel arm = RobotModel::from_urdf(sc.robot);
  n_ = arm.dof();
  const MjModelPtr urdf = mujoco_detail::compile_urdf(sc.robot, n_, arm.joint_names());
  const Frames f = frames_of(urdf.get(), sc.robot);
  const mjModel* m = urdf.get();
  build([&](double S) { return spatial_mjcf_text(sc, m, f, n_, S, link_shapes); }, sc.task.stiffness,
        body_name(m, f.tip_body));
  camera_site_ = id_of(model(), mjOBJ_SITE, "camera_frame");
  if (model()->nu != n_) throw std::runtime_error("MuJoCo model of the URDF arm: one motor per joint expected");
}

void MujocoSpatialModel::set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  mjData* d = data();
  for (int i = 0; i < n_; ++i) {
    d->qpos[i] = q[i];
    d->qvel[i] = dq[i];
  }
}

Eigen::Vector3d MujocoSpatialModel::wall_force() const {
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  const mjData* d = data();
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool tip_is_2 = c.geom2 == tip_geom() && c.geom1 == wall_geom();
    const bool tip_is_1 = c.geom1 == tip_geom() && c.geom2 == wall_geom();
    if (!tip_is_1 && !tip_is_2) continue;
    mjtNum f[6];
    mj_contactForce(model(), d, i, f);
    // f in the contact frame (rows: the normal from geom1 to geom2, two tangents); a positive normal
    // force pushes geom2 along the normal.
    const double sign = tip_is_2 ? 1.0 : -1.0;
    for (int k = 0; k < 3; ++k) F += sign * f[k] * Eigen::Vector3d(c.frame[3 * k], c.frame[3 * k + 1], c.frame[3 * k + 2]);
  }
  return F;
}

std::string export_mjcf(const SpatialScenario& sc) { return MujocoSpatialModel(sc).xml(); }

std::string spatial_scene_mjcf(const SpatialScenario& sc) { return MujocoSpatialModel(sc, true).xml(); }

}  // namespace visforce
