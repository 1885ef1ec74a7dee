// The three-dimensional closed loop on MuJoCo, with SpatialController: the planar MuJoCo loop's
// schedule (mujoco/loop_parts.hpp) around the three-dimensional measurement.
#include <algorithm>
#include <cmath>
#include <string>

#include <mujoco/mujoco.h>

#include "mujoco/loop_parts.hpp"
#include "visforce/mujoco/mujoco_handlers.hpp"
#include "visforce/mujoco/mujoco_spatial_plant.hpp"
#include "visforce/sim/monitor.hpp"
#include "visforce/sim/sampled_events.hpp"
#include "visforce/spatial/spatial_sampled_controller.hpp"

namespace visforce {
namespace {

using RowJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;

// The continuous loop's hooks (mujoco_detail::run_segments). Every plant quantity of the sample is
// MuJoCo's; the controller's update is the one SpatialClosedLoop::rhs makes, with MuJoCo's q, q̇ and
// contact force.
class SpatialContinuous {
 public:
  SpatialContinuous(const SpatialClosedLoop& loop, MujocoSpatialModel& P, AssumptionMonitor& watcher,
                    SpatialSimulationResult& r)
      : loop_(loop),
        P_(P),
        watcher_(watcher),
        r_(r),
        n_(P.dof()),
        out_(loop.controller().make_output()),
        jac_tool_(3, n_),
        jac_cam_(3, n_),
        jac_rot_(3, n_),
        J_y_(6, n_),
        M_(n_, n_),
        deficit_(n_),
        product_(n_) {
    integrals_.fill(0.0);
  }

  bool measure(double t) {
    const mjModel* m = P_.model();
    const mjData* d = P_.data();
    const WallTaskParameters& task = loop_.plant().parameters();
    const SpatialControllerParameters& g = loop_.controller().parameters();
    const SpatialOutputWeights& eps = loop_.weights();
    SpatialSample& o = s_;
    o.t = t;
    o.q = Eigen::Map<const Eigen::VectorXd>(d->qpos, n_);
    o.dq = Eigen::Map<const Eigen::VectorXd>(d->qvel, n_);
    o.ddq.setZero(n_);  // MuJoCo's acceleration of the step from t, set once the step is taken
    o.p_o = target_position(task, loop_.parameters().target, t);
    const Vec2 dv = loop_.parameters().target.velocity_at(t);
    o.v_o = Eigen::Vector2d(dv[0], dv[1]);
    o.d = loop_.parameters().disturbance.at(t);
    o.F = P_.wall_force();
    loop_.controller().update(o.q, o.dq, o.p_o, o.v_o, o.F, out_);
    o.xi = out_.xi;
    o.u_xi = out_.u_xi;
    o.u_d = out_.u_d;
    o.tau = out_.tau;
    o.s = out_.task.s;
    o.phi = out_.task.phi;

    // The plant's frames: site_xmat is row-major, so its transpose's map is R.
    const int tool = P_.end_effector_site(), cam = P_.camera_site();
    o.p_tool = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * tool);
    o.p_cam = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * cam);
    const Eigen::Matrix3d R_c = Eigen::Map<const Eigen::Matrix3d>(d->site_xmat + 9 * cam).transpose();
    const Eigen::Vector3d r_o = o.p_o - o.p_cam;
    const double lambda = task.focal_length;
    image_depth_ = R_c.col(2).dot(r_o);
    o.image = (lambda / image_depth_) * Eigen::Vector2d(R_c.col(0).dot(r_o), R_c.col(1).dot(r_o));
    o.height = task.target_plane.normal.dot(o.p_cam - task.target_plane.point);
    o.virtual_image = (lambda / o.height) * Eigen::Vector2d(task.R_d.col(0).dot(r_o), task.R_d.col(1).dot(r_o));
    penetration_ = task.wall.normal.dot(task.wall.point - o.p_tool);
    o.in_contact = P_.has_contact() || penetration_ >= -1e-12;

