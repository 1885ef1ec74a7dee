// The closed loop on the MuJoCo model of a URDF arm, with the chain's ChainController: the two-link
// MuJoCo loop's schedule (mujoco/loop_parts.hpp) around the chain's measurement.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

#include "mujoco/loop_parts.hpp"
#include "sim/rendered_frames.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/storage.hpp"
#include "visforce/mujoco/mujoco_chain_plant.hpp"
#include "visforce/mujoco/mujoco_handlers.hpp"
#include "visforce/chain/chain_sampled_controller.hpp"
#include "visforce/sim/monitor.hpp"
#include "visforce/sim/sampled_events.hpp"

namespace visforce {
namespace {

using RowJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;

// The estimated loop's observer in the continuous loop on a URDF arm, as the two-link MuJoCo loop's:
// frames of the exact image and the encoders at t_j = j / observer.rate, each a step end (the steps
// are shortened to land there).
class ChainContinuousObserver {
 public:
  explicit ChainContinuousObserver(const ChainController& controller)
      : controller_(controller),
        observer_(controller.parameters().observer,
                  measurement_noise_of(controller.parameters().observer, controller.camera_scale(), 0.0, 0.0)),
        scratch_(controller.arm().make_data()) {}

  const TargetObserver& observer() const { return observer_; }
  double next_frame_time() const { return static_cast<double>(frames_) / observer_.parameters().rate; }

  /// The frames due at t (t_j <= t + 1e-9) from the sample's q and image f, then the estimate
  /// predicted to t.
  TargetEstimate at(double t, const ChainSample& s) noexcept {
    while (next_frame_time() <= t + kScheduleTolerance) {
      observer_.update(next_frame_time(), controller_.target_measurement(s.q, s.f, scratch_));
      ++frames_;
    }
    return observer_.predict(t);
  }

 private:
  const ChainController& controller_;
  TargetObserver observer_;
  PlanarChainData scratch_;
  std::uint64_t frames_ = 0;
};

// The continuous loop's hooks on a URDF arm (run_continuous). Every quantity of the sample is
// MuJoCo's: q, q̇, the tool's and the camera frame's poses and Jacobians, M(q), the contact force;
// the image (4) from the camera frame's pose in MuJoCo, as ChainClosedLoop forms it from the chain's.
class ChainContinuous {
 public:
  /// `observer`: the continuous estimated loop's (none in the sampled loop, whose controller has
  /// its own).
  ChainContinuous(const Scenario& sc, MujocoChainModel& P, const ChainController& controller, AssumptionMonitor& watcher,
                  ChainSimulationResult& r, ChainContinuousObserver* observer = nullptr)
      : sc_(sc),
        P_(P),
        controller_(controller),
        camera_(sc.plant.camera),
        watcher_(watcher),
        r_(r),
        observer_(observer),
        n_(P.dof()),
        out_(controller.make_output()),
        jac_tool_(3, n_),
        jac_cam_(3, n_),
        J_y_(2, n_),
        M_(n_, n_),
        JtKs_(n_),
        integrals_(ChainState(static_cast<std::size_t>(2 * n_ + 3), 0.0), static_cast<std::size_t>(2 * n_)) {}

