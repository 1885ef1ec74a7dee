#include "visforce/vision/rendered_camera.hpp"

namespace visforce {

RenderedCamera::RenderedCamera(const Scenario& sc, GlBackend backend)
    : renderer_(sc, backend),
      detector_(
          [&] {
            CameraParameters c = sc.plant.camera;
            if (!c.image_size) c.image_size = kDefaultRenderedImageSize;
            return c;
          }(),
          sc.vision.appearance, sc.vision.assumed()) {}

FrameCapture RenderedCamera::capture(std::uint64_t, double, const Eigen::Ref<const Eigen::VectorXd>& q, const Vec2& p_wo,
                                     const Vec2&) noexcept {
  last_ = &renderer_.render(q, p_wo);
  return detector_.detect(*last_);
}

}  // namespace visforce
