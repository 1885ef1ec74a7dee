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
  frame_error_.reserve(sensors_.frame_capacity());
  reset();
}

void SpatialSampledController::reset() {
  sensors_.reset();
  frame_error_.clear();
  static_cast<TickTiming&>(last_) = TickTiming{};
  last_.tau.setZero();
  last_.s.setZero();
}

void SpatialSampledController::capture(const Eigen::Vector2d& f, const Eigen::Ref<const Eigen::VectorXd>& q,
                                       bool found) noexcept {
  const CameraFrame& fr = sensors_.capture(Vec2(f[0], f[1]), 0.0, found);
  const WallTask& task = controller_.task();
  const FramePose camera = task.model().frame_pose(RobotFrame::camera, q, scratch_);
  frame_error_.push_back(task.frame_image_error(Eigen::Vector2d(fr.f[0], fr.f[1]), camera));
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
  controller_.update_from_measurements(q, dq, s_F, frame_error_[r.frame], v_o, r.F_reading[0] * n, r.controller);
  r.s = r.controller.task.s;
  r.saturated = clip_torque(r.controller.tau, limit_, r.tau);
  sensors_.count_tick(r.saturated);
  return r;
}

}  // namespace visforce
