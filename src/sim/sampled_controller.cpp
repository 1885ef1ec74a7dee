#include "visforce/sim/sampled_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace visforce {

Vec2 SensorNoise::normal_pair() noexcept {
  const double u1 = uniform(), u2 = uniform();
  // 1 − u1 is in (0, 1]: the logarithm is finite.
  const double r = std::sqrt(-2.0 * std::log(1.0 - u1));
  const double a = 2.0 * std::numbers::pi * u2;
  return {r * std::cos(a), r * std::sin(a)};
}

namespace {

// The seeds of the two streams: the camera's 2·seed, the force sensor's 2·seed + 1 (modulo 2⁶⁴),
// so that turning one sensor's noise on or off never changes the other's draws.
std::uint64_t camera_seed(std::uint64_t seed) { return 2 * seed; }
std::uint64_t force_seed(std::uint64_t seed) { return 2 * seed + 1; }

// The frames a driver captures over [0, duration]: every j with j / rate <= duration + tolerance,
// counted with that very comparison. The product duration · rate can round the other way near the
// boundary, and a frame without room would stall the driver's capture loop.
std::size_t frames_in(const SensingOptions& o, double duration) {
  auto n = static_cast<std::size_t>(std::floor(duration * o.camera.rate + kScheduleTolerance * o.camera.rate)) + 1;
  while (static_cast<double>(n) / o.camera.rate <= duration + kScheduleTolerance) ++n;
  return n;
}

}  // namespace

SampledController::SampledController(const PassivityController& controller, const SensingOptions& sensing,
                                     double duration)
    : controller_(controller),
      o_((check(sensing), sensing)),
      camera_noise_(camera_seed(sensing.seed)),
      force_noise_(force_seed(sensing.seed)) {
  delay_ticks_ = static_cast<std::uint64_t>(std::llround(o_.force_sensor.latency * o_.control_rate));
  // The exact discretisation of a first-order lag with time constant 1 / (2π f_c) over one period.
  alpha_ = o_.force_sensor.cutoff > 0 ? -std::expm1(-2.0 * std::numbers::pi * o_.force_sensor.cutoff / o_.control_rate)
                                       : 1.0;
  frames_.reserve(frames_in(o_, std::max(0.0, duration)));
  const ControllerParameters& p = controller.parameters();
  if (p.target_velocity == TargetVelocity::estimated) {
    observer_.emplace(p.observer, p.observer.measurement_noise.value_or(default_measurement_noise(
                                      controller.camera_scale(), o_.camera.noise, o_.camera.quantization)));
  }
  filtered_.assign(delay_ticks_ + 1, Vec2::Zero());
  reset();
}

void SampledController::reset() {
  camera_noise_ = SensorNoise(camera_seed(o_.seed));
  force_noise_ = SensorNoise(force_seed(o_.seed));
  frames_.clear();
  std::fill(filtered_.begin(), filtered_.end(), Vec2::Zero());
  next_tick_ = 0;
  in_use_ = 0;
  arrived_ = 0;
  observed_ = 0;
  // Field by field: ControllerOutput's members are filled by each update, not default-initialised.
  last_.t = 0;
  last_.tau.setZero();
  last_.s_used.setZero();
  last_.F_reading.setZero();
  last_.frame = 0;
  last_.frame_age = 0;
  last_.saturated = last_.stale = false;
  last_.estimate = TargetEstimate{};
  report_ = SensingReport{};
  if (observer_) observer_->reset();
}

void SampledController::capture(const Vec2& f, const Vec2& q, bool found) noexcept {
  capture(f, q[0] + q[1], found);
  if (observer_) frames_.back().p_wo = controller_.target_measurement(q, frames_.back().f);
}

