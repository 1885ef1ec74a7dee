// The three-dimensional loop on the Panda (the spatial layer, docs/three-d.md): the task's evaluation
// (s, J_y, J̇_y), one controller update, one closed-loop right-hand side, and a 5 s run at the
// tests' table (tests/spatial/spatial_fixtures.hpp), with dopri5 at the default tolerances,
// continuous and sampled (a 1 kHz controller, a 30 Hz camera with 33 ms of latency).
#include <benchmark/benchmark.h>

#include "spatial/spatial_fixtures.hpp"
#include "visforce/spatial/spatial_sampled_controller.hpp"
#include "visforce/spatial/spatial_sampled_simulation.hpp"

namespace {

using namespace visforce;

Eigen::VectorXd rates() { return (Eigen::VectorXd(7) << 0.1, -0.2, 0.05, 0.3, -0.1, 0.2, -0.4).finished(); }

void BM_SpatialTaskEvaluatePanda(benchmark::State& state) {
  const WallTask task(test::panda_urdf(), test::table());
  WallTaskData d = task.make_data();
  const Eigen::VectorXd dq = rates();
  for (auto _ : state) {
    task.evaluate(test::ready(), dq, task.parameters().target_plane.point, d);
    benchmark::DoNotOptimize(d.dJ_y.data());
  }
}
BENCHMARK(BM_SpatialTaskEvaluatePanda);

void BM_SpatialControllerUpdatePanda(benchmark::State& state) {
  const SpatialController c(WallTask(test::panda_urdf(), test::table()), test::gains(TargetVelocity::known));
  SpatialControllerOutput out = c.make_output();
  const Eigen::VectorXd dq = rates();
  const Eigen::Vector3d F = 7.0 * c.task().parameters().wall.normal;
  for (auto _ : state) {
    c.update(test::ready(), dq, c.task().parameters().target_plane.point, Eigen::Vector2d(0.01, 0.0), F, out);
    benchmark::DoNotOptimize(out.tau.data());
  }
}
BENCHMARK(BM_SpatialControllerUpdatePanda);

void BM_SpatialClosedLoopRhsPanda(benchmark::State& state) {
  const SpatialClosedLoop l = test::loop(TargetVelocity::known, test::moving());
  SpatialLoopWorkspace w = l.make_workspace();
  const SpatialState x = l.initial_state(test::ready(), rates());
  SpatialState dxdt(x.size());
  for (auto _ : state) {
    l.rhs(x, dxdt, 0.7, w);
    benchmark::DoNotOptimize(dxdt.data());
  }
}
BENCHMARK(BM_SpatialClosedLoopRhsPanda);

void BM_SpatialSimulate5sPanda(benchmark::State& state) {
  const SpatialClosedLoop l = test::loop(TargetVelocity::known, test::moving());
  const SpatialState x0 = l.initial_state(test::ready(), Eigen::VectorXd::Zero(7));
  for (auto _ : state) benchmark::DoNotOptimize(simulate(l, x0, test::options(5.0)).samples.size());
}
BENCHMARK(BM_SpatialSimulate5sPanda)->Unit(benchmark::kMillisecond);

SensingOptions panda_sensing() {
  SensingOptions o;
  o.control_rate = 1000;
  o.camera.rate = 30;
  o.camera.latency = 0.033;
  return o;
}

// One tick of the sampled controller: the force reading, the frame in use, the law and the clip.
void BM_SpatialSampledTickPanda(benchmark::State& state) {
  const SpatialClosedLoop l = test::loop(TargetVelocity::known, test::moving());
  SpatialSampledController c(l.controller(), panda_sensing(), Eigen::VectorXd::Constant(7, 87.0), 1e3);
  const Eigen::VectorXd dq = rates();
  const Eigen::Vector3d F = 7.0 * l.plant().parameters().wall.normal;
  c.capture(Eigen::Vector2d(10.0, -4.0), test::ready());
  // Ticks keep nothing per tick: frame 0 stays the one in use.
  for (auto _ : state) benchmark::DoNotOptimize(c.tick(test::ready(), dq, F, Eigen::Vector2d(0.01, 0.0)).tau.data());
}
BENCHMARK(BM_SpatialSampledTickPanda);

void BM_SpatialSampled5sPanda1kHz(benchmark::State& state) {
  const SpatialClosedLoop l = test::loop(TargetVelocity::known, test::moving());
  const SpatialState x0 = l.initial_state(test::ready(), Eigen::VectorXd::Zero(7));
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(7, INFINITY);
  for (auto _ : state) {
    benchmark::DoNotOptimize(simulate_sampled(l, x0, test::options(5.0), panda_sensing(), limit).samples.size());
  }
}
BENCHMARK(BM_SpatialSampled5sPanda1kHz)->Unit(benchmark::kMillisecond);

}  // namespace
