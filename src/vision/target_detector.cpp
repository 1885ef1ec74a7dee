// The target detector (docs/vision.md, "The detector"):
// 1. mask: a pixel p = (R, G, B) is target when its chromaticity c(p) = p / (R + G + B) lies
//    nearer the target colour's chromaticity c_T than neutral grey g = (1, 1, 1)/3 — the
//    projection t(p) = (c(p) − g)·d / |d|², d = c_T − g, exceeds 1/2 — by a margin that rejects
//    dark pixels, whose chromaticity is quantisation noise: p·(d − |d|²/2 (1,1,1)) > τ (linear in
//    p since d sums to zero);
// 2. the 8-connected components of the mask and the largest one (run_labelling.hpp): first on
//    every second pixel of every second row, which finds the largest blob's neighbourhood at a
//    quarter of the cost, then at full resolution there (cv::transform and the labelling again);
// 3. its centroid from the image moments (cv::moments) of a coverage weight over its bounding
//    box grown by 2 px, so that the anti-aliased edge counts with the fraction of the pixel the
//    disc covers (a binary mask's centroid is biased by the pixelisation: docs/vision.md gives
//    both errors);
// 4. undistorted with cv::undistortPoints and the assumed lens, and turned into f by the pixel
//    convention f = (u − c_u, c_v − v) (Camera::pixel).
#include "visforce/vision/target_detector.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/format.hpp"
#include "vision/run_labelling.hpp"
#include "visforce/vision/lens.hpp"

namespace visforce {
namespace {

// A blob smaller than this is not the target: at the default geometry the disc covers ~1260 px
// (radius 20 px), and a centroid of a few pixels is no measurement. 7 px is a disc of radius
// 1.5 px, the smallest that always contains a point of the coarse grid (every second pixel of
// every second row: no point is farther than √2 px from one).
constexpr int kMinimumArea = 7;
// The mask's margin τ in grey levels of p·(d − |d|²/2 (1,1,1)): a pixel as dark as ~10 grey
// levels has a chromaticity that one level of quantisation moves by 0.1, so it is not counted.
constexpr double kMaskMargin = 2.0;
// How far the moments' window reaches beyond the blob's bounding box: the mask keeps the pixels
// more than half covered, the anti-aliased edge adds at most one more pixel, and one more for
// the background ring from which the background's chromaticity and brightness are read.
constexpr int kWindowGrowth = 2;
// The full-resolution labelling's region: the coarse blob's bounding box (the blob reaches at most
// one pixel beyond it between the grid's points) grown by the window's growth and one more pixel.
constexpr int kRegionGrowth = kWindowGrowth + 2;
// A pixel at least this far along from the background to the target (β below) is the disc's
// interior, whose brightness is the target's.
constexpr float kInterior = 0.95f;
// cv::undistortPoints's fixed-point iteration stops when the point it found, distorted again, is
// within this of the measured one [px], or after kUndistortIterations; for |k1| ≤ 0.3 across
// the image it contracts by ~0.1 a step (tests/vision/test_lens.cpp), so the bound is reached.
constexpr double kUndistortEpsilon = 1e-9;
constexpr int kUndistortIterations = 100;

int image_side(const CameraParameters& camera, int index) {
  const double side = (*camera.image_size)[index];
  if (!(std::isfinite(side) && side >= 1 && side <= 1 << 15 && side == std::floor(side))) {
    throw std::invalid_argument("camera.image_size[" + std::to_string(index) + "] = " + format_shortest(side) +
                                ": the rendered camera needs a whole number of pixels in [1, 32768]");
  }
  return static_cast<int>(side);
}

}  // namespace

struct TargetDetector::Impl {
  int width, height;
  double focal_length;
  double cu, cv;
  bool undistort;
  cv::Matx33d camera_matrix;
  cv::Matx<double, 1, 5> distortion;
  // The projection t(p) = p·dt / (R + G + B), dt = d / |d|².
  std::array<float, 3> dt;

