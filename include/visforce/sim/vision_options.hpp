#pragma once
// Where the camera's frames come from: the model (4) itself, or a scene rendered from the
// end-effector and a detector that finds the target in its pixels (the vision layer,
// docs/vision.md). The scenario's `camera.source`, `camera.distortion`,
// `camera.assumed_distortion` and `target.appearance`; no rendering header is needed here.
#include <array>
#include <optional>

#include "visforce/core/enum_names.hpp"

namespace visforce {

/// `camera.source`.
enum class CameraSource { model, rendered };

inline constexpr std::array<EnumName<CameraSource>, 2> kCameraSourceNames{{
    {CameraSource::model, "model"}, {CameraSource::rendered, "rendered"}}};
constexpr const auto& enum_names(CameraSource) { return kCameraSourceNames; }

/// Brown–Conrady lens distortion in OpenCV's order and convention, [k1, k2, p1, p2, k3], on the
/// normalised coordinates x = (u − c_u)/λ, y = (v − c_v)/λ of the pixel convention
/// (Camera::pixel). All zero: a pinhole.
using LensDistortion = std::array<double, 5>;

/// `target.appearance`: the target as the rendered camera sees it, a flat disc on the target plane.
struct TargetAppearance {
  double radius = 0.01;                         ///< [m], > 0
  std::array<double, 3> colour{1.0, 0.2, 0.1};  ///< RGB in [0, 1]
};

/// The scenario's vision settings.
struct VisionOptions {
  CameraSource source = CameraSource::model;
  TargetAppearance appearance;
  LensDistortion distortion{};                      ///< the lens the frames are rendered through
  std::optional<LensDistortion> assumed_distortion; ///< the detector's belief; absent: the true one

  const LensDistortion& assumed() const { return assumed_distortion ? *assumed_distortion : distortion; }
};

/// The image size of a rendered camera when the scenario gives none [px].
inline constexpr std::array<double, 2> kDefaultRenderedImageSize{640.0, 480.0};

}  // namespace visforce
