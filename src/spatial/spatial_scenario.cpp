#include "visforce/spatial/spatial_scenario.hpp"

#include "visforce/spatial/spatial_sampled_simulation.hpp"

namespace visforce {

SpatialClosedLoop make_spatial_loop(const SpatialScenario& scenario) {
  const RobotModel arm = RobotModel::from_urdf(scenario.robot);
  return SpatialClosedLoop(WallTask(arm, scenario.task), scenario.plant,
                           SpatialController(WallTask(arm, scenario.task), scenario.controller), scenario.weights);
}

SpatialState spatial_initial_state(const SpatialScenario& scenario, const SpatialClosedLoop& loop) {
  return loop.initial_state(scenario.q0, scenario.dq0);
}

SpatialSimulationResult simulate(const SpatialScenario& scenario, const SpatialClosedLoop& loop) {
  const SpatialState x0 = spatial_initial_state(scenario, loop);
  if (scenario.sensing) return simulate_sampled(loop, x0, scenario.simulation, *scenario.sensing, scenario.torque_limit);
  return simulate(loop, x0, scenario.simulation);
}

}  // namespace visforce
