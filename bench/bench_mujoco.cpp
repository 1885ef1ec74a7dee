// Speed of the MuJoCo plant: one step of the closed loop on MuJoCo (the measurement, one update of
// the same PassivityController, mj_step, and the mj_forward that gives the next measurement's
// contact), next to BM_Rk4Step of bench_closed_loop.cpp at the same state.
#include <benchmark/benchmark.h>

#include <mujoco/mujoco.h>

#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using namespace visforce;

void BM_MujocoStep(benchmark::State& state) {
  const Scenario sc =
      load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_stability.yaml", {"simulation.plant=mujoco"});
  MujocoModel plant(sc);
  const PassivityController controller(sc.controller);
  const Camera camera(sc.plant.camera);
  mjModel* m = plant.model();
  mjData* d = plant.data();
  // The state of BM_Rk4Step, pressed 1 cm into the wall so that the contact is active.
  const Vec2 q0(1.6, -1.7), dq0(0.4, -0.8);
  ControllerOutput out;
  for (auto _ : state) {
    plant.set_state(q0, dq0);
    mj_forward(m, d);
    const Vec2 p = plant.end_effector();
    const Measurement meas{0.5, plant.q(), plant.dq(), plant.contact_force(),
                           camera.image(plant.end_effector_angle(), p, sc.plant.target.position_at(0.5))};
    controller.update(meas, out);
    d->ctrl[0] = out.tau[0];
    d->ctrl[1] = out.tau[1];
    mj_step(m, d);
    benchmark::DoNotOptimize(d->qpos[0]);
  }
}
BENCHMARK(BM_MujocoStep);

// mj_step alone, for the share of MuJoCo's pipeline in BM_MujocoStep.
void BM_MujocoStepOnly(benchmark::State& state) {
  const Scenario sc =
      load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_stability.yaml", {"simulation.plant=mujoco"});
  MujocoModel plant(sc);
  mjModel* m = plant.model();
  mjData* d = plant.data();
  for (auto _ : state) {
    plant.set_state(Vec2(1.6, -1.7), Vec2(0.4, -0.8));
    mj_step(m, d);
    benchmark::DoNotOptimize(d->qpos[0]);
  }
}
BENCHMARK(BM_MujocoStepOnly);

}  // namespace
