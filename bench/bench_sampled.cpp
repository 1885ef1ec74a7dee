// Speed of the sampled-data loop (issue 10, section 3): paper_l2_gain_a with a 1 kHz controller
// and a 30 Hz camera 33 ms late, simulation only (5,150 restarts of the integrator over 5 s); the
// continuous loop for reference; and one controller tick with its frame captures.
#include <benchmark/benchmark.h>

#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace {

using namespace visforce;

Scenario paper_l2_gain_a() { return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml"); }

SensingOptions camera_30hz() {
  SensingOptions o;
  o.control_rate = 1000;
  o.camera.rate = 30;
  o.camera.latency = 0.033;
  return o;
}

void BM_GainASampledSimulate(benchmark::State& state) {
  const Scenario sc = paper_l2_gain_a();
  const ClosedLoop loop = make_closed_loop(sc);
  const SensingOptions o = camera_30hz();
  for (auto _ : state) {
    SimulationResult r = simulate_sampled(loop, initial_state(sc), sc.simulation, o);
    benchmark::DoNotOptimize(r.samples.data());
  }
}
BENCHMARK(BM_GainASampledSimulate)->Unit(benchmark::kMillisecond);

void BM_GainAContinuousSimulate(benchmark::State& state) {
  const Scenario sc = paper_l2_gain_a();
  const ClosedLoop loop = make_closed_loop(sc);
  for (auto _ : state) {
    SimulationResult r = simulate(loop, initial_state(sc), sc.simulation);
    benchmark::DoNotOptimize(r.samples.data());
  }
}
BENCHMARK(BM_GainAContinuousSimulate)->Unit(benchmark::kMillisecond);

// One tick at 1 kHz with the camera's captures due before it; reset once the frames reserved for
// the 5 s run are used up.
void BM_SampledControllerTick(benchmark::State& state) {
  const Scenario sc = paper_l2_gain_a();
  SensingOptions o = camera_30hz();
  o.camera.noise = 0.5;
  o.force_sensor.noise = 0.1;
  o.force_sensor.cutoff = 50;
  SampledController c(PassivityController(sc.controller), o, sc.simulation.duration);
  const Vec2 q(1.55, -1.5), dq(0.05, -0.1), F(18.5, 0.0), f(12.0, -30.0);
  for (auto _ : state) {
    if (c.next_tick() > 5000) c.reset();
    while (c.capture_time(c.next_frame()) <= c.tick_time(c.next_tick()) + kScheduleTolerance) c.capture(f, 0.05);
    benchmark::DoNotOptimize(c.tick(q, dq, F).tau);
  }
}
BENCHMARK(BM_SampledControllerTick);

}  // namespace
