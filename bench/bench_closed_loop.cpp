// Speed of the hot path: one controller update, one closed-loop right-hand side, one RK4 step,
// and a whole paper_stability run (simulation only, with the output files' text, and run_scenario,
// the call visforce.run of the Python package makes: bench/python/bench_run.py compares the two).
#include <benchmark/benchmark.h>

#include <boost/numeric/odeint.hpp>

#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/run/run_scenario.hpp"

namespace {

using namespace visforce;

Scenario paper_stability() { return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_stability.yaml"); }

// A state in the middle of the paper_stability transient, so that no term is trivially zero.
LoopState mid_transient_state() { return {1.6, -1.7, 0.4, -0.8, 0.0, 0.0, 0.0}; }

void BM_ControllerUpdate(benchmark::State& state) {
  const Scenario sc = paper_stability();
  const PassivityController controller(sc.controller);
  Measurement m{0.5, Vec2(1.6, -1.7), Vec2(0.4, -0.8), Vec2(3.0, 0.0), Vec2(12.0, -250.0)};
  ControllerOutput out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m);
    controller.update(m, out);
    benchmark::DoNotOptimize(out.tau);
  }
}
BENCHMARK(BM_ControllerUpdate);

void BM_ClosedLoopRhs(benchmark::State& state) {
  const Scenario sc = paper_stability();
  const ClosedLoop loop = make_closed_loop(sc);
  LoopState x = mid_transient_state(), dx{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    loop(x, dx, 0.5);
    benchmark::DoNotOptimize(dx);
  }
}
BENCHMARK(BM_ClosedLoopRhs);

void BM_Rk4Step(benchmark::State& state) {
  const Scenario sc = paper_stability();
  const ClosedLoop loop = make_closed_loop(sc);
  boost::numeric::odeint::runge_kutta4<LoopState> stepper;
  const LoopState x0 = mid_transient_state();
  LoopState x = x0;
  for (auto _ : state) {
    x = x0;
    stepper.do_step(std::cref(loop), x, 0.5, 1e-4);
    benchmark::DoNotOptimize(x);
  }
}
BENCHMARK(BM_Rk4Step);

void BM_PaperStabilitySimulate(benchmark::State& state) {
  const Scenario sc = paper_stability();
  const ClosedLoop loop = make_closed_loop(sc);
  for (auto _ : state) {
    SimulationResult r = simulate(loop, initial_state(sc), sc.simulation);
    benchmark::DoNotOptimize(r.samples.data());
  }
}
BENCHMARK(BM_PaperStabilitySimulate)->Unit(benchmark::kMillisecond);

void BM_PaperStabilityRunWithOutput(benchmark::State& state) {
  const Scenario sc = paper_stability();
  const ClosedLoop loop = make_closed_loop(sc);
  for (auto _ : state) {
    SimulationResult r = simulate(loop, initial_state(sc), sc.simulation);
    std::string csv = trajectory_csv(r);
    std::string json = run_summary(sc, loop, r).dump(2);
    benchmark::DoNotOptimize(csv.data());
    benchmark::DoNotOptimize(json.data());
  }
}
BENCHMARK(BM_PaperStabilityRunWithOutput)->Unit(benchmark::kMillisecond);

void BM_PaperStabilityRunScenario(benchmark::State& state) {
  const Scenario sc = paper_stability();
  for (auto _ : state) {
    RunResult r = run_scenario(sc);
    benchmark::DoNotOptimize(r.simulation.samples.data());
  }
}
BENCHMARK(BM_PaperStabilityRunScenario)->Unit(benchmark::kMillisecond);

}  // namespace
