// Speed of the estimated loop (docs/observer.md): one observer update and one prediction, and
// camera_30hz's run (1 kHz controller, 30 Hz camera 33 ms late) with the estimated loop and the
// predicted image, to set beside BM_GainASampledSimulate (bench_sampled.cpp).
#include <benchmark/benchmark.h>

#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace {

using namespace visforce;

void BM_ObserverUpdate(benchmark::State& state) {
  ObserverParameters p;
  p.model = state.range(0) ? MotionModel::ca : MotionModel::cv;
  TargetObserver obs(p, 5e-5);
  double t = 0;
  for (auto _ : state) {
    t += 1 / 30.0;
    obs.update(t, Vec2(0.3, 0.3 + 0.05 * t));
    benchmark::DoNotOptimize(obs.covariance().data());
  }
}
BENCHMARK(BM_ObserverUpdate)->Arg(0)->Arg(1)->ArgName("ca");

void BM_ObserverPredict(benchmark::State& state) {
  ObserverParameters p;
  p.model = MotionModel::ca;
  TargetObserver obs(p, 5e-5);
  obs.update(0.0, Vec2(0.3, 0.3));
  obs.update(1 / 30.0, Vec2(0.3, 0.301));
  double t = 1 / 30.0;
  for (auto _ : state) {
    t += 1e-6;
    benchmark::DoNotOptimize(obs.predict(t).velocity);
  }
}
BENCHMARK(BM_ObserverPredict);

void BM_ObserverScenarioSimulate(benchmark::State& state) {
  const Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/observer_30hz.yaml");
  const ClosedLoop loop = make_closed_loop(sc);
  for (auto _ : state) {
    SimulationResult r = simulate(sc, loop);
    benchmark::DoNotOptimize(r.samples.data());
  }
}
BENCHMARK(BM_ObserverScenarioSimulate)->Unit(benchmark::kMillisecond);

}  // namespace