  cv::Mat mask_kernel;  // 1×4: the mask's score p·m − τ, scaled, as cv::transform applies it
  std::array<float, 4> kernel;  // the same numbers for the coarse grid
  cv::Mat coarse;       // ⌈H/2⌉×⌈W/2⌉ 8U: the mask on the coarse grid
  cv::Mat score;        // H×W 8U: the score, saturated at 0 (not target) and 255, in the region
  cv::Mat weights;      // H×W 32F: the coverage weight in the moments' window
  cv::Mat brightness;   // H×W 32F: R + G + B in the window
  std::vector<float> ring_t, ring_s;  // the window's outermost pixels
  vision_detail::RunLabelling coarse_labelling, labelling;
  cv::Rect region;  // where `labelling` labelled `score`
  cv::Mat distorted, undistorted;  // 1×1 64FC2

  Impl(const CameraParameters& camera, const TargetAppearance& appearance, const LensDistortion& assumed);
  FrameCapture detect(const RgbImage& image);
  void mask_coarse(const RgbImage& image);
  cv::Point2d centroid(const RgbImage& image, const vision_detail::Blob& blob);
};

TargetDetector::Impl::Impl(const CameraParameters& camera, const TargetAppearance& appearance,
                           const LensDistortion& assumed)
    : width(camera.image_size ? image_side(camera, 0) : 0),
      height(camera.image_size ? image_side(camera, 1) : 0),
      focal_length(camera.focal_length),
      coarse_labelling(std::max((width + 1) / 2, 1), std::max((height + 1) / 2, 1)),
      labelling(std::max(width, 1), std::max(height, 1)) {
  if (!camera.image_size) throw std::invalid_argument("camera.image_size: the rendered camera needs one");
  if (!(std::isfinite(focal_length) && focal_length > 0)) {
    throw std::invalid_argument("camera.focal_length = " + format_shortest(focal_length) + ": must be > 0");
  }
  const auto& colour = appearance.colour;
  for (int i = 0; i < 3; ++i) {
    if (!(std::isfinite(colour[i]) && colour[i] >= 0 && colour[i] <= 1)) {
      throw std::invalid_argument("target.appearance.colour[" + std::to_string(i) + "] = " +
                                  format_shortest(colour[i]) + ": must be in [0, 1]");
    }
  }
  const double sum = colour[0] + colour[1] + colour[2];
  std::array<double, 3> d{};
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    d[i] = (sum > 0 ? colour[i] / sum : 0.0) - 1.0 / 3.0;
    d2 += d[i] * d[i];
  }
  // The detector tells the target from the grey background by its chromaticity alone; 0.05 is a
  // tenth of the default colour's distance from grey (0.54).
  if (!(sum > 0) || d2 < 0.05 * 0.05) {
    throw std::invalid_argument("target.appearance.colour = [" + format_shortest(colour[0]) + ", " +
                                format_shortest(colour[1]) + ", " + format_shortest(colour[2]) +
                                "]: must differ from grey (its chromaticity at least 0.05 from (1, 1, 1)/3), "
                                "the detector finds the target by its colour");
  }
  for (int i = 0; i < 3; ++i) dt[i] = static_cast<float>(d[i] / d2);

  // Scaled so that the target's full colour scores ~200 of the 8-bit score: cv::transform
  // saturates, and the scale keeps a dim target's score above the rounding.
  std::array<double, 3> m{};
  double full = 0;
  for (int i = 0; i < 3; ++i) {
    m[i] = d[i] - 0.5 * d2;
    full += 255.0 * colour[i] * m[i];
  }
  const double scale = 200.0 / full;  // full = 255 Σ|c_T|·(...) > 0 since t(colour) = 1 > 1/2
  mask_kernel = (cv::Mat_<float>(1, 4) << static_cast<float>(scale * m[0]), static_cast<float>(scale * m[1]),
                 static_cast<float>(scale * m[2]), static_cast<float>(-scale * kMaskMargin));
  for (int i = 0; i < 4; ++i) kernel[i] = mask_kernel.at<float>(0, i);

  cu = 0.5 * (width - 1);
  cv = 0.5 * (height - 1);
  undistort = !is_pinhole(assumed);
  camera_matrix = cv::Matx33d(focal_length, 0, cu, 0, focal_length, cv, 0, 0, 1);
  distortion = cv::Matx<double, 1, 5>(assumed[0], assumed[1], assumed[2], assumed[3], assumed[4]);

