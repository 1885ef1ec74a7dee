#include "visforce/spatial/spatial_sampled_controller.hpp"


namespace visforce {

SpatialSampledController::SpatialSampledController(const SpatialController& controller, const SensingOptions& sensing,
                                                   const Eigen::VectorXd& torque_limit, double duration)
    : controller_(controller),
      sensors_(sensing, duration),
      limit_(torque_limit),
      last_{TickTiming{}, Eigen::VectorXd::Zero(controller.dof()), controller.make_output(), Vector6d::Zero()},
      scratch_(controller.task().model().make_data()) {
  check_torque_limits(limit_, controller_.dof());
  const SpatialControllerParameters& p = controller_.parameters();
  if (p.target_velocity == TargetVelocity::estimated) {
    // σ_m of a frame at the reference height: λ/z_d pixels per metre on the plane.
    const WallTaskParameters& t = controller_.task().parameters();
    observer_.emplace(p.observer, measurement_noise_of(p.observer, t.focal_length / t.reference_depth,
                                                       sensing.camera.noise, sensing.camera.quantization));
  }
  frame_error_.reserve(sensors_.frame_capacity());
  reset();
}

void SpatialSampledController::reset() {
  sensors_.reset();
  frame_error_.clear();
  static_cast<TickTiming&>(last_) = TickTiming{};
  last_.tau.setZero();
  last_.s.setZero();
  last_.estimate = TargetEstimate{};
  last_.estimated = false;
  if (observer_) observer_->reset();
  observed_ = 0;
}

void SpatialSampledController::capture(const Eigen::Vector2d& f, const Eigen::Ref<const Eigen::VectorXd>& q,
                                       bool found) noexcept {
  CameraFrame& fr = sensors_.capture(Vec2(f[0], f[1]), 0.0, found);
  const WallTask& task = controller_.task();
  const FramePose camera = task.model().frame_pose(RobotFrame::camera, q, scratch_);
  const Eigen::Vector2d image(fr.f[0], fr.f[1]);
  frame_error_.push_back(task.frame_image_error(image, camera));
  if (observer_) {
    const Eigen::Vector2d u = task.frame_target(image, camera);
    fr.p_wo = Vec2(u[0], u[1]);
  }
}

void SpatialSampledController::capture_from(FrameSource& source, const Eigen::Ref<const Eigen::VectorXd>& q,
                                            const Eigen::Vector2d& u, const Eigen::Vector2d& f_model,
                                            std::vector<ChainCameraFrameRecord>& frames) noexcept {
  ChainCameraFrameRecord fr;
  fr.j = sensors_.next_frame();
  fr.t = sensors_.capture_time(fr.j);
  fr.q = q;  // the one allocation a frame makes, for its record
  fr.p_wo = Vec2(u[0], u[1]);
  fr.f_model = Vec2(f_model[0], f_model[1]);
  fr.capture = source.capture(fr.j, fr.t, q, fr.p_wo, fr.f_model);
  capture(Eigen::Vector2d(fr.capture.f[0], fr.capture.f[1]), q, fr.capture.found);
  frames.push_back(std::move(fr));
}

const SpatialTickResult& SpatialSampledController::tick(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                        const Eigen::Vector3d& F, const Eigen::Vector2d& v_o) noexcept {
  SpatialTickResult& r = last_;
  const WallTaskParameters& p = controller_.task().parameters();
  const Eigen::Vector3d& n = p.wall.normal;
  // The force sensor reads the normal force: its second channel carries nothing.
  (void)sensors_.read(Vec2(n.dot(F), 0.0), p.desired_force, 0.0, r);
  const double s_F = r.F_reading[0] - p.desired_force;
  r.s_used = Vec2(s_F, 0.0);
  Eigen::Vector2d s_c = frame_error_[r.frame];
  Eigen::Vector2d v = v_o;
  if (observer_) {
    update_observer(sensors_, r, *observer_, observed_);
    r.estimated = observer_->initialised();
    v.setZero();
    if (r.estimated) {
      r.estimate = observer_->predict(r.t);
      v = Eigen::Vector2d(r.estimate.velocity[0], r.estimate.velocity[1]);
      if (controller_.parameters().image == ImageSource::predicted) {
        const FramePose camera = controller_.task().model().frame_pose(RobotFrame::camera, q, scratch_);
        s_c = controller_.task().target_image_error(Eigen::Vector2d(r.estimate.position[0], r.estimate.position[1]), camera);
      }
    }
  }
  controller_.update_from_measurements(q, dq, s_F, s_c, v, r.F_reading[0] * n, r.controller);
  r.s = r.controller.task.s;
  r.saturated = clip_torque(r.controller.tau, limit_, r.tau);
  sensors_.count_tick(r.saturated);
  return r;
}

void SpatialSampledController::estimate_in_world(Eigen::Vector3d& p_o, Eigen::Vector3d& v_o) const noexcept {
  if (!last_.estimated) {
    p_o.setZero();
    v_o.setZero();
    return;
  }
  const WallTaskParameters& t = controller_.task().parameters();
  const auto T = t.R_d.leftCols<2>();
  p_o = t.target_plane.point + T * Eigen::Vector2d(last_.estimate.position[0], last_.estimate.position[1]);
  v_o = T * Eigen::Vector2d(last_.estimate.velocity[0], last_.estimate.velocity[1]);
}

}  // namespace visforce
