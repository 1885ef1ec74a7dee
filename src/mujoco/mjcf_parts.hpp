#pragma once
// The MJCF pieces every plant's model shares, whatever the arm: the contact parameters, the options,
// the wall plane, the tip sphere and the target's mocap body (src/mujoco/mjcf.cpp writes the two-link
// arm around them, src/mujoco/chain_mjcf.cpp a URDF arm).
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "core/format.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"

namespace visforce::mujoco_detail {

inline std::string mjcf_vec3(double x, double y, double z) {
  return format_exact(x) + " " + format_exact(y) + " " + format_exact(z);
}

/// The contact parameters, on both geoms of the pair so that MuJoCo's mixing returns them unchanged:
/// solref = (−S, 0), solimp with d = kMujocoImpedance at every penetration, no margin.
inline std::string mjcf_contact(double S) {
  const double d = kMujocoImpedance;
  return "condim=\"1\" solref=\"" + format_exact(-S) + " 0\" solimp=\"" + format_exact(d) + " " + format_exact(d) +
         " 0.001 0.5 2\" margin=\"0\" gap=\"0\"";
}

/// The <option> line: the scenario's time step and integrator, `gravity` in Σ_w, Newton's solver run
/// to convergence.
inline std::string mjcf_option(const MujocoOptions& mujoco, double gx, double gy, double gz) {
  const char* integrator = mujoco.integrator == MujocoIntegrator::rk4 ? "RK4" : "Euler";
  return "  <option timestep=\"" + format_exact(mujoco.timestep) + "\" integrator=\"" + integrator + "\" gravity=\"" +
         mjcf_vec3(gx, gy, gz) + "\" solver=\"Newton\" iterations=\"100\" tolerance=\"1e-12\"/>\n";
}
inline std::string mjcf_option(const Scenario& sc, double gx, double gy, double gz) {
  return mjcf_option(sc.mujoco, gx, gy, gz);
}

/// The wall's plane geom, one tip radius in front of the surface x0, normal +X_w; it collides only with
/// the tip (conaffinity 1, contype 0).
inline std::string mjcf_wall(double x0, double S) {
  return "    <geom name=\"wall\" type=\"plane\" pos=\"" + mjcf_vec3(x0 - kMujocoTipRadius, 0.0, 0.0) +
         "\" zaxis=\"1 0 0\" size=\"0.6 0.6 0.01\" rgba=\"0.6 0.6 0.7 0.5\" contype=\"0\" conaffinity=\"1\" " +
         mjcf_contact(S) + "/>\n";
}

/// The tip sphere at `pos` of its body (contype 1, conaffinity 0: it touches the wall alone), in
/// geom group `group_attribute`.
inline std::string mjcf_tip(const std::string& indent, const std::string& pos, double S,
                            const std::string& group_attribute) {
  return indent + "<geom name=\"tip\" type=\"sphere\" pos=\"" + pos + "\" size=\"" + format_exact(kMujocoTipRadius) +
         "\" rgba=\"0.9 0.6 0.2 1\" contype=\"1\" conaffinity=\"0\" " + mjcf_contact(S) + group_attribute + "/>\n";
}

/// The offscreen buffer of camera.image_size (the rendered camera's), and no headlight.
inline std::string mjcf_visual(const std::array<double, 2>& image) {
  std::string x;
  x += "  <visual>\n";
  x += "    <global offwidth=\"" + format_exact(image[0]) + "\" offheight=\"" + format_exact(image[1]) + "\"/>\n";
  x += "    <quality offsamples=\"8\"/>\n";
  x += "    <headlight active=\"0\" ambient=\"0 0 0\" diffuse=\"0 0 0\" specular=\"0 0 0\"/>\n";
  x += "  </visual>\n";
  return x;
}
inline std::string mjcf_visual(const Scenario& sc) {
  return mjcf_visual(sc.plant.camera.image_size.value_or(kDefaultRenderedImageSize));
}

/// The rendered camera's light and the plain background behind the target plane (worldbody children).
inline std::string mjcf_light_and_background(const Scenario& sc) {
  std::string x;
  x += "    <!-- straight down, ambient + diffuse = 1: a face normal to Z_w shows its own colour -->\n";
  x += "    <light name=\"light\" directional=\"true\" pos=\"" + mjcf_vec3(0.3, 0.3, 2.0) +
       "\" dir=\"0 0 -1\" ambient=\"0.3 0.3 0.3\" diffuse=\"0.7 0.7 0.7\" specular=\"0 0 0\" castshadow=\"false\"/>\n";
  x += "    <!-- the plain background, 1 mm behind the target plane -->\n";
  x += "    <geom name=\"background\" type=\"box\" pos=\"" + mjcf_vec3(0.0, 0.0, -sc.plant.camera.depth - 0.001 - 0.005) +
       "\" size=\"5 5 0.005\" rgba=\"0.55 0.6 0.65 1\" contype=\"0\" conaffinity=\"0\"/>\n";
  return x;
}

/// The eye-in-hand camera at `pos` of its body, its axes `xyaxes` there, with the vertical field of
/// view of λ and camera.image_size: tan(fovy / 2) = (H / 2) / λ for square pixels.
inline std::string mjcf_camera(const std::string& indent, const std::string& pos, const std::string& xyaxes,
                               double focal_length, const std::array<double, 2>& image) {
  const double fovy = 2.0 * std::atan(0.5 * image[1] / focal_length) * 180.0 / std::numbers::pi;
  return indent + "<camera name=\"eye_in_hand\" pos=\"" + pos + "\" xyaxes=\"" + xyaxes + "\" fovy=\"" +
         format_exact(fovy) + "\"/>\n";
}
inline std::string mjcf_camera(const std::string& indent, const std::string& pos, const char* xyaxes,
                               const Scenario& sc) {
  return mjcf_camera(indent, pos, xyaxes, sc.plant.camera.focal_length,
                     sc.plant.camera.image_size.value_or(kDefaultRenderedImageSize));
}

/// The target: a mocap body with a disc whose face lies on the target plane, z_wo below the camera.
inline std::string mjcf_target(const Scenario& sc) {
  const Vec2 p_wo = sc.plant.target.position_at(0.0);
  const TargetAppearance& look = sc.vision.appearance;
  const std::string rgba =
      format_exact(look.colour[0]) + " " + format_exact(look.colour[1]) + " " + format_exact(look.colour[2]) + " 1";
  std::string x;
  x += "    <body name=\"target\" mocap=\"true\" pos=\"" +
       mjcf_vec3(p_wo[0], p_wo[1], -sc.plant.camera.depth - kTargetDiscHalfHeight) + "\">\n";
  x += "      <geom name=\"target\" type=\"cylinder\" size=\"" + format_exact(look.radius) + " " +
       format_exact(kTargetDiscHalfHeight) + "\" rgba=\"" + rgba + "\" contype=\"0\" conaffinity=\"0\"/>\n";
  x += "    </body>\n";
  return x;
}

}  // namespace visforce::mujoco_detail