    // J_y = [nᵀ J_t,v; Tᵀ J_c,v; −R_cᵀ J_ω] from MuJoCo's Jacobians (wall_task.hpp).
    mj_jacSite(m, d, jac_tool_.data(), nullptr, tool);
    mj_jacSite(m, d, jac_cam_.data(), jac_rot_.data(), cam);
    J_y_.row(0) = task.wall.normal.transpose() * jac_tool_;
    J_y_.middleRows<2>(1) = task.R_d.leftCols<2>().transpose() * jac_cam_;
    J_y_.bottomRows<3>() = -R_c.transpose() * jac_rot_;
    o.manipulability = std::sqrt(std::max(0.0, (J_y_ * J_y_.transpose()).determinant()));

    // Lemma 1's storage with MuJoCo's M; the supplies as SpatialClosedLoop::rhs forms them.
    mj_fullM(m, M_.data(), d->qM);
    const WallTaskParameters& cp = loop_.controller().task().parameters();
    const double s_F = o.s[0];
    const Eigen::Vector2d s_c = o.s.segment<2>(1);
    product_.noalias() = M_ * o.xi;  // into the workspace: a MuJoCo step allocates nothing here
    o.V = 0.5 * o.xi.dot(product_) + g.k_F / (2.0 * cp.stiffness) * s_F * s_F +
          cp.reference_depth / (2.0 * cp.focal_length) * s_c.dot(g.K_c.cwiseProduct(s_c)) + g.k_R * o.phi;
    o.uv = out_.u_xi.dot(out_.xi) - out_.JtKs.dot(out_.u_d);
    o.z_norm = std::sqrt(eps.eps_xi.cwiseProduct(o.xi).squaredNorm() + eps.eps_s.cwiseProduct(o.s).squaredNorm());
    o.w_norm2 = o.d.squaredNorm() + o.v_o.squaredNorm();
    double supply = (jac_tool_ * o.xi).dot(o.d) + s_c.dot(g.K_c.cwiseProduct(o.v_o));
    if (g.target_velocity == TargetVelocity::unknown) {
      const Vector6d Bv = loop_.controller().task().target_input() * o.v_o;
      deficit_.noalias() = out_.task.J_y.transpose() * loop_.controller().K_Fc().cwiseProduct(Bv);
      deficit_ = g.K_p.cwiseProduct(deficit_);
      product_.noalias() = out_.task.robot.M * deficit_;
      supply -= o.xi.dot(product_);
    }
    o.supply_w = supply;
    return o.q.allFinite() && o.dq.allFinite() && o.tau.allFinite() && o.s.allFinite() && o.xi.allFinite() &&
           std::isfinite(o.V) && std::isfinite(o.uv) && std::isfinite(o.z_norm) && std::isfinite(o.supply_w);
  }

  // ∫uᵀν, ∫‖z‖², ∫‖w‖², ∫xᵀBw over the step to this sample, by the trapezoidal rule.
  void accumulate() {
    if (have_prev_) {
      const double dt = s_.t - prev_t_;
      const std::array<double, 4> now{s_.uv, s_.z_norm * s_.z_norm, s_.w_norm2, s_.supply_w};
      for (std::size_t k = 0; k < 4; ++k) integrals_[k] += 0.5 * dt * (prev_[k] + now[k]);
    }
    prev_ = {s_.uv, s_.z_norm * s_.z_norm, s_.w_norm2, s_.supply_w};
    prev_t_ = s_.t;
    have_prev_ = true;
    s_.uv_integral = integrals_[0];
    s_.z_energy = integrals_[1];
    s_.w_energy = integrals_[2];
    s_.supply_w_integral = integrals_[3];
  }

  void actuate() {
    mjModel* m = P_.model();
    mjData* d = P_.data();
    for (int i = 0; i < n_; ++i) d->ctrl[i] = s_.tau[i];
    mju_zero(d->qfrc_applied, m->nv);
    if (!s_.d.isZero(0.0)) {
      const mjtNum torque[3] = {0.0, 0.0, 0.0};
      mj_applyFT(m, d, s_.d.data(), torque, d->site_xpos + 3 * P_.end_effector_site(), P_.tip_body(), d->qfrc_applied);
    }
    const Eigen::Vector3d disc = s_.p_o - kTargetDiscHalfHeight * loop_.plant().parameters().wall.normal;
    for (int k = 0; k < 3; ++k) d->mocap_pos[3 * P_.target_mocap() + k] = disc[k];
  }
  double limit_stop(double stop) const { return stop; }
  void before_step(double, double) {}
  void record() {
    s_.ddq = Eigen::Map<const Eigen::VectorXd>(P_.data()->qacc, n_);
    watcher_.watch(s_.t, s_.manipulability, "sqrt det(J_y J_y^T)", s_.in_contact, -penetration_, image_depth_ > 0,
                   Vec2(s_.image[0], s_.image[1]));
    r_.samples.push_back(s_);
  }

