#include "visforce/vision/spatial_rendered_camera.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "core/format.hpp"
#include "visforce/vision/lens.hpp"
#include "vision/ffmpeg.hpp"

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

void write_spatial_camera_video(const SpatialScenario& sc, const std::vector<ChainCameraFrameRecord>& frames,
                                const std::filesystem::path& dir, bool save_frames) {
  if (!sc.sensing) throw std::invalid_argument("write_spatial_camera_video: the scenario has no `sensing` (no camera rate)");
  if (frames.empty()) throw std::invalid_argument("write_spatial_camera_video: no frames to write");
  const int w = static_cast<int>(sc.image_size[0]), h = static_cast<int>(sc.image_size[1]);
  vision_detail::VideoFiles video(dir, "camera", w, h, format_shortest(sc.sensing->camera.rate), save_frames);
  {
    SpatialSceneRenderer renderer(sc, SpatialView::eye_in_hand, w, h);
    RgbImage frame(w, h);
    for (const ChainCameraFrameRecord& fr : frames) {
      const Eigen::Vector3d p_o = sc.task.target_plane.point + sc.task.R_d.leftCols<2>() * Eigen::Vector2d(fr.p_wo[0], fr.p_wo[1]);
      frame.data = renderer.render(fr.q, p_o).data;
      cv::Mat m(h, w, CV_8UC3, frame.data.data());
      if (fr.capture.found) {
        const cv::Point at(static_cast<int>(std::lround(fr.capture.pixel[0])), static_cast<int>(std::lround(fr.capture.pixel[1])));
        cv::drawMarker(m, at, cv::Scalar(0, 190, 255), cv::MARKER_CROSS, 24, 2, cv::LINE_AA);
      }
      char text[48];
      std::snprintf(text, sizeof text, "t = %.3f s", fr.t);
      for (const auto& [colour, thickness] : {std::pair{cv::Scalar(255, 255, 255), 4}, std::pair{cv::Scalar(0, 0, 0), 1}}) {
        cv::putText(m, text, cv::Point(8, 22), cv::FONT_HERSHEY_SIMPLEX, 0.6, colour, thickness, cv::LINE_AA);
        if (!fr.capture.found) {
          cv::putText(m, "target lost", cv::Point(8, 46), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                      thickness == 1 ? cv::Scalar(220, 0, 0) : colour, thickness, cv::LINE_AA);
        }
      }
      if (!video.write(frame)) break;
    }
  }
  video.finish();
}

}  // namespace visforce
