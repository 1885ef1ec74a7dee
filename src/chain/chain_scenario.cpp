#include "visforce/chain/chain_scenario.hpp"

#include <stdexcept>
#include <string>

namespace visforce {

ChainClosedLoop make_chain_loop(const Scenario& sc, const PlanarChain& arm) {
  if (arm.dof() != 2) {
    throw std::invalid_argument("arm: the scenario's gains and initial state are for 2 joints, the URDF chain has " +
                                std::to_string(arm.dof()));
  }
  const ControllerParameters& c = sc.controller;
  const ChainControllerParameters cp{c.k_ex,     c.camera,         c.desired_force,
                                     c.desired_image, Eigen::VectorXd(c.K_xi), Eigen::VectorXd(c.K_p),
                                     c.K_Fc,     c.target_velocity, c.target};
  const ChainPlantParameters pp{sc.plant.camera, sc.plant.wall, sc.plant.target, sc.plant.disturbance};
  return ChainClosedLoop(arm, pp, ChainController(arm, cp),
                         ChainOutputWeights{Eigen::VectorXd(sc.weights.eps_xi), sc.weights.eps_s});
}

ChainState chain_initial_state(const Scenario& sc, const ChainClosedLoop& loop) {
  return loop.initial_state(Eigen::VectorXd(sc.q0), Eigen::VectorXd(sc.dq0));
}

}  // namespace visforce