  bool measure(double t) {
    const mjModel* m = P_.model();
    const mjData* d = P_.data();
    ChainSample& o = s_;
    o.t = t;
    o.q = Eigen::Map<const Eigen::VectorXd>(d->qpos, n_);
    o.dq = Eigen::Map<const Eigen::VectorXd>(d->qvel, n_);
    o.ddq.setZero(n_);  // MuJoCo's acceleration of the step from t, set once the step is taken
    const mjtNum* p_tool = d->site_xpos + 3 * P_.end_effector_site();
    const mjtNum* p_cam = d->xpos + 3 * P_.camera_body();
    // xmat is row-major: the camera frame's x axis in Σ_w is its first column, (R00, R10).
    const mjtNum* R = d->xmat + 9 * P_.camera_body();
    const double cos_theta = R[0], sin_theta = R[3];
    o.p_tool = Vec2(p_tool[0], p_tool[1]);
    o.p_cam = Vec2(p_cam[0], p_cam[1]);
    o.theta = std::atan2(sin_theta, cos_theta);
    mj_jacSite(m, d, jac_tool_.data(), nullptr, P_.end_effector_site());
    mj_jacBody(m, d, jac_cam_.data(), nullptr, P_.camera_body());
    // J_y = [e_xᵀ J_tool; e_yᵀ J_cam] (chain/planar_chain.hpp).
    J_y_.row(0) = jac_tool_.row(0);
    J_y_.row(1) = jac_cam_.row(1);
    o.p_wo = sc_.plant.target.position_at(t);
    o.dp_wo = sc_.plant.target.velocity_at(t);
    o.d = sc_.plant.disturbance.at(t);
    o.F = P_.contact_force();
    // As on the two-link plant: MuJoCo's contact, or the tool on or behind the surface.
    o.in_contact = P_.has_contact() || P_.wall_surface() - o.p_tool[0] >= -1e-12;
    const Mat2 R_image = rotation(cos_theta, sin_theta);
    o.f = camera_.image(R_image, o.p_cam, o.p_wo);
    o.c = Camera::virtual_image(R_image, o.f);
    o.in_image = camera_.in_image(o.f);

    const ChainMeasurement measured{t, o.q, o.dq, o.F, o.f};
    if (observer_) {
      // o.s is the true image's s: update_estimated replaces its c_y with the prediction when asked to.
      const TargetEstimate e = observer_->at(t, o);
      const Vec2 s_true(o.F[0] - controller_.parameters().desired_force, o.c[1] - controller_.parameters().desired_image);
      controller_.update_estimated(measured, s_true, e, out_);
      o.p_wo_hat = e.position;
      o.dp_wo_hat = e.velocity;
    } else {
      controller_.update(measured, out_);
    }
    mujoco_detail::take_controller_output(o, out_);

    // Storage, supply and the L2 quantities with MuJoCo's M and J_y and the controller's gains, as the
    // two-link MuJoCo loop forms them.
    const Vec2& K_Fc = controller_.parameters().K_Fc;
    mj_fullM(m, M_.data(), d->qM);
    o.V = storage_function(M_, o.xi, o.s, K_Fc, sc_.plant.wall.stiffness[0], camera_.scale());
    JtKs_.noalias() = J_y_.transpose() * K_Fc.cwiseProduct(o.s);
    o.uv = supply_rate_from<Eigen::VectorXd>(JtKs_, o.xi, o.u_xi, o.u_d);
    o.z_norm = std::sqrt(controlled_output_squared_norm(sc_.urdf_arm->eps_xi, sc_.weights.eps_s, o.xi, o.s));
    o.w_norm2 = disturbance_vector(o.d, o.dp_wo).squaredNorm();
    o.manipulability = std::sqrt(std::max(0.0, (J_y_ * J_y_.transpose()).determinant()));
    return o.q.allFinite() && o.dq.allFinite() && o.tau.allFinite() && o.s.allFinite() && o.xi.allFinite() &&
           std::isfinite(o.V) && std::isfinite(o.uv) && std::isfinite(o.z_norm);
  }
  void accumulate() { integrals_.add(s_); }
  void actuate() {
    mjData* d = P_.data();
    for (int i = 0; i < n_; ++i) d->ctrl[i] = s_.tau[i];
    mujoco_detail::apply_disturbance_and_target(P_, s_.d, s_.p_wo);
  }
  double limit_stop(double stop) const { return observer_ ? std::min(stop, observer_->next_frame_time()) : stop; }
  void before_step(double t, double next) {
    if (observer_) r_.observer->add_velocity_error(sc_.plant.target, observer_->observer(), t, next);
  }
  void record() {
    s_.ddq = Eigen::Map<const Eigen::VectorXd>(P_.data()->qacc, n_);
    watcher_.watch(s_.t, s_.manipulability, "sqrt det(J_y J_y^T)", s_.in_contact, s_.p_tool[0], s_.in_image, s_.f);
    r_.samples.push_back(s_);
    if (observer_) note_estimate();
  }
  /// The estimated loop's largest position error so far, with the sample's estimate.
  void note_estimate() {
    r_.observer->max_position_error = std::max(r_.observer->max_position_error, (s_.p_wo - s_.p_wo_hat).norm());
  }
  ChainSimulationResult& result() { return r_; }