  coarse.create((height + 1) / 2, (width + 1) / 2, CV_8UC1);
  score.create(height, width, CV_8UC1);
  weights.create(height, width, CV_32FC1);
  brightness.create(height, width, CV_32FC1);
  ring_t.reserve(2 * static_cast<std::size_t>(width + height));
  ring_s.reserve(ring_t.capacity());
  distorted.create(1, 1, CV_64FC2);
  undistorted.create(1, 1, CV_64FC2);
}

// The mask's rule on the coarse grid, by hand: cv::transform needs contiguous pixels, and a
// resized copy of the frame would cost what it saves.
void TargetDetector::Impl::mask_coarse(const RgbImage& image) {
  const float k0 = kernel[0], k1 = kernel[1], k2 = kernel[2], k3 = kernel[3];
  for (int j = 0; j < coarse.rows; ++j) {
    const std::uint8_t* p = image.pixel(0, 2 * j);
    std::uint8_t* out = coarse.ptr<std::uint8_t>(j);
    for (int i = 0; i < coarse.cols; ++i, p += 6) {
      // cv::transform's rounding: the score is non-zero from 0.5 on.
      out[i] = k0 * p[0] + k1 * p[1] + k2 * p[2] + k3 >= 0.5f ? 255 : 0;
    }
  }
}

// The coverage weight of a pixel p of the window. Over the anti-aliased edge p = α P_T + (1 − α) P_B
// mixes the target's colour P_T and the background's P_B with the covered fraction α; its
// chromaticity lies on the segment from c_B to c_T, at β = α S_T / (α S_T + (1 − α) S_B) of the
// way (S the brightness R + G + B). β is t(p) rescaled so that the background's t (the window's
// outermost ring, median) is 0 and the target's 1; α = β ρ / (β ρ + 1 − β), ρ = S_B / S_T, the
// background's brightness (the ring's median) over the target's (the mean over the interior,
// β ≥ 0.95). A common lighting gradient scales S_T and S_B alike and leaves ρ and α unchanged;
// pixels of other blobs in the window weigh nothing.
cv::Point2d TargetDetector::Impl::centroid(const RgbImage& image, const vision_detail::Blob& blob) {
  // The blob in the image's pixels; the window stays within the labelled region.
  const int left = region.x + blob.left, right = region.x + blob.right;
  const int top = region.y + blob.top, bottom = region.y + blob.bottom;
  const int u0 = std::max(left - kWindowGrowth, region.x), u1 = std::min(right + kWindowGrowth, region.br().x - 1);
  const int v0 = std::max(top - kWindowGrowth, region.y), v1 = std::min(bottom + kWindowGrowth, region.br().y - 1);
  ring_t.clear();
  ring_s.clear();
  for (int v = v0; v <= v1; ++v) {
    const std::uint8_t* p = image.pixel(u0, v);
    float* t = weights.ptr<float>(v);
    float* s = brightness.ptr<float>(v);
    const bool edge_row = v == v0 || v == v1;
    for (int u = u0; u <= u1; ++u, p += 3) {
      const float sum = static_cast<float>(p[0]) + static_cast<float>(p[1]) + static_cast<float>(p[2]);
      const float dot = dt[0] * p[0] + dt[1] * p[1] + dt[2] * p[2];
      t[u] = sum > 0 ? dot / sum : 0.0f;
      s[u] = sum;
      if (edge_row || u == u0 || u == u1) {
        ring_t.push_back(t[u]);
        ring_s.push_back(sum);
      }
    }
  }
  const auto median = [](std::vector<float>& x) {
    const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
    std::nth_element(x.begin(), mid, x.end());
    return *mid;
  };
  const float t_bg = std::min(median(ring_t), 0.5f);
  const float s_bg = median(ring_s);
  const float span = 1.0f - t_bg;

  double interior_sum = 0;
  int interior_count = 0;
  for (int v = v0; v <= v1; ++v) {
    float* t = weights.ptr<float>(v);
    const float* s = brightness.ptr<float>(v);
    for (int u = u0; u <= u1; ++u) {
      const float beta = std::clamp((t[u] - t_bg) / span, 0.0f, 1.0f);
      t[u] = beta;
      if (beta >= kInterior) {
        interior_sum += s[u];
        ++interior_count;
      }
    }
  }
  const float rho = interior_count > 0 && s_bg > 0 ? static_cast<float>(s_bg * interior_count / interior_sum) : 1.0f;
  for (int v = v0; v <= v1; ++v) {
    float* t = weights.ptr<float>(v);
    for (int u = u0; u <= u1; ++u) {
      const float beta = t[u];
      const float br = beta * rho;
      t[u] = br > 0 ? br / (br + 1.0f - beta) : 0.0f;
    }
  }
  // Other blobs' pixels within the window.
  for (int v = v0; v <= v1; ++v) {
    float* t = weights.ptr<float>(v);
    const int r = v - region.y;
    for (int i = labelling.first(r); i < labelling.first(r + 1); ++i) {
      if (labelling.root(i) == blob.root) continue;
      const auto& run = labelling.run(i);
      for (int u = std::max(region.x + run.begin, u0); u < std::min(region.x + run.end, u1 + 1); ++u) t[u] = 0.0f;
    }
  }

  const cv::Moments m = cv::moments(weights(cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1)), false);
  if (!(m.m00 > 0)) return {0.5 * (left + right), 0.5 * (top + bottom)};
  return {u0 + m.m10 / m.m00, v0 + m.m01 / m.m00};
}

