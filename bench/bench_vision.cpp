// Speed of the target detector alone (issue 13, section 5: ≤ 1 ms a frame at 640 × 480): one
// detect() on a synthetic frame (tests/vision/synthetic_disc.hpp) with the target of the default
// geometry, a disc of radius 20 px (λ = 1000 px at z_wo = 0.5 m, radius 0.01 m), half that in the
// 320 × 240 frame whose focal length is halved too; pinhole and through a lens. The benchmarks of
// the rendered camera (render + read-back + detect, EGL and OSMesa) belong with the renderer,
// in bench/bench_render.cpp, as BM_render_*.
#include <benchmark/benchmark.h>

#include <array>

#include "vision/synthetic_disc.hpp"
#include "visforce/vision/target_detector.hpp"

namespace {

using namespace visforce;

void detect(benchmark::State& state, int width, int height, const LensDistortion& lens) {
  synthetic::Scene scene;
  scene.width = width;
  scene.height = height;
  scene.focal_length = 1000.0 * width / 640;
  synthetic::Frame frame(scene);
  const double r = 20.0 * width / 640;
  frame.add({0.37 * width, 0.61 * height, r});
  const RgbImage image = frame.image();
  CameraParameters camera;
  camera.focal_length = scene.focal_length;
  camera.image_size = std::array<double, 2>{static_cast<double>(width), static_cast<double>(height)};
  TargetDetector detector(camera, TargetAppearance{}, lens);
  if (!detector.detect(image).found) state.SkipWithError("the target was not found");
  for (auto _ : state) {
    FrameCapture c = detector.detect(image);
    benchmark::DoNotOptimize(c);
  }
}

void BM_detect_320x240(benchmark::State& state) { detect(state, 320, 240, {}); }
void BM_detect_640x480(benchmark::State& state) { detect(state, 640, 480, {}); }
void BM_detect_640x480_lens(benchmark::State& state) { detect(state, 640, 480, {-0.25, 0.08, 0.002, -0.001, 0}); }
BENCHMARK(BM_detect_320x240)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_detect_640x480)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_detect_640x480_lens)->Unit(benchmark::kMicrosecond);

}  // namespace
