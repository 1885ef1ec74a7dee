#include "visforce/chain/chain_scenario.hpp"

#include <stdexcept>
#include <string>

#include "visforce/chain/chain_sampled_simulation.hpp"

namespace visforce {

ChainClosedLoop make_chain_loop(const Scenario& sc, const PlanarChain& arm, std::optional<TargetVelocity> target_velocity) {
  const UrdfArm* u = sc.urdf_arm ? &*sc.urdf_arm : nullptr;
  const int n = u ? u->dof : 2;
  if (arm.dof() != n) {
    throw std::invalid_argument("arm: the scenario's gains and initial state are for " + std::to_string(n) +
                                " joints, the URDF chain has " + std::to_string(arm.dof()));
  }
  const ControllerParameters& c = sc.controller;
  const ChainControllerParameters cp{c.k_ex,
                                     c.camera,
                                     c.desired_force,
                                     c.desired_image,
                                     u ? u->K_xi : Eigen::VectorXd(c.K_xi),
                                     u ? u->K_p : Eigen::VectorXd(c.K_p),
                                     c.K_Fc,
                                     target_velocity.value_or(c.target_velocity),
                                     c.target,
                                     c.image,
                                     c.observer};
  const ChainPlantParameters pp{sc.plant.camera, sc.plant.wall, sc.plant.target, sc.plant.disturbance};
  return ChainClosedLoop(arm, pp, ChainController(arm, cp),
                         ChainOutputWeights{u ? u->eps_xi : Eigen::VectorXd(sc.weights.eps_xi), sc.weights.eps_s});
}

ChainClosedLoop make_chain_loop(const Scenario& sc, std::optional<TargetVelocity> target_velocity) {
  if (!sc.urdf_arm) throw std::invalid_argument("arm: the scenario's arm is the closed-form two-link arm, not arm.urdf");
  return make_chain_loop(sc, PlanarChain(RobotModel::from_urdf(sc.urdf_arm->robot)), target_velocity);
}

ChainDissipationModel chain_dissipation_model(const Scenario& sc, TargetVelocity loop) {
  if (!sc.urdf_arm) throw std::invalid_argument("chain_dissipation_model: the scenario's arm is not arm.urdf");
  const UrdfArm& u = *sc.urdf_arm;
  const ControllerParameters& p = sc.controller;
  return ChainDissipationModel{u.K_xi, u.K_p, p.K_Fc, u.eps_xi, sc.weights.eps_s, p.k_ex, Camera(p.camera).scale(), loop};
}

ChainState chain_initial_state(const Scenario& sc, const ChainClosedLoop& loop) {
  if (sc.urdf_arm) return loop.initial_state(sc.urdf_arm->q0, sc.urdf_arm->dq0);
  return loop.initial_state(Eigen::VectorXd(sc.q0), Eigen::VectorXd(sc.dq0));
}

Scenario chain_at_equilibrium(const Scenario& in) {
  if (!in.urdf_arm) throw std::invalid_argument("chain_at_equilibrium: the scenario's arm is not arm.urdf");
  Scenario sc = in;
  const PlanarChain arm(RobotModel::from_urdf(sc.urdf_arm->robot));
  PlanarChainData d = arm.make_data();
  arm.kinematics(sc.urdf_arm->q0, d);
  sc.urdf_arm->dq0 = Eigen::VectorXd::Zero(sc.urdf_arm->dof);
  WallParameters& w = sc.plant.wall;
  w.rest_point = Vec2(d.p_tool[0] + sc.controller.desired_force / w.stiffness[0], d.p_tool[1]);
  // c_y = (λ/z_wo)(y_wo − y_c) = c_dy, with y_c the camera's.
  const double scale = sc.plant.camera.focal_length / sc.plant.camera.depth;
  sc.plant.target = TargetMotion{};
  sc.plant.target.position = Vec2(d.p_cam[0], d.p_cam[1] + sc.controller.desired_image / scale);
  sc.plant.disturbance = Disturbance{};
  sc.has_disturbance = false;
  sc.controller.k_ex = w.stiffness[0];
  sc.controller.target = sc.plant.target;
  return sc;
}

ChainSimulationResult simulate(const Scenario& sc, const ChainClosedLoop& loop, FrameSource* source) {
  const ChainState x0 = chain_initial_state(sc, loop);
  if (!sc.sensing) {
    if (loop.controller().parameters().target_velocity == TargetVelocity::estimated) {
      return simulate_observed(loop, x0, sc.simulation);
    }
    return simulate(loop, x0, sc.simulation);
  }
  const Eigen::VectorXd limit = sc.urdf_arm ? sc.urdf_arm->torque_limit : Eigen::VectorXd(sc.sensing->torque_limit);
  return simulate_sampled(loop, x0, sc.simulation, *sc.sensing, limit, source);
}

}  // namespace visforce
