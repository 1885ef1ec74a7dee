#include "visforce/run/run_spatial.hpp"

#include "visforce/io/spatial_output.hpp"
#include "visforce/run/availability.hpp"
#if VISFORCE_HAS_MUJOCO
#include "visforce/mujoco/mujoco_spatial_plant.hpp"
#endif

namespace visforce {

SpatialRunResult run_spatial_scenario(const SpatialScenario& sc, const SpatialClosedLoop& loop) {
  SpatialRunResult out;
  if (sc.plant_kind == SimulationPlant::mujoco) {
    require_mujoco_layer("simulation.plant = mujoco", "the three-dimensional loop's MuJoCo plant");
#if VISFORCE_HAS_MUJOCO
    MujocoSpatialRun run = run_on_mujoco(sc, loop);
    out.simulation = std::move(run.result);
    out.analytic = std::move(run.analytic);
    out.summary = std::move(run.summary);
#endif
    return out;
  }
  out.simulation = simulate(sc, loop);
  out.summary = spatial_run_summary(sc, loop, out.simulation);
  return out;
}

}  // namespace visforce