  const ChainSample& last() const { return s_; }
  ChainSample& sample() { return s_; }
  const ChainState& integrals() const { return integrals_.state(); }

 private:
  const Scenario& sc_;
  MujocoChainModel& P_;
  const ChainController& controller_;
  const Camera camera_;
  AssumptionMonitor& watcher_;
  ChainSimulationResult& r_;
  ChainContinuousObserver* observer_;
  const int n_;
  ChainControllerOutput out_;
  RowJacobian jac_tool_, jac_cam_;
  Eigen::Matrix<double, 2, Eigen::Dynamic> J_y_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M_;
  Eigen::VectorXd JtKs_;
  ChainSample s_;
  mujoco_detail::StepIntegrals<ChainSample, ChainState> integrals_;
};

// The sampled loop's hooks on a URDF arm (run_sampled): the continuous loop's measurement at each
// step end, ChainSampledController's frames and ticks, its held torque in ctrl, as the two-link
// MuJoCo plant's sampled loop runs SampledController. With a `source` (a rendered camera) each frame
// comes from it, posed from MuJoCo's state at the step end where it is captured.
class ChainSampled {
 public:
  ChainSampled(const Scenario& sc, ChainContinuous& base, const ChainController& controller, AssumptionMonitor& watcher,
               FrameSource* source)
      : sc_(sc),
        base_(base),
        n_(controller.arm().dof()),
        sampled_(controller, *sc.sensing, sc.urdf_arm->torque_limit, sc.simulation.duration),
        events_(*sc.sensing, sc.urdf_arm->torque_limit, watcher),
        tau_(Eigen::VectorXd::Zero(n_)) {
    if (!source) return;
    ChainCameraFrameRecord blank;
    blank.q = Eigen::VectorXd::Zero(n_);
    rendered_.emplace(*source, base.result().camera_frames, sampled_.sensors().frame_capacity(), blank);
  }

  const ChainSampledController& sampled() const { return sampled_; }

  void measure(double t) { finite_ = base_.measure(t); }
  // The frames due at t (t_j <= t + 1e-9: each at the first step at or after its t_j), from MuJoCo's
  // state, then the tick due at t. False when the run stops: a rendered frame 0 without the target.
  bool act(double t) {
    const double tol = kScheduleTolerance;
    const ChainSample& now = base_.last();
    const SampledSensors& sensors = sampled_.sensors();
    while (sensors.capture_time(sensors.next_frame()) <= t + tol) {
      if (!rendered_) {
        sampled_.capture(now.f, now.theta, now.q);
        continue;
      }
      const std::uint64_t j = sensors.next_frame();
      const ChainCameraFrameRecord& fr =
          rendered_->capture(j, sensors.capture_time(j), now.q, now.theta, now.p_wo, now.f);
      sampled_.capture(fr.capture.f, now.theta, now.q, fr.capture.found);
      if (!events_.frame_found(fr)) return false;
    }
    if (sensors.tick_time(sensors.next_tick()) > t + tol) return true;
    const ChainTickResult& k = sampled_.tick(now.q, now.dq, now.F);
    tau_ = k.tau;
    events_.watch(k, k.controller.tau);
    return true;
  }
  // The sample's sampled columns: the held torque and the last tick's s and frame age.
  void fill() {
    ChainSample& s = base_.sample();
    s.tau = tau_;
    s.s_used = sampled_.last_tick().s_used;
    s.frame_age = sampled_.last_tick().frame_age;
    if (const TargetObserver* o = observer()) mujoco_detail::set_estimate(s, *o);
  }
  const TargetObserver* observer() const { return mujoco_detail::initialised(sampled_.observer()); }
  bool finite() const { return finite_ && tau_.allFinite(); }
  void accumulate() { base_.accumulate(); }
  void actuate() { base_.actuate(); }
  double next_tick_time() const { return sampled_.sensors().tick_time(sampled_.sensors().next_tick()); }
  // The estimate over the step is one prediction: the observer changes at ticks only.
  void before_step(double t, double next) {
    ChainSimulationResult& r = base_.result();
    if (r.observer && observer()) r.observer->add_velocity_error(sc_.plant.target, *observer(), t, next);
  }
  void record() {
    base_.record();
    if (base_.result().observer && observer()) base_.note_estimate();
  }
  bool rates_bounded(double t) {
    return events_.rates_bounded(t, Eigen::Map<const Eigen::VectorXd>(base_.sample().dq.data(), n_));
  }
  // The rendered frames' list down to those captured.
  void finish() {
    if (rendered_) rendered_->finish();
  }

