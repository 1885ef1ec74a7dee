#include "visforce/chain/chain_sampled_controller.hpp"

#include <cmath>

namespace visforce {

ChainSampledController::ChainSampledController(const ChainController& controller, const SensingOptions& sensing,
                                               const Eigen::VectorXd& torque_limit, double duration)
    : controller_(controller),
      sensors_(sensing, duration),
      limit_(torque_limit),
      last_{TickTiming{}, Eigen::VectorXd::Zero(controller_.arm().dof()), controller_.make_output(), TargetEstimate{}},
      scratch_(controller_.arm().make_data()) {
  check_torque_limits(limit_, controller_.arm().dof());
  const ChainControllerParameters& p = controller_.parameters();
  if (p.target_velocity == TargetVelocity::estimated) {
    const SensingOptions& so = sensors_.sensing();
    observer_.emplace(p.observer, 
                      measurement_noise_of(p.observer, controller_.camera_scale(), so.camera.noise, so.camera.quantization));
  }
  reset();
}

void ChainSampledController::reset() {
  sensors_.reset();
  observed_ = 0;
  if (observer_) observer_->reset();
  last_.estimate = TargetEstimate{};
  static_cast<TickTiming&>(last_) = TickTiming{};
  last_.tau.setZero();
}

void ChainSampledController::capture(const Vec2& f, double theta, const Eigen::Ref<const Eigen::VectorXd>& q,
                                     bool found) noexcept {
  CameraFrame& fr = sensors_.capture(f, theta, found);
  if (observer_) fr.p_wo = controller_.target_measurement(q, fr.f, scratch_);
}

const ChainTickResult& ChainSampledController::tick(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                    const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                    const Vec2& F) noexcept {
  ChainTickResult& r = last_;
  const ChainControllerParameters& p = controller_.parameters();
  const CameraFrame& fr = sensors_.read(F, p.desired_force, p.desired_image, r);
  if (observer_) update_observer(sensors_, r, *observer_, observed_);
  const ChainMeasurement now{r.t, q, dq, r.F_reading, fr.f};
  if (observer_ && observer_->initialised()) {
    r.estimate = observer_->predict(r.t);
    controller_.update_estimated(now, r.s_used, r.estimate, r.controller);
    r.s_used = r.controller.s;  // with image: predicted, ĉ_y in place of the frame's
  } else {
    controller_.update_from_error(now, r.s_used, r.controller);
  }
  r.saturated = clip_torque(r.controller.tau, limit_, r.tau);
  sensors_.count_tick(r.saturated);
  return r;
}

}  // namespace visforce
