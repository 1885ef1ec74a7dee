#pragma once
// The target in the pixels (docs/vision.md), with OpenCV: a colour threshold around the target's
// appearance, connected components, the largest blob's centroid from image moments (sub-pixel),
// undistorted with cv::undistortPoints and the assumed distortion, and turned into f in the
// paper's units by the pixel convention (Camera::pixel). A frame without a blob, or whose largest
// blob touches the image's outermost pixels (the target leaving the view), is not found.
#include <memory>

#include "visforce/core/camera.hpp"
#include "visforce/sim/frame_source.hpp"
#include "visforce/sim/vision_options.hpp"
#include "visforce/vision/image.hpp"

namespace visforce {

class TargetDetector {
 public:
  /// `camera` must have an image size; `assumed` is the lens the detector undistorts with.
  /// Throws std::invalid_argument otherwise.
  TargetDetector(const CameraParameters& camera, const TargetAppearance& appearance, const LensDistortion& assumed);
  ~TargetDetector();
  TargetDetector(const TargetDetector&) = delete;
  TargetDetector& operator=(const TargetDetector&) = delete;

  /// Finds the target in `image` (of the camera's size). Allocates nothing after the first call;
  /// never throws.
  FrameCapture detect(const RgbImage& image) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace visforce