 private:
  const Scenario& sc_;
  ChainContinuous& base_;
  const int n_;
  ChainSampledController sampled_;
  SampledEventWatch events_;
  std::optional<sim_detail::RenderedFrames<ChainCameraFrameRecord>> rendered_;  // none: the model's image
  Eigen::VectorXd tau_;
  bool finite_ = true;
};

}  // namespace

ChainSimulationResult simulate_mujoco(const Scenario& sc, MujocoChainModel& P, const ChainController& controller,
                                      MujocoChainRunInfo* info_out, FrameSource* source) {
  const mujoco_detail::HandlerScope handlers;
  take_mujoco_warnings();
  check(sc.simulation);
  const UrdfArm& u = *sc.urdf_arm;
  ChainSimulationResult r;
  MujocoChainRunInfo info;
  const SimulationOptions& o = sc.simulation;
  AssumptionMonitor watcher(o.singular_det, P.wall_surface(), "MuJoCo's unilateral contact", r.events, r.status);
  r.samples.reserve(output_sample_count(o));
  const bool estimated = controller.parameters().target_velocity == TargetVelocity::estimated;
  std::optional<ChainContinuousObserver> observer;
  if (estimated) r.observer.emplace();
  if (estimated && !sc.sensing) observer.emplace(controller);
  ChainContinuous loop(sc, P, controller, watcher, r, observer ? &*observer : nullptr);
  const auto start = [&] { P.set_state(u.q0, u.dq0); };
  bool ok = true;
  if (sc.sensing) {
    check(*sc.sensing);
    if (const std::string problem = mujoco_timestep_problem(*sc.sensing, sc.mujoco.timestep); !problem.empty()) {
      throw std::invalid_argument(problem);
    }
    ChainSampled sampled(sc, loop, controller, watcher, source);
    ok = mujoco_detail::run_sampled(sampled, P, sc, watcher, info, r.steps, start);
    r.sensing = sampled.sampled().sensors().report();
    sampled.finish();
    SampledEventWatch::finish(r.events, r.sensing);
    if (r.observer) r.observer->updates = sampled.sampled().observer()->updates();
  } else {
    ok = mujoco_detail::run_continuous(loop, P, sc, watcher, info, r.steps, start);
    if (observer) r.observer->updates = observer->observer().updates();
  }
  // The final state: q, q̇ from MuJoCo and the integrals, at the last recorded sample after a failure.
  info.final_sample = !ok && !r.samples.empty() ? r.samples.back() : loop.last();
  const ChainSample& f = info.final_sample;
  r.final_time = f.t;
  r.final_state = loop.integrals();
  const int n = P.dof();
  for (int i = 0; i < n; ++i) {
    r.final_state[static_cast<std::size_t>(i)] = f.q[i];
    r.final_state[static_cast<std::size_t>(n + i)] = f.dq[i];
  }
  r.rhs_evaluations = r.steps;  // one controller update and one MuJoCo step each
  if (info_out) *info_out = std::move(info);
  return r;
}

}  // namespace visforce