FrameCapture TargetDetector::Impl::detect(const RgbImage& image) {
  FrameCapture capture;
  capture.found = false;
  if (image.width != width || image.height != height ||
      image.data.size() != static_cast<std::size_t>(width) * height * 3) {
    return capture;
  }
  mask_coarse(image);
  const vision_detail::Blob rough = coarse_labelling.largest(coarse.ptr<std::uint8_t>(0), coarse.step[0]);
  if (rough.area == 0) return capture;

  // Coarse pixel (i, j) is the image's (2i, 2j).
  const int u0 = std::max(2 * rough.left - kRegionGrowth, 0), u1 = std::min(2 * rough.right + kRegionGrowth, width - 1);
  const int v0 = std::max(2 * rough.top - kRegionGrowth, 0), v1 = std::min(2 * rough.bottom + kRegionGrowth, height - 1);
  region = cv::Rect(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
  const cv::Mat rgb(height, width, CV_8UC3, const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat region_score = score(region);
  cv::transform(rgb(region), region_score, mask_kernel);
  const vision_detail::Blob blob =
      labelling.largest(region_score.ptr<std::uint8_t>(0), region_score.step[0], region.width, region.height);
  if (blob.area < kMinimumArea) return capture;
  capture.area = blob.area;
  capture.touches_border = region.x + blob.left == 0 || region.y + blob.top == 0 ||
                           region.x + blob.right == width - 1 || region.y + blob.bottom == height - 1;

  const cv::Point2d uv = centroid(image, blob);
  capture.pixel = Vec2(uv.x, uv.y);
  if (capture.touches_border) return capture;

  double x = (uv.x - cu) / focal_length, y = (uv.y - cv) / focal_length;
  if (undistort) {
    distorted.at<cv::Vec2d>(0) = cv::Vec2d(uv.x, uv.y);
    cv::undistortPoints(distorted, undistorted, camera_matrix, distortion, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, kUndistortIterations,
                                         kUndistortEpsilon));
    const cv::Vec2d xy = undistorted.at<cv::Vec2d>(0);
    x = xy[0];
    y = xy[1];
  }
  // u = c_u + λ x, v = c_v + λ y; f = (u − c_u, c_v − v).
  capture.f = Vec2(focal_length * x, -focal_length * y);
  capture.found = std::isfinite(capture.f[0]) && std::isfinite(capture.f[1]);
  return capture;
}

TargetDetector::TargetDetector(const CameraParameters& camera, const TargetAppearance& appearance,
                               const LensDistortion& assumed)
    : impl_(std::make_unique<Impl>(camera, appearance, assumed)) {}

TargetDetector::~TargetDetector() = default;

FrameCapture TargetDetector::detect(const RgbImage& image) noexcept {
  try {
    return impl_->detect(image);
  } catch (...) {
    // OpenCV reports errors by exceptions; the sizes and types are fixed by the constructor, so
    // none is expected, and a frame that raised one is a frame without the target.
    FrameCapture capture;
    capture.found = false;
    return capture;
  }
}

}  // namespace visforce
