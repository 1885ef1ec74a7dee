#pragma once
// Where a sampled camera's frame comes from. Without a source the frame is the model's image f of
// (4); a FrameSource (the vision layer's rendered camera) poses a scene from the true state at the
// capture time t_j, renders it, and finds the target in the pixels. Either way the frame then goes
// through the sensing pipeline (latency, dropouts, noise, quantisation: SampledController).
#include <cstdint>

#include "visforce/core/types.hpp"

namespace visforce {

/// What a source returns for one frame.
struct FrameCapture {
  bool found = true;   ///< false: no target in the frame, or its blob touches the image border
  bool touches_border = false;  ///< the largest blob reaches the image's outermost pixels
  Vec2 f{0, 0};        ///< the detected image in the paper's units [px] (meaningless when !found)
  Vec2 pixel{0, 0};    ///< the detected centroid (u, v) before undistortion [px]
  double area = 0;     ///< the blob's area [px²]
};

/// One frame of a rendered run, as camera.csv lists it.
struct CameraFrameRecord {
  std::uint64_t j = 0;
  double t = 0;        ///< capture time t_j [s]
  Vec2 q{0, 0};        ///< the arm's joint angles at t_j (the scene's pose) [rad]
  Vec2 p_wo{0, 0};     ///< the target's true position at t_j [m]
  Vec2 f_model{0, 0};  ///< the model's image (4) at t_j [px]
  FrameCapture capture;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Frame j at t_j from the true state: the joint angles q, the target's position p_wo, and the
  /// model's image f (4) at t_j. Never throws; allocates nothing after the first frame.
  virtual FrameCapture capture(std::uint64_t j, double t, const Vec2& q, const Vec2& p_wo,
                               const Vec2& f_model) noexcept = 0;
};

}  // namespace visforce
