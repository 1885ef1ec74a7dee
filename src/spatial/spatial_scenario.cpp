#include "visforce/spatial/spatial_scenario.hpp"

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
  return simulate(loop, spatial_initial_state(scenario, loop), scenario.simulation);
}

}  // namespace visforce
