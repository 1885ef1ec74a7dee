#pragma once
// camera.source: rendered in three dimensions (docs/three-d.md, "The rendered camera"): each frame is
// the flange camera's picture (SpatialSceneRenderer's eye-in-hand view) of the true state at t_j, and
// the target disc is found in its pixels (TargetDetector); the sampled loop takes it from there.
#include <filesystem>
#include <vector>

#include "visforce/sim/frame_source.hpp"
#include "visforce/spatial/spatial_scenario.hpp"
#include "visforce/vision/spatial_scene_renderer.hpp"
#include "visforce/vision/target_detector.hpp"

namespace visforce {

/// The disc of the three-dimensional scene (its MJCF's): `radius` (target.appearance.radius) and red.
TargetAppearance spatial_target_appearance(double radius);

class SpatialRenderedCamera final : public FrameSource {
 public:
  /// At the scenario's camera.image_size and λ. Throws RenderingUnavailable when no GL context can
  /// be made.
  explicit SpatialRenderedCamera(const SpatialScenario& scenario, GlBackend backend = gl_backend_from_environment());

  /// Frame j from the joint angles q and the target's plane coordinates p_wo: rendered, the disc
  /// found, f in the task's convention (u − c_u, v − c_v), v down along the optical frame's y.
  FrameCapture capture(std::uint64_t j, double t, const Eigen::Ref<const Eigen::VectorXd>& q, const Vec2& p_wo,
                       const Vec2& f_model) noexcept override;

  SpatialSceneRenderer& renderer() { return renderer_; }
  const RgbImage& last_image() const { return *last_; }

 private:
  WallTaskParameters task_;
  SpatialSceneRenderer renderer_;
  TargetDetector detector_;
  const RgbImage* last_ = nullptr;
};

/// What a user sees of a three-dimensional rendered run: each frame re-rendered from its record (the
/// pose at capture), the detected centroid crossed and "t = … s" (with "target lost") drawn on it,
/// encoded into camera.mp4 and camera.gif in `dir`, and with save_frames camera/frame_NNNN.png; every
/// file under a temporary name until complete. Throws FfmpegUnavailable without ffmpeg,
/// std::invalid_argument without frames or `sensing`.
void write_spatial_camera_video(const SpatialScenario& scenario, const std::vector<ChainCameraFrameRecord>& frames,
                                const std::filesystem::path& dir, bool save_frames);

}  // namespace visforce
