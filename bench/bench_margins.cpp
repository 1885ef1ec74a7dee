// Speed of the margins (issue 11, section 6): one monodromy of camera_30hz (Gain A, 1 kHz, 30 Hz,
// 33 ms: a 0.1 s period of 100 ticks) from its linearisation, the linearisation itself, and the
// whole of `visforce margins` (the margins and a 24 × 16 map) without its files.
#include <benchmark/benchmark.h>

#include "visforce/analysis/margins.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using namespace visforce;

Scenario camera_30hz() { return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/camera_30hz.yaml"); }

void BM_Monodromy(benchmark::State& state) {
  const Scenario sc = camera_30hz();
  const SampledLinearisation lin = linearise_sampled_loop(sc);
  for (auto _ : state) benchmark::DoNotOptimize(monodromy(lin, *sc.sensing).rho);
}
BENCHMARK(BM_Monodromy)->Unit(benchmark::kMillisecond);

void BM_Linearise(benchmark::State& state) {
  const Scenario sc = camera_30hz();
  for (auto _ : state) benchmark::DoNotOptimize(linearise_sampled_loop(sc).A(0, 0));
}
BENCHMARK(BM_Linearise)->Unit(benchmark::kMillisecond);

void BM_MarginsCommand(benchmark::State& state) {
  const Scenario sc = camera_30hz();
  for (auto _ : state) benchmark::DoNotOptimize(margins(sc).map.rho.data());
}
BENCHMARK(BM_MarginsCommand)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
