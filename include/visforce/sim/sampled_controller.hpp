#pragma once
// The controller as it runs on hardware (the semantics of `sensing`, docs/sampled-loop.md): at each
// tick t_k it takes the newest camera frame that has arrived and the force sensor's reading, forms
// s from them, computes τ_k by (19), (26), clips it and holds it until t_{k+1}. Whoever drives the
// plant (the analytic one, MuJoCo) captures each frame from its true state at t_j and calls tick()
// at each t_k; captures due at t_k come first.
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "visforce/core/controller.hpp"
#include "visforce/sim/sensing.hpp"

namespace visforce {

/// One camera frame as the controller receives it.
struct CameraFrame {
  double t = 0;    ///< capture time t_j = j / rate [s]
  Vec2 f{0, 0};    ///< the image as delivered: true f(t_j) plus noise, then quantised [px]
  double c_y = 0;  ///< c_{j,y} = sin θ_j f_x + cos θ_j f_y: (7) with θ at capture [px]
  /// The estimated loop's measurement p_wo,j = p_wc(q_j) + (ẑ_wo/λ) R(θ_j) f_j from the encoders'
  /// q_j latched with the frame (TargetObserver) [m].
  Vec2 p_wo{0, 0};
  bool lost = false;
};

/// What the controller did at one tick.
struct TickResult {
  double t = 0;          ///< t_k [s]
  Vec2 tau{0, 0};        ///< τ_k after clipping, held until t_{k+1} [N m]
  Vec2 s_used{0, 0};     ///< s = (F̃_x − F_dx, c_{j,y} − c_dy)
  Vec2 F_reading{0, 0};  ///< F̃: delayed, noisy, filtered [N]
  std::uint64_t frame = 0;  ///< j of the frame in use
  double frame_age = 0;     ///< t_k − t_j [s]
  bool saturated = false;   ///< some |τ_i| exceeded its limit
  bool stale = false;       ///< frame_age > 3 / camera.rate + camera.latency
  TargetEstimate estimate;  ///< estimated loop: the observer's prediction to t_k
  ControllerOutput controller;  ///< the update itself, τ before clipping
};

/// The seeded noise of one sensor: mt19937_64 (fully specified by the C++ standard), uniforms
/// u = (x >> 11) · 2⁻⁵³ in [0, 1), and Gaussian pairs by Box–Muller,
/// (z0, z1) = √(−2 ln(1 − u1)) (cos 2πu2, sin 2πu2). std::normal_distribution is not used: its
/// algorithm differs between standard libraries, and the numbers must not.
class SensorNoise {
 public:
  explicit SensorNoise(std::uint64_t seed) : engine_(seed) {}
  double uniform() noexcept { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Two independent standard normal draws.
  Vec2 normal_pair() noexcept;

 private:
  std::mt19937_64 engine_;
};

class SampledController {
 public:
  /// Throws std::invalid_argument as check(SensingOptions) does. Reserves the frames of `duration`
  /// [s] and the force sensor's delay line, so that capture() and tick() never allocate.
  SampledController(const PassivityController& controller, const SensingOptions& sensing, double duration);

  const PassivityController& controller() const { return controller_; }
  const SensingOptions& sensing() const { return o_; }

  /// t_k = k / control_rate and t_j = j / camera.rate [s].
  double tick_time(std::uint64_t k) const { return static_cast<double>(k) / o_.control_rate; }
  double capture_time(std::uint64_t j) const { return static_cast<double>(j) / o_.camera.rate; }
  /// The index of the next tick and of the next frame to capture.
  std::uint64_t next_tick() const { return next_tick_; }
  std::uint64_t next_frame() const { return frames_.size(); }
  /// The frames reserved for the run's duration: a driver's per-frame records can reserve as many.
  std::size_t frame_capacity() const { return frames_.capacity(); }
  /// The force sensor's latency in control periods.
  std::uint64_t force_delay_ticks() const { return delay_ticks_; }
  /// α of the force filter y_k = y_{k−1} + α (m_k − y_{k−1}); 1 without a cutoff.
  double force_filter_gain() const { return alpha_; }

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
  const CameraFrame& frame(std::uint64_t j) const { return frames_[j]; }
  const SensingReport& report() const { return report_; }

 private:
  PassivityController controller_;
  SensingOptions o_;
  SensorNoise camera_noise_, force_noise_;
  std::vector<CameraFrame> frames_;
  std::vector<Vec2> filtered_;  // ring of the last delay_ticks_ + 1 filtered force readings
  std::uint64_t delay_ticks_ = 0;
  double alpha_ = 1.0;
  std::uint64_t next_tick_ = 0;
  std::uint64_t in_use_ = 0;    // the frame the last tick used
  std::uint64_t arrived_ = 0;   // frames [0, arrived_) have arrived by the last tick
  std::uint64_t observed_ = 0;  // frames [0, observed_) have updated the observer
  TickResult last_;
  SensingReport report_;
  std::optional<TargetObserver> observer_;
};

}  // namespace visforce
