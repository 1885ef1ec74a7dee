#pragma once
// The events of the sampled loop, raised the same way whatever the plant: torque_saturated at the
// first clipped tick, camera_stale when the frame in use becomes stale, diverged when a joint rate
// exceeds sensing.divergence_rate (docs/sampled-loop.md), target_lost at the first frame a rendered
// camera's detector loses (docs/vision.md).
#include "visforce/sim/monitor.hpp"
#include "visforce/sim/sampled_controller.hpp"

namespace visforce {

class SampledEventWatch {
 public:
  SampledEventWatch(const SensingOptions& sensing, AssumptionMonitor& monitor)
      : limit_(sensing.torque_limit), divergence_rate_(sensing.divergence_rate), monitor_(monitor) {}

  /// After each tick.
  void watch(const TickResult& tick);
  /// After each step: false, with the run failed by a `diverged` event, when some |q̇_i| at t
  /// exceeds the divergence rate.
  bool rates_bounded(double t, const Vec2& dq);
  /// After each frame of a FrameSource: a `target_lost` event at the first frame not found; false,
  /// with the run failed by that event, when it is frame 0 (the loop cannot start without one).
  bool frame_found(const CameraFrameRecord& frame);
  /// At the end of a run: the target_lost event's detail gets the count of lost frames.
  static void finish(SimulationResult& result);

 private:
  Vec2 limit_;
  double divergence_rate_;
  AssumptionMonitor& monitor_;
  bool saturated_ = false, stale_ = false, target_lost_ = false;
};

}  // namespace visforce
