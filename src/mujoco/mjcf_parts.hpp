#pragma once
// The MJCF pieces every plant's model shares, whatever the arm: the contact parameters, the options,
// the wall plane, the tip sphere and the target's mocap body (src/mujoco/mjcf.cpp writes the two-link
// arm around them, src/mujoco/chain_mjcf.cpp a URDF arm).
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
inline std::string mjcf_option(const Scenario& sc, double gx, double gy, double gz) {
  const char* integrator = sc.mujoco.integrator == MujocoIntegrator::rk4 ? "RK4" : "Euler";
  return "  <option timestep=\"" + format_exact(sc.mujoco.timestep) + "\" integrator=\"" + integrator + "\" gravity=\"" +
         mjcf_vec3(gx, gy, gz) + "\" solver=\"Newton\" iterations=\"100\" tolerance=\"1e-12\"/>\n";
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
