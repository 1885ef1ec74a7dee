#pragma once
// One MuJoCo model rendered offscreen, as both renderers hold it: its GL context, model, data,
// scene, options, camera and mjr context. They are made and freed under one process-wide lock:
// MuJoCo's GL loader (run by mjr_makeContext) keeps its state in globals, and contexts made or freed
// on two threads at once (a sweep's runs) corrupted its heap ("double free", seen under ASan).
// Rendering on a context of one's own needs no lock. Its table of GL entry points, which every
// frame calls through, is filled once per process by the first context (MuJoCo 2.2.2: 506
// eglGetProcAddress calls for the first mjr_makeContext, none for later ones), so later contexts
// made under this lock do not rewrite it while other threads render.
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include <mujoco/mujoco.h>

#include "visforce/vision/gl_context.hpp"
#include "visforce/vision/image.hpp"

namespace visforce::vision_detail {

std::mutex& gl_setup_mutex();

struct OffscreenScene {
  std::unique_ptr<GlContext> gl;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext context;
  std::vector<unsigned char> readback;  // MuJoCo's rows, from the bottom
  bool has_scene = false, has_context = false;

  /// MuJoCo's defaults for the scene, the context, the options and the camera.
  OffscreenScene();
  /// Frees the contexts under the lock, then the data and the model.
  ~OffscreenScene();
  OffscreenScene(const OffscreenScene&) = delete;
  OffscreenScene& operator=(const OffscreenScene&) = delete;

  /// With the lock held and m compiled: the scene of up to max_geoms geoms without shadows,
  /// reflections, fog or haze (the sky only with `skybox`), the mjr context, its offscreen buffer
  /// selected. Throws RenderingUnavailable when that buffer is smaller than width × height or cannot
  /// be selected.
  void make(int width, int height, int max_geoms, bool skybox, GlBackend backend);
  /// The scene as m and d pose it, seen by `camera`, rendered into width × height and read back
  /// into `out` (width · height · 3 bytes) with rows from the top. Allocates nothing.
  void render(int width, int height, std::uint8_t* out) noexcept;
};

}  // namespace visforce::vision_detail
