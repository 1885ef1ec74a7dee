#pragma once
// The three-dimensional controller as it runs on hardware: the semantics of `sensing`
// (docs/sampled-loop.md) with SpatialController's law (docs/three-d.md, "The sampled loop"). Each frame
// is turned into s_c with the encoders latched with it; at each tick t_k it takes the newest frame
// that has arrived and the force sensor's normal reading, e_R from the encoders, computes τ_k, clips
// it to the joints' limits and holds it until t_{k+1}.
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "visforce/core/target_observer.hpp"
#include "visforce/sim/frame_source.hpp"
#include "visforce/sim/sampled_sensors.hpp"
#include "visforce/sim/sensing.hpp"
#include "visforce/spatial/spatial_controller.hpp"

namespace visforce {

/// What the controller did at one tick. TickTiming's s_used holds the force error alone
/// (s_used[0]); `s` is the whole error the tick used.
struct SpatialTickResult : TickTiming {
  Eigen::VectorXd tau;                 ///< τ_k after clipping, held until t_{k+1}
  SpatialControllerOutput controller;  ///< the update itself, τ before clipping
  Vector6d s = Vector6d::Zero();       ///< (F̃_n − F_d, s_c of the frame in use or predicted, e_R(q_k))
  /// The estimated loop's observer predicted to t_k, in the target plane's coordinates (valid when
  /// `estimated`: from the first frame on; before it the tick uses the frame and v̂_o = 0).
  TargetEstimate estimate;
  bool estimated = false;
};

class SpatialSampledController {
 public:
  /// `torque_limit`: one limit per joint, > 0 (+inf: none); sensing.torque_limit is not used. Throws
  /// std::invalid_argument as check(SensingOptions) does, and naming sensing.torque_limit when it
  /// does not have one positive entry per joint. Reserves what a run of `duration` [s] needs.
  SpatialSampledController(const SpatialController& controller, const SensingOptions& sensing,
                           const Eigen::VectorXd& torque_limit, double duration);

  const SpatialController& controller() const { return controller_; }
  const SampledSensors& sensors() const { return sensors_; }
  const Eigen::VectorXd& torque_limit() const { return limit_; }

  void reset();
  /// Frame j = next_frame() from the true image f(t_j) [px] and the encoders' q(t_j): the sensors'
  /// noise, quantisation and dropout, then s_c with the camera's pose at q(t_j) in the controller's
  /// model, and for the estimated loop the target's plane coordinates it shows
  /// (WallTask::frame_target), the observer's measurement at t_j. `found` false (a rendered camera
  /// lost the target) makes the frame lost.
  void capture(const Eigen::Vector2d& f, const Eigen::Ref<const Eigen::VectorXd>& q, bool found = true) noexcept;
  /// Frame j = next_frame() from `source` (a rendered camera) posed at the true state at t_j: q and
  /// the target's plane coordinates u, the model's image f_model beside it; the source's image in
  /// place of the model's (capture()), and the frame's record appended to `frames` (reserved:
  /// sensors().frame_capacity()).
  void capture_from(FrameSource& source, const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Vector2d& u,
                    const Eigen::Vector2d& f_model, std::vector<ChainCameraFrameRecord>& frames) noexcept;
  /// Tick k = next_tick() at t_k from the exact q, q̇, the true wall force F(t_k) (the force sensor
  /// reads its normal component nᵀF) and the target's velocity v_o(t_k), which the known loop's ṡ
  /// uses. The estimated loop first updates its observer with the frames arrived since the last tick
  /// (at their capture times, in order), predicts it to t_k and uses v̂_o(t_k), and with image
  /// predicted the s_c of p̂_o(t_k) from the camera's pose at q_k.
  const SpatialTickResult& tick(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                                const Eigen::Vector3d& F, const Eigen::Vector2d& v_o) noexcept;
  const SpatialTickResult& last_tick() const { return last_; }
  /// s_c of frame j as the controller formed it at capture.
  const Eigen::Vector2d& frame_error(std::uint64_t j) const { return frame_error_[j]; }
  /// The last tick's estimate in Σ_w: p̂_o = target_plane.point + T û and v̂_o = T v̂ (zeros when it had
  /// none).
  void estimate_in_world(Eigen::Vector3d& p_o, Eigen::Vector3d& v_o) const noexcept;
  /// The estimated loop's observer (none otherwise).
  const std::optional<TargetObserver>& observer() const { return observer_; }

 private:
  SpatialController controller_;
  SampledSensors sensors_;
  Eigen::VectorXd limit_;
  SpatialTickResult last_;
  std::vector<Eigen::Vector2d> frame_error_;
  RobotData scratch_;  // the controller's model at a capture or a prediction
  std::optional<TargetObserver> observer_;
  std::uint64_t observed_ = 0;  // frames [0, observed_) have updated the observer
};

}  // namespace visforce
