// What a user sees of a rendered run: each frame re-rendered and annotated, and encoded by one
// ffmpeg process into camera.mp4 (and the PNG sequence), then camera.gif from the mp4.
#include "visforce/vision/camera_video.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/format.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/vision/lens.hpp"
#include "visforce/vision/scene_renderer.hpp"
#include "vision/ffmpeg.hpp"


namespace visforce {
namespace {

// The overlay's colours (RGB: the image's byte order).
const cv::Scalar kDetected(0, 190, 255);   // the detected centroid: sky blue
const cv::Scalar kDesired(0, 160, 0);      // the desired image point and its line: green
const cv::Scalar kLost(220, 0, 0);         // "target lost": red
const cv::Scalar kText(0, 0, 0), kHalo(255, 255, 255);

Camera camera_of(const Scenario& sc, const RgbImage& image) {
  CameraParameters p = sc.plant.camera;
  p.image_size = std::array<double, 2>{static_cast<double>(image.width), static_cast<double>(image.height)};
  return Camera(p);
}

// Where the true lens shows the ideal pixel uv: the rendered frame is distorted, so are the marks.
cv::Point2d shown(const Camera& cam, const Scenario& sc, const Vec2& uv) {
  const LensDistortion& d = sc.vision.distortion;
  const Vec2 c = cam.pixel(Vec2(0, 0));
  const Vec2 p = is_pinhole(d) ? uv : distort_pixel(uv, c, cam.parameters().focal_length, d);
  return {p[0], p[1]};
}

// Text with a light halo, legible on any background.
void label(cv::Mat& m, const std::string& text, cv::Point at, const cv::Scalar& colour) {
  constexpr double kScale = 0.6;
  cv::putText(m, text, at, cv::FONT_HERSHEY_SIMPLEX, kScale, kHalo, 4, cv::LINE_AA);
  cv::putText(m, text, at, cv::FONT_HERSHEY_SIMPLEX, kScale, colour, 1, cv::LINE_AA);
}

}  // namespace

// Either arm's frame: θ is the image's rotation at t_j.
template <class JointVector>
void annotate_frame_at(RgbImage& image, const Scenario& sc, const CameraFrameRecordOf<JointVector>& frame,
                       double theta);
template <class Record>
void write_camera_video_of(const Scenario& sc, const std::vector<Record>& frames, const std::filesystem::path& dir,
                           bool save_frames);

void annotate_frame(RgbImage& image, const Scenario& sc, const CameraFrameRecord& frame) {
  annotate_frame_at(image, sc, frame, image_rotation(frame));
}

void annotate_frame(RgbImage& image, const Scenario& sc, const ChainCameraFrameRecord& frame) {
  annotate_frame_at(image, sc, frame, image_rotation(frame));
}

template <class JointVector>
void annotate_frame_at(RgbImage& image, const Scenario& sc, const CameraFrameRecordOf<JointVector>& frame,
                       double theta) {
  if (image.width <= 0 || image.height <= 0) return;
  cv::Mat m(image.height, image.width, CV_8UC3, image.data.data());
  const Camera cam = camera_of(sc, image);
  const double c = std::cos(theta), s = std::sin(theta);
  // Rᵀ(θ) g: the image f whose virtual image R(θ) f is g (7).
  const auto image_of_virtual = [&](double gx, double gy) { return Vec2(c * gx + s * gy, -s * gx + c * gy); };
  const double c_dy = sc.controller.desired_image;

  // The line c_y = c_dy: f(σ) = Rᵀ(θ)(σ, c_dy), sampled where its ideal pixel lies in the image (the
  // lens's polynomial folds far outside it), each sample through the lens.
  const double reach = std::hypot(image.width, image.height);
  std::vector<cv::Point> line;
  constexpr int kSamples = 129;
  for (int i = 0; i < kSamples; ++i) {
    const double sigma = -reach + 2 * reach * i / (kSamples - 1);
    const Vec2 uv = cam.pixel(image_of_virtual(sigma, c_dy));
    if (uv[0] < -1 || uv[1] < -1 || uv[0] > image.width || uv[1] > image.height) continue;
    const cv::Point2d p = shown(cam, sc, uv);
    // In 1/16 px (shift 4): anti-aliased drawing takes sub-pixel positions.
    line.emplace_back(static_cast<int>(std::lround(16 * p.x)), static_cast<int>(std::lround(16 * p.y)));
  }
  if (line.size() >= 2) cv::polylines(m, line, false, kDesired, 1, cv::LINE_AA, 4);

  // The desired image point f_d = Rᵀ(θ)(0, c_dy), ringed at the size the target's disc would have there.
  const cv::Point2d d = shown(cam, sc, cam.pixel(image_of_virtual(0, c_dy)));
  const int ring = std::max(4, static_cast<int>(std::lround(sc.vision.appearance.radius * cam.scale())));
  cv::circle(m, cv::Point(static_cast<int>(std::lround(d.x)), static_cast<int>(std::lround(d.y))), ring, kDesired, 2,
             cv::LINE_AA);

  if (frame.capture.found) {
    const Vec2& p = frame.capture.pixel;
    cv::drawMarker(m, cv::Point(static_cast<int>(std::lround(p[0])), static_cast<int>(std::lround(p[1]))), kDetected,
                   cv::MARKER_CROSS, 24, 2, cv::LINE_AA);
  }
  char t[48];
  std::snprintf(t, sizeof t, "t = %.3f s", frame.t);
  label(m, t, cv::Point(8, 22), kText);
  if (!frame.capture.found) label(m, "target lost", cv::Point(8, 46), kLost);
}

void write_camera_video(const Scenario& sc, const std::vector<CameraFrameRecord>& frames,
                        const std::filesystem::path& dir, bool save_frames) {
  write_camera_video_of(sc, frames, dir, save_frames);
}

void write_camera_video(const Scenario& sc, const std::vector<ChainCameraFrameRecord>& frames,
                        const std::filesystem::path& dir, bool save_frames) {
  write_camera_video_of(sc, frames, dir, save_frames);
}

template <class Record>
void write_camera_video_of(const Scenario& sc, const std::vector<Record>& frames, const std::filesystem::path& dir,
                           bool save_frames) {
  if (!sc.sensing) throw std::invalid_argument("write_camera_video: the scenario has no `sensing` (no camera rate)");
  if (frames.empty()) throw std::invalid_argument("write_camera_video: no frames to write");
  // The renderer's size (SceneRenderer: camera.image_size, else the default), known before it is
  // made: ffmpeg is started first, so that a missing ffmpeg is found without a GL context.
  const std::array<double, 2> size = sc.plant.camera.image_size.value_or(kDefaultRenderedImageSize);
  const int w = static_cast<int>(size[0]), h = static_cast<int>(size[1]);
  const std::string rate = format_shortest(sc.sensing->camera.rate);
  vision_detail::VideoFiles video(dir, "camera", w, h, rate, save_frames);
  {
    SceneRenderer renderer(sc);
    if (renderer.width() != w || renderer.height() != h) {
      throw std::logic_error("write_camera_video: the renderer's frames are not camera.image_size");
    }
    RgbImage frame(w, h);
    for (const Record& fr : frames) {
      const RgbImage& rendered = renderer.render(fr.q, fr.p_wo);
      std::copy(rendered.data.begin(), rendered.data.end(), frame.data.begin());
      annotate_frame_at(frame, sc, fr, image_rotation(fr));
      if (!video.write(frame)) break;
    }
  }
  video.finish();
}

}  // namespace visforce
