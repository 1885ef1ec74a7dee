#pragma once
// The controller as it runs on hardware (the semantics of `sensing`, docs/sampled-loop.md): at each
// tick t_k it takes the newest camera frame that has arrived and the force sensor's reading, forms
// s from them, computes τ_k by (19), (26), clips it and holds it until t_{k+1}. Whoever drives the
// plant (the analytic one, MuJoCo) captures each frame from its true state at t_j and calls tick()
// at each t_k; captures due at t_k come first.
#include <cstdint>
#include <optional>

#include "visforce/core/controller.hpp"
#include "visforce/sim/sampled_sensors.hpp"
#include "visforce/sim/sensing.hpp"

namespace visforce {

/// What the two-link controller did at one tick.
struct TickResult : TickTiming {
  Vec2 tau{0, 0};           ///< τ_k after clipping, held until t_{k+1} [N m]
  TargetEstimate estimate;  ///< estimated loop: the observer's prediction to t_k
  ControllerOutput controller;  ///< the update itself, τ before clipping
};

class SampledController {
 public:
  /// Throws std::invalid_argument as check(SensingOptions) does. Reserves the frames of `duration`
  /// [s] and the force sensor's delay line, so that capture() and tick() never allocate.
  SampledController(const PassivityController& controller, const SensingOptions& sensing, double duration);

  const PassivityController& controller() const { return controller_; }
  const SensingOptions& sensing() const { return sensors_.sensing(); }

  /// t_k = k / control_rate and t_j = j / camera.rate [s].
  double tick_time(std::uint64_t k) const { return sensors_.tick_time(k); }
  double capture_time(std::uint64_t j) const { return sensors_.capture_time(j); }
  /// The index of the next tick and of the next frame to capture.
  std::uint64_t next_tick() const { return sensors_.next_tick(); }
  std::uint64_t next_frame() const { return sensors_.next_frame(); }
  /// The frames reserved for the run's duration: a driver's per-frame records can reserve as many.
  std::size_t frame_capacity() const { return sensors_.frame_capacity(); }
  /// The force sensor's latency in control periods.
  std::uint64_t force_delay_ticks() const { return sensors_.force_delay_ticks(); }
  /// α of the force filter y_k = y_{k−1} + α (m_k − y_{k−1}); 1 without a cutoff.
  double force_filter_gain() const { return sensors_.force_filter_gain(); }

  /// Back to t = 0: no frame, no tick, the noise streams from the seed's start.
  void reset();

  /// Captures frame j = next_frame() from the true image f(t_j) [px] and θ(t_j) [rad]: draws its
  /// dropout (frame 0 is never lost) and its noise, in that order, then quantises.
  /// `found` false (a rendered camera's detector found no target) makes the frame lost as a
  /// dropout does, and counts it in SensingReport::frames_target_lost; the draws are made all the
  /// same, so that the noise streams do not depend on what the detector sees.
  void capture(const Vec2& f, double theta, bool found = true) noexcept;
  /// The same with the encoders' q(t_j), which the estimated loop needs for the frame's
  /// measurement of the target (θ = q1 + q2).
  void capture(const Vec2& f, const Vec2& q, bool found = true) noexcept;
  /// Tick k = next_tick() at t_k, from the exact q, q̇ and the true contact force F(t_k): the
  /// force reading, the frame in use, s, τ by (19) and (26), clipped. The estimated loop first
  /// updates its observer with each frame that has arrived since the last tick (lost ones are
  /// skipped), in order, and predicts it to t_k.
  const TickResult& tick(const Vec2& q, const Vec2& dq, const Vec2& F) noexcept;

  /// The estimated loop's observer (none otherwise): updated with the frames arrived by the last tick.
  const std::optional<TargetObserver>& observer() const { return observer_; }

  const TickResult& last_tick() const { return last_; }
  const CameraFrame& frame(std::uint64_t j) const { return sensors_.frame(j); }
  const SensingReport& report() const { return sensors_.report(); }

 private:
  PassivityController controller_;
  SampledSensors sensors_;
  std::uint64_t observed_ = 0;  // frames [0, observed_) have updated the observer
  TickResult last_;
  std::optional<TargetObserver> observer_;
};

}  // namespace visforce
