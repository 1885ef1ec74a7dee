#include "visforce/sim/sampled_sensors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/format.hpp"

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

SampledSensors::SampledSensors(const SensingOptions& sensing, double duration)
    : o_((check(sensing), sensing)), camera_noise_(camera_seed(sensing.seed)), force_noise_(force_seed(sensing.seed)) {
  delay_ticks_ = static_cast<std::uint64_t>(std::llround(o_.force_sensor.latency * o_.control_rate));
  // The exact discretisation of a first-order lag with time constant 1 / (2π f_c) over one period.
  alpha_ = o_.force_sensor.cutoff > 0 ? -std::expm1(-2.0 * std::numbers::pi * o_.force_sensor.cutoff / o_.control_rate)
                                       : 1.0;
  frames_.reserve(frames_in(o_, std::max(0.0, duration)));
  filtered_.assign(delay_ticks_ + 1, Vec2::Zero());
  reset();
}

void SampledSensors::reset() {
  camera_noise_ = SensorNoise(camera_seed(o_.seed));
  force_noise_ = SensorNoise(force_seed(o_.seed));
  frames_.clear();
  std::fill(filtered_.begin(), filtered_.end(), Vec2::Zero());
  next_tick_ = 0;
  in_use_ = 0;
  arrived_ = 0;
  arrived_begin_ = 0;
  report_ = SensingReport{};
}

CameraFrame& SampledSensors::capture(const Vec2& f, double theta, bool found) noexcept {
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
  return frames_.back();
}

const CameraFrame& SampledSensors::read(const Vec2& F, double desired_force, double desired_image,
                                        TickTiming& r) noexcept {
  const std::uint64_t k = next_tick_++;
  r.t = tick_time(k);

  const Vec2 m = F + o_.force_sensor.noise * force_noise_.normal_pair();
  const std::size_t n = filtered_.size();
  const Vec2 previous = k == 0 ? m : filtered_[(k - 1) % n];
  filtered_[k % n] = previous + alpha_ * (m - previous);
  r.F_reading = filtered_[k < delay_ticks_ ? 0 : (k - delay_ticks_) % n];

  // Frames arrive in order, so one pass over the new arrivals suffices.
  const double tol = kScheduleTolerance;
  const std::uint64_t before = in_use_;
  arrived_begin_ = arrived_;
  while (arrived_ < frames_.size() && frames_[arrived_].t + o_.camera.latency <= r.t + tol) {
    if (!frames_[arrived_].lost) in_use_ = arrived_;
    ++arrived_;
  }
  static const CameraFrame kNoFrame{};  // only when a driver ticks before capturing frame 0
  const CameraFrame& fr = frames_.empty() ? kNoFrame : frames_[in_use_];
  if (report_.ticks == 0 || in_use_ != before) ++report_.frames_used;
  r.frame = in_use_;
  r.frame_age = r.t - fr.t;
  r.stale = r.frame_age > 3.0 / o_.camera.rate + o_.camera.latency + tol;
  report_.max_frame_age = std::max(report_.max_frame_age, r.frame_age);
  r.s_used << r.F_reading[0] - desired_force, fr.c_y - desired_image;
  return fr;
}

void check_torque_limits(const Eigen::VectorXd& limit, int n) {
  if (limit.size() != n) {
    throw std::invalid_argument("sensing.torque_limit: has " + std::to_string(limit.size()) +
                                " entries: the arm has " + std::to_string(n) + " joints");
  }
  for (int i = 0; i < n; ++i) {
    if (!(limit[i] > 0)) {
      throw std::invalid_argument("sensing.torque_limit[" + std::to_string(i) + "] = " + format_shortest(limit[i]) +
                                  ": must be > 0 (.inf: no limit)");
    }
  }
}

void update_observer(const SampledSensors& sensors, const TickTiming& r, TargetObserver& observer,
                     std::uint64_t& observed) noexcept {
  // Frame 0 may have been used before it arrived (below): each frame updates the filter once.
  for (std::uint64_t j = sensors.arrived_begin(); j < sensors.arrived_end(); ++j) {
    const CameraFrame& a = sensors.frame(j);
    if (a.lost || j < observed) continue;
    observer.update(a.t, a.p_wo);
    observed = j + 1;
  }
  if (!observer.initialised() && sensors.next_frame() > 0) {
    const CameraFrame& fr = sensors.frame(r.frame);
    observer.update(fr.t, fr.p_wo);
    observed = r.frame + 1;
  }
}

void SampledSensors::count_tick(bool saturated) noexcept {
  if (saturated) ++report_.saturated_ticks;
  ++report_.ticks;
}

}  // namespace visforce
