#pragma once
// camera.source: rendered. Each frame is rendered from the true state at t_j (SceneRenderer) and
// the target found in its pixels (TargetDetector); the sampled loop takes it from there.
#include <memory>

#include "visforce/sim/frame_source.hpp"
#include "visforce/sim/scenario.hpp"
#include "visforce/vision/scene_renderer.hpp"
#include "visforce/vision/target_detector.hpp"

namespace visforce {

class RenderedCamera final : public FrameSource {
 public:
  /// Throws RenderingUnavailable when no GL context can be made.
  explicit RenderedCamera(const Scenario& scenario, GlBackend backend = gl_backend_from_environment());

  FrameCapture capture(std::uint64_t j, double t, const Eigen::Ref<const Eigen::VectorXd>& q, const Vec2& p_wo,
                       const Vec2& f_model) noexcept override;

  SceneRenderer& renderer() { return renderer_; }
  /// The last frame rendered.
  const RgbImage& last_image() const { return *last_; }

 private:
  SceneRenderer renderer_;
  TargetDetector detector_;
  const RgbImage* last_ = nullptr;
};

}  // namespace visforce
