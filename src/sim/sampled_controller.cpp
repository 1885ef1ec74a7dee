#include "visforce/sim/sampled_controller.hpp"

namespace visforce {

SampledController::SampledController(const PassivityController& controller, const SensingOptions& sensing,
                                     double duration)
    : controller_(controller), sensors_(sensing, duration) {
  const ControllerParameters& p = controller.parameters();
  if (p.target_velocity == TargetVelocity::estimated) {
    const SensingOptions& o = sensors_.sensing();
    observer_.emplace(p.observer, 
                      measurement_noise_of(p.observer, controller.camera_scale(), o.camera.noise, o.camera.quantization));
  }
  reset();
}

void SampledController::reset() {
  sensors_.reset();
  observed_ = 0;
  // ControllerOutput's members are filled by each update, not default-initialised: left as they are.
  static_cast<TickTiming&>(last_) = TickTiming{};
  last_.tau.setZero();
  last_.estimate = TargetEstimate{};
  if (observer_) observer_->reset();
}

void SampledController::capture(const Vec2& f, const Vec2& q, bool found) noexcept {
  CameraFrame& fr = sensors_.capture(f, q[0] + q[1], found);
  if (observer_) fr.p_wo = controller_.target_measurement(q, fr.f);
}

void SampledController::capture(const Vec2& f, double theta, bool found) noexcept {
  sensors_.capture(f, theta, found);
}

const TickResult& SampledController::tick(const Vec2& q, const Vec2& dq, const Vec2& F) noexcept {
  TickResult& r = last_;
  const ControllerParameters& p = controller_.parameters();
  const CameraFrame& fr = sensors_.read(F, p.desired_force, p.desired_image, r);
  if (observer_) update_observer(sensors_, r, *observer_, observed_);

  const Measurement now{r.t, q, dq, r.F_reading, fr.f};
  if (observer_ && observer_->initialised()) {
    r.estimate = observer_->predict(r.t);
    controller_.update_estimated(now, TwoLinkArm::trig(q), r.s_used, r.estimate, r.controller);
    r.s_used = r.controller.s;  // with image: predicted, ĉ_y in place of the frame's
  } else {
    controller_.update_from_error(now, TwoLinkArm::trig(q), r.s_used, r.controller);
  }
  r.saturated = clip_torque(r.controller.tau, sensors_.sensing().torque_limit, r.tau);
  sensors_.count_tick(r.saturated);
  return r;
}

}  // namespace visforce
