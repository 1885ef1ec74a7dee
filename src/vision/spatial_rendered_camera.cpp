#include "visforce/vision/spatial_rendered_camera.hpp"

#include "visforce/vision/lens.hpp"

namespace visforce {
namespace {

CameraParameters detector_camera(const SpatialScenario& sc) {
  CameraParameters c;
  c.focal_length = sc.task.focal_length;
  c.depth = sc.task.reference_depth;  // the disc's expected size at the goal's height
  c.image_size = sc.image_size;
  return c;
}

}  // namespace

TargetAppearance spatial_target_appearance(double radius) {
  TargetAppearance a;
  a.radius = radius;
  a.colour = {0.9, 0.1, 0.1};
  return a;
}

SpatialRenderedCamera::SpatialRenderedCamera(const SpatialScenario& sc, GlBackend backend)
    : task_(sc.task),
      renderer_(sc, SpatialView::eye_in_hand, static_cast<int>(sc.image_size[0]), static_cast<int>(sc.image_size[1]),
                backend),
      detector_(detector_camera(sc), spatial_target_appearance(sc.target_radius), LensDistortion{}) {}

FrameCapture SpatialRenderedCamera::capture(std::uint64_t, double, const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Vec2& p_wo, const Vec2&) noexcept {
  const Eigen::Vector3d p_o = task_.target_plane.point + task_.R_d.leftCols<2>() * Eigen::Vector2d(p_wo[0], p_wo[1]);
  last_ = &renderer_.render(q, p_o);
  FrameCapture c = detector_.detect(*last_);
  // The detector's f is the planar image's, (u − c_u, c_v − v); the task's y runs down the picture.
  c.f[1] = -c.f[1];
  return c;
}

}  // namespace visforce
