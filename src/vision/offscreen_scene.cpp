#include "vision/offscreen_scene.hpp"

#include <cstring>
#include <string>

namespace visforce::vision_detail {

std::mutex& gl_setup_mutex() {
  static std::mutex m;
  return m;
}

OffscreenScene::OffscreenScene() {
  mjv_defaultScene(&scene);
  mjr_defaultContext(&context);
  mjv_defaultOption(&option);
  mjv_defaultCamera(&camera);
}

OffscreenScene::~OffscreenScene() {
  const std::lock_guard<std::mutex> lock(gl_setup_mutex());
  if (gl) gl->make_current();
  if (has_context) mjr_freeContext(&context);
  if (has_scene) mjv_freeScene(&scene);
  if (d) mj_deleteData(d);
  if (m) mj_deleteModel(m);
}

void OffscreenScene::make(int width, int height, int max_geoms, bool skybox, GlBackend backend) {
  mjv_makeScene(m, &scene, max_geoms);
  has_scene = true;
  scene.flags[mjRND_SHADOW] = 0;
  scene.flags[mjRND_REFLECTION] = 0;
  scene.flags[mjRND_SKYBOX] = skybox ? 1 : 0;
  scene.flags[mjRND_FOG] = 0;
  scene.flags[mjRND_HAZE] = 0;
  mjr_makeContext(m, &context, mjFONTSCALE_100);
  has_context = true;
  if (context.offWidth < width || context.offHeight < height) {
    throw RenderingUnavailable("MuJoCo's offscreen buffer is " + std::to_string(context.offWidth) + " x " +
                               std::to_string(context.offHeight) + ", not the " + std::to_string(width) + " x " +
                               std::to_string(height) + " the picture needs");
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &context);
  if (context.currentBuffer != mjFB_OFFSCREEN) {
    throw RenderingUnavailable("MuJoCo could not select its offscreen framebuffer on the " +
                               std::string(to_string(backend)) + " context (" + gl->renderer() + ")");
  }
  readback.assign(static_cast<std::size_t>(width) * height * 3, 0);
}

void OffscreenScene::render(int width, int height, std::uint8_t* out) noexcept {
  mjv_updateScene(m, d, &option, nullptr, &camera, mjCAT_ALL, &scene);
  const mjrRect viewport{0, 0, width, height};
  mjr_setBuffer(mjFB_OFFSCREEN, &context);
  mjr_render(viewport, &scene, &context);
  mjr_readPixels(readback.data(), nullptr, viewport, &context);
  // GL's rows start at the bottom; the pixel convention's at the top.
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  for (int v = 0; v < height; ++v) {
    std::memcpy(out + static_cast<std::size_t>(v) * row, readback.data() + static_cast<std::size_t>(height - 1 - v) * row, row);
  }
}

}  // namespace visforce::vision_detail
