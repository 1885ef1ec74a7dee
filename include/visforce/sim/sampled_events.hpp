#pragma once
// The events of the sampled loop, raised the same way whatever the plant: torque_saturated at the
// first clipped tick, camera_stale when the frame in use becomes stale, diverged when a joint rate
// exceeds sensing.divergence_rate (docs/sampled-loop.md), target_lost at the first frame a rendered
// camera's detector loses (docs/vision.md).
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "visforce/sim/monitor.hpp"
#include "visforce/sim/sampled_controller.hpp"

namespace visforce {

class SampledEventWatch {
 public:
  /// `limit`: the torque limits of the arm's joints (the two-link arm's are sensing.torque_limit).
  SampledEventWatch(const SensingOptions& sensing, Eigen::VectorXd limit, AssumptionMonitor& monitor)
      : limit_(std::move(limit)), divergence_rate_(sensing.divergence_rate), monitor_(monitor) {}
  SampledEventWatch(const SensingOptions& sensing, AssumptionMonitor& monitor)
      : SampledEventWatch(sensing, sensing.torque_limit, monitor) {}

  /// After each tick; `tau` is the torque before clipping.
  void watch(const TickTiming& tick, const Eigen::Ref<const Eigen::VectorXd>& tau);
  void watch(const TickResult& tick) { watch(tick, tick.controller.tau); }
  /// After each step: false, with the run failed by a `diverged` event, when some |q̇_i| at t
  /// exceeds the divergence rate.
  bool rates_bounded(double t, const Eigen::Ref<const Eigen::VectorXd>& dq);
  /// After each frame of a FrameSource: a `target_lost` event at the first frame not found; false,
  /// with the run failed by that event, when it is frame 0 (the loop cannot start without one).
  /// Of frame j at t_j, on any arm.
  bool frame_found(std::uint64_t j, double t, const FrameCapture& capture);
  template <class JointVector>
  bool frame_found(const CameraFrameRecordOf<JointVector>& frame) {
    return frame_found(frame.j, frame.t, frame.capture);
  }
  /// At the end of a run: the target_lost event's detail gets the count of lost frames.
  static void finish(std::vector<Event>& events, const std::optional<SensingReport>& sensing);
  static void finish(SimulationResult& result) { finish(result.events, result.sensing); }

 private:
  Eigen::VectorXd limit_;
  double divergence_rate_;
  AssumptionMonitor& monitor_;
  bool saturated_ = false, stale_ = false, target_lost_ = false;
};

}  // namespace visforce