  const SpatialSample& last() const { return s_; }
  SpatialSample& sample() { return s_; }
  SpatialSimulationResult& result() { return r_; }
  /// The state's integrals, after q and q̇: 2n + 4 entries with the last sample's q, q̇.
  SpatialState state() const {
    SpatialState x(static_cast<std::size_t>(2 * n_ + 4), 0.0);
    for (int i = 0; i < n_; ++i) {
      x[static_cast<std::size_t>(i)] = s_.q[i];
      x[static_cast<std::size_t>(n_ + i)] = s_.dq[i];
    }
    for (std::size_t k = 0; k < 4; ++k) x[static_cast<std::size_t>(2 * n_) + k] = integrals_[k];
    return x;
  }

 private:
  const SpatialClosedLoop& loop_;
  MujocoSpatialModel& P_;
  AssumptionMonitor& watcher_;
  SpatialSimulationResult& r_;
  const int n_;
  SpatialControllerOutput out_;
  RowJacobian jac_tool_, jac_cam_, jac_rot_;
  TaskJacobian6 J_y_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M_;
  Eigen::VectorXd deficit_, product_;  // K_p J_yᵀK_Fc B_o v_o, and M times a vector
  SpatialSample s_;
  double image_depth_ = 0, penetration_ = 0;
  std::array<double, 4> integrals_{}, prev_{};
  double prev_t_ = 0;
  bool have_prev_ = false;
};

// The sampled loop's hooks (run_segments<true>): the continuous loop's measurement at each step end,
// SpatialSampledController's frames (the image from MuJoCo's camera pose, the encoders with it) and
// ticks, its held torque in ctrl, as the planar chain's MuJoCo plant runs ChainSampledController.
class SpatialSampled {
 public:
  SpatialSampled(const SpatialScenario& sc, SpatialContinuous& base, const SpatialClosedLoop& loop,
                 AssumptionMonitor& watcher, FrameSource* source, std::vector<ChainCameraFrameRecord>& frames)
      : base_(base),
        task_(loop.plant().parameters()),
        source_(source),
        frames_(frames),
        n_(loop.dof()),
        sampled_(loop.controller(), *sc.sensing, sc.torque_limit, sc.simulation.duration),
        events_(*sc.sensing, sc.torque_limit, watcher),
        tau_(Eigen::VectorXd::Zero(n_)) {
    if (source_) frames_.reserve(sampled_.sensors().frame_capacity());
  }

  const SpatialSampledController& sampled() const { return sampled_; }

  void measure(double t) { finite_ = base_.measure(t); }
  // The frames due at t (each at the first step at or after its t_j), then the tick due at t.
  bool act(double t) {
    const double tol = kScheduleTolerance;
    const SpatialSample& now = base_.last();
    const SampledSensors& sensors = sampled_.sensors();
    while (sensors.capture_time(sensors.next_frame()) <= t + tol) {
      if (source_) {
        sampled_.capture_from(*source_, now.q, target_coordinates(task_, now.p_o), now.image, frames_);
      } else {
        sampled_.capture(now.image, now.q);
      }
    }
    if (sensors.tick_time(sensors.next_tick()) > t + tol) return true;
    const SpatialTickResult& k = sampled_.tick(now.q, now.dq, now.F, now.v_o);
    tau_ = k.tau;
    events_.watch(k, k.controller.tau);
    return true;
  }
  void fill() {
    SpatialSample& s = base_.sample();
    s.tau = tau_;
    s.s_used = sampled_.last_tick().s;
    s.frame_age = sampled_.last_tick().frame_age;
    sampled_.estimate_in_world(s.p_o_hat, s.v_o_hat);
  }
  bool finite() const { return finite_ && tau_.allFinite(); }
  void accumulate() { base_.accumulate(); }
  void actuate() { base_.actuate(); }
  double next_tick_time() const { return sampled_.sensors().tick_time(sampled_.sensors().next_tick()); }
  void before_step(double, double) {}
  void record() { base_.record(); }
  bool rates_bounded(double t) { return events_.rates_bounded(t, base_.sample().dq); }

