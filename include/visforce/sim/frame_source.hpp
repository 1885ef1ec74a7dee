#pragma once
// Where a sampled camera's frame comes from. Without a source the frame is the model's image f of
// (4); a FrameSource (the vision layer's rendered camera) poses a scene from the true state at the
// capture time t_j, renders it, and finds the target in the pixels. Either way the frame then goes
// through the sensing pipeline (latency, dropouts, noise, quantisation: SampledController).
#include <cstdint>

#include <Eigen/Core>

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

/// One frame of a rendered run, as camera.csv lists it, on an arm whose joint angles are a `JointVector`.
template <class JointVector>
struct CameraFrameRecordOf {
  std::uint64_t j = 0;
  double t = 0;        ///< capture time t_j [s]
  JointVector q;       ///< the arm's joint angles at t_j (the scene's pose) [rad]
  Vec2 p_wo{0, 0};     ///< the target's true position at t_j [m]
  Vec2 f_model{0, 0};  ///< the model's image (4) at t_j [px]
  FrameCapture capture;
};

/// A frame of the two-link arm: its image rotates by θ = q1 + q2.
struct CameraFrameRecord : CameraFrameRecordOf<Vec2> {
  CameraFrameRecord() { q.setZero(); }
};

/// A frame of a planar chain (arm.urdf): q has one entry per joint, and θ, the image's rotation
/// R(θ) of (7) at t_j, is the camera frame's.
struct ChainCameraFrameRecord : CameraFrameRecordOf<Eigen::VectorXd> {
  double theta = 0;  ///< [rad]
};

/// θ(t_j) of a frame: what the overlay of the desired image needs.
inline double image_rotation(const CameraFrameRecord& frame) { return frame.q[0] + frame.q[1]; }
inline double image_rotation(const ChainCameraFrameRecord& frame) { return frame.theta; }

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Frame j at t_j from the true state: the joint angles q (two, or a chain's n), the target's
  /// position p_wo, and the model's image f (4) at t_j. Never throws; allocates nothing after the
  /// first frame.
  virtual FrameCapture capture(std::uint64_t j, double t, const Eigen::Ref<const Eigen::VectorXd>& q, const Vec2& p_wo,
                               const Vec2& f_model) noexcept = 0;
};

}  // namespace visforce
