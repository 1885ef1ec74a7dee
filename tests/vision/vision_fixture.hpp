#pragma once
// What the rendered-camera tests share: paper_l2_gain_a's scene at the default rendered image
// size, and a pose that puts the target where the model's image of it is a given f.
#include <cmath>

#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce::vision_test {

inline Scenario scenario() {
  Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml");
  sc.plant.camera.image_size = kDefaultRenderedImageSize;
  return sc;
}

struct Pose {
  Vec2 q, p_wo, f;
};

/// The target placed where the model's image (4) of it is f at joint angles q; `f` of the result
/// is the model's image itself (f to rounding).
inline Pose pose(const Scenario& sc, const Vec2& q, const Vec2& f) {
  const TwoLinkArm arm(sc.plant.arm);
  const Camera camera(sc.plant.camera);
  const Vec2 p_wc = arm.end_effector(q);
  const Vec2 p_wo = p_wc + rotation(q[0] + q[1]) * f / camera.scale();
  return {q, p_wo, camera.image(q[0] + q[1], p_wc, p_wo)};
}

/// The same scenario on models/two_link.urdf (arm.urdf), the closed-form arm's twin: its joint
/// gains, initial state, weights and torque limits are the scenario's two.
inline Scenario on_two_link_urdf(Scenario sc) {
  UrdfArm u;
  u.robot = RobotDescription{VISFORCE_SOURCE_DIR "/models/two_link.urdf", "base_link", "link2", "tool",
                             "camera_optical", Eigen::Vector3d(0, -sc.plant.arm.gravity, 0)};
  u.dof = 2;
  u.K_xi = sc.controller.K_xi;
  u.K_p = sc.controller.K_p;
  u.q0 = sc.q0;
  u.dq0 = sc.dq0;
  u.eps_xi = sc.weights.eps_xi;
  u.torque_limit = sc.sensing ? Eigen::VectorXd(sc.sensing->torque_limit) : Eigen::VectorXd::Constant(2, INFINITY);
  // The reader's region for its continuous joints (summary.json's resolved scenario lists it).
  u.region_lower = Eigen::VectorXd::Constant(2, -M_PI);
  u.region_upper = Eigen::VectorXd::Constant(2, M_PI);
  sc.urdf_arm = std::move(u);
  return sc;
}

}  // namespace visforce::vision_test