 private:
  SpatialContinuous& base_;
  const WallTaskParameters& task_;  // the plant's: the target's plane coordinates for the source
  FrameSource* source_;
  std::vector<ChainCameraFrameRecord>& frames_;
  const int n_;
  SpatialSampledController sampled_;
  SampledEventWatch events_;
  Eigen::VectorXd tau_;
  bool finite_ = true;
};

}  // namespace

SpatialSimulationResult simulate_mujoco(const SpatialScenario& sc, MujocoSpatialModel& P, const SpatialClosedLoop& loop,
                                        MujocoSpatialRunInfo* info_out, FrameSource* source) {
  const mujoco_detail::HandlerScope handlers;
  take_mujoco_warnings();
  check(sc.simulation);
  if (loop.dof() != P.dof()) {
    throw std::invalid_argument("the loop's arm has " + std::to_string(loop.dof()) + " joints, the MuJoCo model's " +
                                std::to_string(P.dof()));
  }
  if (!sc.sensing && loop.controller().parameters().target_velocity == TargetVelocity::estimated) {
    throw std::invalid_argument(kEstimatedNeedsSampling);
  }
  SpatialSimulationResult r;
  MujocoSpatialRunInfo info;
  const SimulationOptions& o = sc.simulation;
  AssumptionMonitor watcher(o.singular_det, 0.0, "MuJoCo's unilateral contact", r.events, r.status, "n^T(p_w - p_t)");
  r.samples.reserve(output_sample_count(o));
  SpatialContinuous hooks(loop, P, watcher, r);
  const auto start = [&] { P.set_state(sc.q0, sc.dq0); };
  const std::vector<double> ends = segment_ends(loop.parameters(), o.duration);
  bool ok = true;
  if (sc.sensing) {
    check(*sc.sensing);
    if (const std::string problem = mujoco_timestep_problem(*sc.sensing, sc.mujoco.timestep); !problem.empty()) {
      throw std::invalid_argument(problem);
    }
    SpatialSampled sampled(sc, hooks, loop, watcher, source, r.camera_frames);
    ok = mujoco_detail::run_segments<true>(sampled, P, o, sc.mujoco.timestep, ends, watcher, info, r.steps, start);
    r.sensing = sampled.sampled().sensors().report();
    r.estimated = sampled.sampled().observer().has_value();
    SampledEventWatch::finish(r.events, r.sensing);
  } else {
    ok = mujoco_detail::run_segments<false>(hooks, P, o, sc.mujoco.timestep, ends, watcher, info, r.steps, start);
  }
  // The final state: MuJoCo's q, q̇ and the integrals, at the last recorded sample after a failure.
  info.final_sample = !ok && !r.samples.empty() ? r.samples.back() : hooks.last();
  r.final_time = info.final_sample.t;
  r.final_state = hooks.state();
  if (!ok && !r.samples.empty()) {
    const SpatialSample& f = info.final_sample;
    const int n = P.dof();
    for (int i = 0; i < n; ++i) {
      r.final_state[static_cast<std::size_t>(i)] = f.q[i];
      r.final_state[static_cast<std::size_t>(n + i)] = f.dq[i];
    }
    r.final_state[static_cast<std::size_t>(2 * n)] = f.uv_integral;
    r.final_state[static_cast<std::size_t>(2 * n + 1)] = f.z_energy;
    r.final_state[static_cast<std::size_t>(2 * n + 2)] = f.w_energy;
    r.final_state[static_cast<std::size_t>(2 * n + 3)] = f.supply_w_integral;
  }
  if (info_out) *info_out = std::move(info);
  return r;
}

}  // namespace visforce
