#pragma once
// The sensors of the loop as it runs on hardware, whatever the arm (docs/sampled-loop.md): the
// camera's frames (rate, latency, noise, quantisation, dropouts) and the force sensor's delayed,
// noisy, filtered readings, read at each control tick t_k. SampledController (the two-link arm) and
// ChainSampledController (any planar chain) form s from them and compute their law.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "visforce/core/target_observer.hpp"
#include "visforce/core/types.hpp"
#include "visforce/sim/sensing.hpp"
#include "visforce/sim/simulation.hpp"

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

/// What one tick read from the sensors, and what it made of them.
struct TickTiming {
  double t = 0;          ///< t_k [s]
  Vec2 s_used{0, 0};     ///< s = (F̃_x − F_dx, c_{j,y} − c_dy)
  Vec2 F_reading{0, 0};  ///< F̃: delayed, noisy, filtered [N]
  std::uint64_t frame = 0;  ///< j of the frame in use
  double frame_age = 0;     ///< t_k − t_j [s]
  bool saturated = false;   ///< some |τ_i| exceeded its limit
  bool stale = false;       ///< frame_age > 3 / camera.rate + camera.latency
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

class SampledSensors {
 public:
  /// Throws std::invalid_argument as check(SensingOptions) does. Reserves the frames of `duration`
  /// [s] and the force sensor's delay line, so that capture() and read() never allocate.
  SampledSensors(const SensingOptions& sensing, double duration);

  const SensingOptions& sensing() const { return o_; }
  /// t_k = k / control_rate and t_j = j / camera.rate [s].
  double tick_time(std::uint64_t k) const { return static_cast<double>(k) / o_.control_rate; }
  double capture_time(std::uint64_t j) const { return static_cast<double>(j) / o_.camera.rate; }
  /// The index of the next tick and of the next frame to capture.
  std::uint64_t next_tick() const { return next_tick_; }
  std::uint64_t next_frame() const { return frames_.size(); }
  std::size_t frame_capacity() const { return frames_.capacity(); }
  std::uint64_t force_delay_ticks() const { return delay_ticks_; }
  double force_filter_gain() const { return alpha_; }

  /// Back to t = 0: no frame, no tick, the noise streams from the seed's start.
  void reset();

  /// Captures frame j = next_frame() from the true image f(t_j) [px] and θ(t_j) [rad]: draws its
  /// dropout (frame 0 is never lost) and its noise, in that order, then quantises. `found` false
  /// (a rendered camera's detector found no target) makes the frame lost as a dropout does, and
  /// counts it in SensingReport::frames_target_lost; the draws are made all the same. Returns the
  /// frame, which the caller may complete (CameraFrame::p_wo).
  CameraFrame& capture(const Vec2& f, double theta, bool found = true) noexcept;

  /// Tick k = next_tick() at t_k from the true contact force F(t_k): fills r's t, F_reading, frame,
  /// frame_age and stale, and s_used from the frame in use and the reading. The force reading is
  /// m_k = F(t_k) + noise, y_k = y_{k−1} + α (m_k − y_{k−1}) with y_0 = m_0, F̃_k = y_{k−L}
  /// (y_0 while k < L); the frame in use is the newest one that has arrived (t_j + latency <= t_k)
  /// and is not lost, frame 0 until then. Returns the frame in use.
  const CameraFrame& read(const Vec2& F, double desired_force, double desired_image, TickTiming& r) noexcept;
  /// The frames that arrived at the last read(), lost ones included: [arrived_begin, arrived_end).
  std::uint64_t arrived_begin() const { return arrived_begin_; }
  std::uint64_t arrived_end() const { return arrived_; }
  /// Ends the tick read() began: counts it, and it as saturated.
  void count_tick(bool saturated) noexcept;

  const CameraFrame& frame(std::uint64_t j) const { return frames_[j]; }
  const SensingReport& report() const { return report_; }

 private:
  SensingOptions o_;
  SensorNoise camera_noise_, force_noise_;
  std::vector<CameraFrame> frames_;
  std::vector<Vec2> filtered_;  // ring of the last delay_ticks_ + 1 filtered force readings
  std::uint64_t delay_ticks_ = 0;
  double alpha_ = 1.0;
  std::uint64_t next_tick_ = 0;
  std::uint64_t in_use_ = 0;         // the frame the last tick used
  std::uint64_t arrived_ = 0;        // frames [0, arrived_) have arrived by the last tick
  std::uint64_t arrived_begin_ = 0;  // and [arrived_begin_, arrived_) at it
  SensingReport report_;
};

/// The estimated loop's observer after a read() at tick r: each frame that arrived at it and is not
/// lost updates the observer once, in order (CameraFrame::p_wo); when none has arrived yet, the
/// observer starts from the frame in use (frame 0), as the controller does. `observed`: frames
/// [0, observed) have updated it.
void update_observer(const SampledSensors& sensors, const TickTiming& r, TargetObserver& observer,
                     std::uint64_t& observed) noexcept;

/// Throws std::invalid_argument naming sensing.torque_limit when `limit` has not one entry per joint
/// of an arm of n joints, or an entry is not > 0 (+inf: no limit).
void check_torque_limits(const Eigen::VectorXd& limit, int n);

/// Clips each τ_i to ±limit_i into `clipped`; true when some |τ_i| exceeded its limit.
template <class Tau, class Limit>
bool clip_torque(const Tau& tau, const Limit& limit, Tau& clipped) noexcept {
  bool saturated = false;
  for (Eigen::Index i = 0; i < tau.size(); ++i) {
    const double lim = limit[i];
    const double v = tau[i];
    clipped[i] = std::clamp(v, -lim, lim);
    if (std::abs(v) > lim) saturated = true;
  }
  return saturated;
}

}  // namespace visforce
