// Speed of the rendered camera (docs/vision.md): one frame rendered by MuJoCo's offscreen renderer
// and read back (BM_Render), and with the detector (BM_RenderDetect), at 320 x 240 and 640 x 480,
// on the headless context VISFORCE_GL names (a process renders with one: `make bench` runs these
// once with each). The frames per second are 1 / the time.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "visforce/core/arm.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/vision/rendered_camera.hpp"

namespace {

using namespace visforce;

Scenario scenario(int width) {
  Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml");
  sc.plant.camera.image_size = std::array<double, 2>{static_cast<double>(width), width * 0.75};
  return sc;
}

// A pose that changes every frame, so that nothing is cached: the arm sweeps a little and the
// target stays in view.
struct Sweep {
  const Scenario& sc;
  TwoLinkArm arm{sc.plant.arm};
  int i = 0;
  void next(Vec2& q, Vec2& p_wo) {
    ++i;
    q = sc.q0 + Vec2(0.01 * std::sin(0.1 * i), 0.02 * std::cos(0.1 * i));
    p_wo = arm.end_effector(q) + Vec2(0.02 * std::sin(0.07 * i), 0.02 * std::cos(0.05 * i));
  }
};


void BM_Render(benchmark::State& state) {
  const Scenario sc = scenario(static_cast<int>(state.range(0)));
  SceneRenderer renderer(sc);
  Sweep sweep{sc};
  Vec2 q, p;
  for (auto _ : state) {
    sweep.next(q, p);
    benchmark::DoNotOptimize(renderer.render(q, p).data.data());
  }
  state.SetLabel(std::string(to_string(renderer.context().backend())) + ", " + renderer.context().renderer());
}
BENCHMARK(BM_Render)->Arg(320)->Arg(640)->ArgName("width")->Unit(benchmark::kMillisecond);

void BM_RenderDetect(benchmark::State& state) {
  const Scenario sc = scenario(static_cast<int>(state.range(0)));
  RenderedCamera camera(sc);
  state.SetLabel(to_string(gl_backend_from_environment()));
  Sweep sweep{sc};
  Vec2 q, p;
  for (auto _ : state) {
    sweep.next(q, p);
    benchmark::DoNotOptimize(camera.capture(0, 0.0, q, p, Vec2::Zero()).f);
  }
}
BENCHMARK(BM_RenderDetect)->Arg(320)->Arg(640)->ArgName("width")->Unit(benchmark::kMillisecond);

}  // namespace
