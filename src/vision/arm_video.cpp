// The arm from outside: frames at 25 per second through ffmpeg, and the strobe's darkest-pixel
// composite of 8 poses.
#include "visforce/vision/arm_video.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "visforce/vision/spatial_scene_renderer.hpp"
#include "vision/ffmpeg.hpp"

namespace visforce {
namespace {

constexpr double kFramesPerSecond = 25.0;  // the animation runs in real time at this rate
constexpr int kStrobePoses = 8;
constexpr int kWidth = 640, kHeight = 480;

// The last sample at or before t.
std::size_t sample_at(const std::vector<double>& times, double t) {
  const auto it = std::upper_bound(times.begin(), times.end(), t + 1e-9);
  return it == times.begin() ? 0 : static_cast<std::size_t>(it - times.begin()) - 1;
}

void label(RgbImage& image, double t) {
  cv::Mat m(image.height, image.width, CV_8UC3, image.data.data());
  char text[48];
  std::snprintf(text, sizeof text, "t = %.2f s", t);
  cv::putText(m, text, cv::Point(12, 28), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(255, 255, 255), 4, cv::LINE_AA);
  cv::putText(m, text, cv::Point(12, 28), cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

}  // namespace

void write_spatial_arm_figures(const SpatialScenario& sc, const SpatialArmTrack& track, const std::filesystem::path& dir,
                               const std::string& stem) {
  const std::size_t n = track.t.size();
  if (n == 0) throw std::invalid_argument("write_spatial_arm_figures: no samples");
  if (track.q.size() != n || track.p_o.size() != n) {
    throw std::invalid_argument("write_spatial_arm_figures: the track's times, joint vectors and targets differ in number");
  }
  vision_detail::VideoFiles video(dir, stem, kWidth, kHeight, "25", false);
  SpatialSceneRenderer renderer(sc, SpatialView::outside, kWidth, kHeight);
  for (const Eigen::VectorXd& q : track.q) {
    if (q.size() != renderer.dof()) throw std::invalid_argument("write_spatial_arm_figures: a joint vector is not the arm's");
  }
  RgbImage frame(kWidth, kHeight);
  const double t0 = track.t.front(), t1 = track.t.back();
  const auto frames = static_cast<long>(std::floor((t1 - t0) * kFramesPerSecond + 1e-9)) + 1;
  for (long k = 0; k < frames; ++k) {
    const double t = t0 + static_cast<double>(k) / kFramesPerSecond;
    const std::size_t i = sample_at(track.t, t);
    frame.data = renderer.render(track.q[i], track.p_o[i]).data;
    label(frame, track.t[i]);
    if (!video.write(frame)) break;
  }
  video.finish();

  RgbImage strobe(kWidth, kHeight);
  std::fill(strobe.data.begin(), strobe.data.end(), 255);
  for (int k = 0; k < kStrobePoses; ++k) {
    const double t = t0 + (t1 - t0) * k / (kStrobePoses - 1);
    const std::size_t i = sample_at(track.t, t);
    const RgbImage& pose = renderer.render(track.q[i], track.p_o[i]);
    for (std::size_t b = 0; b < strobe.data.size(); ++b) strobe.data[b] = std::min(strobe.data[b], pose.data[b]);
  }
  label(strobe, t1);
  vision_detail::write_png(strobe, dir / (stem + "_strobe.png"));
}

}  // namespace visforce
