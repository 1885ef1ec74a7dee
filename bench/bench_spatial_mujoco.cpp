// The three-dimensional loop of scenarios/panda_wall.yaml for 5 s on both plants (docs/three-d.md,
// "On MuJoCo"): on MuJoCo, one SpatialController update and one mj_step every 0.1 ms (50,000 of
// each), and on the analytic plant with the scenario's dopri5 at rtol 1e-9.
#include <benchmark/benchmark.h>

#include "visforce/io/spatial_scenario_file.hpp"
#include "visforce/mujoco/mujoco_spatial_plant.hpp"

namespace {

using namespace visforce;

SpatialScenario panda_wall(SimulationPlant plant) {
  SpatialScenario sc = load_spatial_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/panda_wall.yaml", {});
  sc.simulation.duration = 5.0;
  sc.plant_kind = plant;
  return sc;
}

void BM_SpatialMujocoRun5sPanda(benchmark::State& state) {
  const SpatialScenario sc = panda_wall(SimulationPlant::mujoco);
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  MujocoSpatialModel plant(sc);
  for (auto _ : state) benchmark::DoNotOptimize(simulate_mujoco(sc, plant, loop).steps);
}
BENCHMARK(BM_SpatialMujocoRun5sPanda)->Unit(benchmark::kMillisecond);

void BM_SpatialAnalyticRun5sPanda(benchmark::State& state) {
  const SpatialScenario sc = panda_wall(SimulationPlant::analytic);
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  for (auto _ : state) benchmark::DoNotOptimize(simulate(sc, loop).steps);
}
BENCHMARK(BM_SpatialAnalyticRun5sPanda)->Unit(benchmark::kMillisecond);

}  // namespace