void SampledController::capture(const Vec2& f, double theta, bool found) noexcept {
  const CameraSensing& c = o_.camera;
  CameraFrame fr;
  fr.t = capture_time(frames_.size());
  const double u = camera_noise_.uniform();
  const Vec2 z = camera_noise_.normal_pair();
  fr.lost = (!frames_.empty() && u < c.dropout) || !found;
  if (!found) {
    if (report_.frames_target_lost++ == 0) report_.first_target_lost = fr.t;
  }
  fr.f = f + c.noise * z;
  if (c.quantization > 0) {
    for (int i = 0; i < 2; ++i) fr.f[i] = c.quantization * std::round(fr.f[i] / c.quantization);
  }
  fr.c_y = std::sin(theta) * fr.f[0] + std::cos(theta) * fr.f[1];
  ++report_.frames_captured;
  if (fr.lost) ++report_.frames_lost;
  // Within the reserve for every capture up to the duration: no allocation.
  frames_.push_back(fr);
}

const TickResult& SampledController::tick(const Vec2& q, const Vec2& dq, const Vec2& F) noexcept {
  const std::uint64_t k = next_tick_++;
  TickResult& r = last_;
  r.t = tick_time(k);

  // Force: m_k = F(t_k) + noise, y_k = y_{k−1} + α (m_k − y_{k−1}) with y_0 = m_0, F̃_k = y_{k−L}
  // (y_0 while k < L).
  const Vec2 m = F + o_.force_sensor.noise * force_noise_.normal_pair();
  const std::size_t n = filtered_.size();
  const Vec2 previous = k == 0 ? m : filtered_[(k - 1) % n];
  filtered_[k % n] = previous + alpha_ * (m - previous);
  r.F_reading = filtered_[k < delay_ticks_ ? 0 : (k - delay_ticks_) % n];

  // The newest frame that has arrived (t_j + latency <= t_k) and is not lost; frame 0 until then.
  // Frames arrive in order, so one pass over the new arrivals suffices.
  const double tol = kScheduleTolerance;
  while (arrived_ < frames_.size() && frames_[arrived_].t + o_.camera.latency <= r.t + tol) {
    if (!frames_[arrived_].lost) {
      in_use_ = arrived_;
      // Frame 0 may have been used before it arrived (below): each frame updates the filter once.
      if (observer_ && arrived_ >= observed_) {
        observer_->update(frames_[arrived_].t, frames_[arrived_].p_wo);
        observed_ = arrived_ + 1;
      }
    }
    ++arrived_;
  }
  static const CameraFrame kNoFrame{};  // only when a driver ticks before capturing frame 0
  const CameraFrame& fr = frames_.empty() ? kNoFrame : frames_[in_use_];
  // The observer starts from frame 0 when it has not arrived yet, as the frame in use does.
  if (observer_ && !observer_->initialised() && !frames_.empty()) {
    observer_->update(fr.t, fr.p_wo);
    observed_ = in_use_ + 1;
  }
  if (report_.ticks == 0 || in_use_ != last_.frame) ++report_.frames_used;
  r.frame = in_use_;
  r.frame_age = r.t - fr.t;
  r.stale = r.frame_age > 3.0 / o_.camera.rate + o_.camera.latency + tol;
  report_.max_frame_age = std::max(report_.max_frame_age, r.frame_age);

  const ControllerParameters& p = controller_.parameters();
  r.s_used << r.F_reading[0] - p.desired_force, fr.c_y - p.desired_image;
  const Measurement now{r.t, q, dq, r.F_reading, fr.f};
  if (observer_ && observer_->initialised()) {
    r.estimate = observer_->predict(r.t);
    controller_.update_estimated(now, TwoLinkArm::trig(q), r.s_used, r.estimate, r.controller);
    r.s_used = r.controller.s;  // with image: predicted, ĉ_y in place of the frame's
  } else {
    controller_.update_from_error(now, TwoLinkArm::trig(q), r.s_used, r.controller);
  }
  r.saturated = false;
  for (int i = 0; i < 2; ++i) {
    const double lim = o_.torque_limit[i];
    const double v = r.controller.tau[i];
    r.tau[i] = std::clamp(v, -lim, lim);
    if (std::abs(v) > lim) r.saturated = true;
  }
  if (r.saturated) ++report_.saturated_ticks;
  ++report_.ticks;
  return r;
}

}  // namespace visforce
