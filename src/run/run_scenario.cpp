#include "visforce/run/run_scenario.hpp"

#include <utility>

#include "visforce/io/output.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace visforce {

RunResult run_scenario(const Scenario& sc) {
  RunResult out;
  switch (sc.plant_kind) {
    case SimulationPlant::mujoco: {
      MujocoRun run = run_on_mujoco(sc);
      out.simulation = std::move(run.result);
      out.summary = std::move(run.summary);
      out.analytic = std::move(run.analytic);
      return out;
    }
    case SimulationPlant::analytic:
      break;
  }
  const ClosedLoop loop = make_closed_loop(sc);
  out.simulation = simulate(sc, loop);
  out.summary = run_summary(sc, loop, out.simulation);
  return out;
}

}  // namespace visforce
