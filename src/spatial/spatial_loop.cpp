#include "visforce/spatial/spatial_loop.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sim/integrate.hpp"
#include "visforce/sim/monitor.hpp"

namespace visforce {

Eigen::Vector3d SpatialDisturbance::at(double t) const {
  if (!(t >= interval[0] && t < interval[1])) return Eigen::Vector3d::Zero();
  return frequency == 0.0 ? force : Eigen::Vector3d(force * std::sin(2.0 * std::numbers::pi * frequency * t));
}

Eigen::Vector3d target_position(const WallTaskParameters& task, const TargetMotion& target, double t) {
  const Vec2 uv = target.position_at(t);
  return task.target_plane.point + task.R_d.col(0) * uv[0] + task.R_d.col(1) * uv[1];
}

Eigen::Vector2d target_coordinates(const WallTaskParameters& task, const Eigen::Vector3d& p_o) {
  return task.R_d.leftCols<2>().transpose() * (p_o - task.target_plane.point);
}

SpatialClosedLoop::SpatialClosedLoop(WallTask plant, const SpatialPlantParameters& parameters,
                                     SpatialController controller, SpatialOutputWeights weights)
    : plant_(std::move(plant)), p_(parameters), controller_(std::move(controller)), weights_(std::move(weights)) {
  if (controller_.dof() != plant_.dof()) {
    throw std::invalid_argument("the controller's arm has " + std::to_string(controller_.dof()) +
                                " joints, the plant's " + std::to_string(plant_.dof()));
  }
  if (weights_.eps_xi.size() != plant_.dof()) {
    throw std::invalid_argument("eps_xi: has " + std::to_string(weights_.eps_xi.size()) +
                                " entries, must have one per joint (" + std::to_string(plant_.dof()) + ")");
  }
}

SpatialLoopWorkspace SpatialClosedLoop::make_workspace() const {
  const Eigen::Index n = dof();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  SpatialLoopWorkspace w{plant_.make_data(), controller_.make_output(), zero, zero, zero, zero, zero, zero,
                         Eigen::LLT<Eigen::MatrixXd>(n), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                         Eigen::Vector2d::Zero()};
  // An LLT never computed reads an indeterminate status when moved: compute it once here.
  w.llt.compute(Eigen::MatrixXd::Identity(n, n));
  return w;
}

SpatialState SpatialClosedLoop::initial_state(const Eigen::VectorXd& q0, const Eigen::VectorXd& dq0) const {
  const auto n = static_cast<std::size_t>(dof());
  if (q0.size() != dof() || dq0.size() != dof()) {
    throw std::invalid_argument("initial q and dq: must have one entry per joint (" + std::to_string(n) + ")");
  }
  SpatialState x(2 * n + 4, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = q0[static_cast<Eigen::Index>(i)];
    x[n + i] = dq0[static_cast<Eigen::Index>(i)];
  }
  return x;
}

void SpatialClosedLoop::core(double t, const SpatialState& x, SpatialLoopWorkspace& w,
                             const Eigen::VectorXd* held) const noexcept {
  const Eigen::Index n = dof();
  for (Eigen::Index i = 0; i < n; ++i) {
    w.q[i] = x[static_cast<std::size_t>(i)];
    w.dq[i] = x[static_cast<std::size_t>(n + i)];
  }
  w.p_o = target_position(plant_.parameters(), p_.target, t);
  const Vec2 dv = p_.target.velocity_at(t);
  w.v_o = Eigen::Vector2d(dv[0], dv[1]);
  w.d = p_.disturbance.at(t);
  plant_.evaluate(w.q, w.dq, w.p_o, w.plant);
  controller_.update(w.q, w.dq, w.p_o, w.v_o, w.plant.force, w.controller);

  // (3) with the wall and the disturbance at the tool: M q̈ = τ + J_t,vᵀ(F + d) − C(q, q̇) q̇ − g.
  const RobotModel& model = plant_.model();
  RobotData& r = w.plant.robot;
  w.rhs = held ? *held : w.controller.tau;
  w.rhs.noalias() += w.plant.J_tool.topRows<3>().transpose() * (w.plant.force + w.d);
  w.rhs -= model.bias(w.q, w.dq, r);
  w.rhs -= model.gravity(w.q, r);
  w.llt.compute(model.mass_matrix(w.q, r));
  w.ddq = w.llt.solve(w.rhs);
}

void SpatialClosedLoop::rhs(const SpatialState& x, SpatialState& dxdt, double t, SpatialLoopWorkspace& w) const noexcept {
  derivative(x, dxdt, t, w, nullptr);
}

void SpatialClosedLoop::rhs(const SpatialState& x, SpatialState& dxdt, double t, const Eigen::VectorXd& tau,
                            SpatialLoopWorkspace& w) const noexcept {
  derivative(x, dxdt, t, w, &tau);
}

void SpatialClosedLoop::derivative(const SpatialState& x, SpatialState& dxdt, double t, SpatialLoopWorkspace& w,
                                   const Eigen::VectorXd* held) const noexcept {
  core(t, x, w, held);
  const auto n = static_cast<std::size_t>(dof());
  for (std::size_t i = 0; i < n; ++i) {
    dxdt[i] = w.dq[static_cast<Eigen::Index>(i)];
    dxdt[n + i] = w.ddq[static_cast<Eigen::Index>(i)];
  }
  const SpatialControllerOutput& c = w.controller;
  const Vector6d& s = c.task.s;
  const Eigen::Vector2d& K_c = controller_.parameters().K_c;
  dxdt[2 * n] = c.u_xi.dot(c.xi) - c.JtKs.dot(c.u_d);
  dxdt[2 * n + 1] = weights_.eps_xi.cwiseProduct(c.xi).squaredNorm() + weights_.eps_s.cwiseProduct(s).squaredNorm();
  dxdt[2 * n + 2] = w.d.squaredNorm() + w.v_o.squaredNorm();
  double supply = (w.plant.J_tool.topRows<3>() * c.xi).dot(w.d) + s.segment<2>(1).dot(K_c.cwiseProduct(w.v_o));
  if (controller_.parameters().target_velocity == TargetVelocity::unknown) {
    // The torque the implementable law leaves out, with the controller's M (its update's).
    const Vector6d Bv = controller_.task().target_input() * w.v_o;
    w.deficit_rate.noalias() = c.task.J_y.transpose() * controller_.K_Fc().cwiseProduct(Bv);
    w.deficit_rate = controller_.parameters().K_p.cwiseProduct(w.deficit_rate);
    w.deficit.noalias() = c.task.robot.M * w.deficit_rate;
    supply -= c.xi.dot(w.deficit);
  }
  dxdt[2 * n + 3] = supply;
}

void SpatialClosedLoop::evaluate(double t, const SpatialState& x, SpatialLoopWorkspace& w, SpatialSample& out) const noexcept {
  fill(t, x, w, nullptr, out);
}

void SpatialClosedLoop::evaluate(double t, const SpatialState& x, const Eigen::VectorXd& tau, SpatialLoopWorkspace& w,
                                 SpatialSample& out) const noexcept {
  fill(t, x, w, &tau, out);
}

void SpatialClosedLoop::fill(double t, const SpatialState& x, SpatialLoopWorkspace& w, const Eigen::VectorXd* held,
                             SpatialSample& out) const noexcept {
  SpatialState dxdt(x.size());
  derivative(x, dxdt, t, w, held);
  const SpatialControllerOutput& c = w.controller;
  const WallTaskParameters& cp = controller_.task().parameters();
  const SpatialControllerParameters& g = controller_.parameters();
  const auto n = static_cast<std::size_t>(dof());
  out.t = t;
  out.q = w.q;
  out.dq = w.dq;
  out.ddq = w.ddq;
  out.xi = c.xi;
  out.u_xi = c.u_xi;
  out.u_d = c.u_d;
  out.tau = held ? *held : c.tau;
  out.s = c.task.s;
  out.p_tool = w.plant.tool.p;
  out.p_cam = w.plant.camera.p;
  out.p_o = w.p_o;
  out.F = w.plant.force;
  out.d = w.d;
  out.v_o = w.v_o;
  out.image = w.plant.image;
  out.virtual_image = w.plant.virtual_image;
  out.height = w.plant.height;
  out.phi = c.task.phi;
  const double s_F = out.s[0];
  const Eigen::Vector2d s_c = out.s.segment<2>(1);
  const Eigen::MatrixXd& M = plant_.model().mass_matrix(w.q, w.plant.robot);
  out.V = 0.5 * c.xi.dot(M * c.xi) + g.k_F / (2.0 * cp.stiffness) * s_F * s_F +
          cp.reference_depth / (2.0 * cp.focal_length) * s_c.dot(g.K_c.cwiseProduct(s_c)) + g.k_R * c.task.phi;
  out.uv = dxdt[2 * n];
  out.z_norm = std::sqrt(dxdt[2 * n + 1]);
  out.w_norm2 = dxdt[2 * n + 2];
  out.supply_w = dxdt[2 * n + 3];
  out.uv_integral = x[2 * n];
  out.z_energy = x[2 * n + 1];
  out.w_energy = x[2 * n + 2];
  out.supply_w_integral = x[2 * n + 3];
  out.manipulability = std::sqrt(std::max(0.0, (w.plant.J_y * w.plant.J_y.transpose()).determinant()));
  out.in_contact = plant_.parameters().contact == ContactModel::bilateral || w.plant.penetration >= 0;
}

namespace {

struct SpatialSystem {
  const SpatialClosedLoop& loop;
  SpatialLoopWorkspace& workspace;
  void operator()(const SpatialState& x, SpatialState& dxdt, double t) const noexcept { loop.rhs(x, dxdt, t, workspace); }
};

bool finite(const SpatialSample& s) {
  return s.q.allFinite() && s.dq.allFinite() && s.ddq.allFinite() && s.tau.allFinite() && s.s.allFinite() &&
         std::isfinite(s.V) && std::isfinite(s.uv) && std::isfinite(s.z_norm);
}

}  // namespace

std::vector<double> segment_ends(const SpatialPlantParameters& p, double duration) {
  PlantParameters breaks;  // segment_ends() reads the target motion and the disturbance's interval alone
  breaks.target = p.target;
  breaks.disturbance.interval = p.disturbance.interval;
  breaks.disturbance.force = p.disturbance.force.isZero(0.0) ? Vec2::Zero() : Vec2(1.0, 0.0);
  return segment_ends(breaks, duration);
}

SpatialSimulationResult simulate(const SpatialClosedLoop& loop, const SpatialState& x0, const SimulationOptions& o) {
  check(o);
  if (loop.controller().parameters().target_velocity == TargetVelocity::estimated) {
    throw std::invalid_argument(kEstimatedNeedsSampling);
  }
  if (x0.size() != static_cast<std::size_t>(2 * loop.dof() + 4)) {
    throw std::invalid_argument("the initial state has " + std::to_string(x0.size()) + " entries: the loop's has " +
                                std::to_string(2 * loop.dof() + 4) + " (q, dq and the four integrals)");
  }
  SpatialSimulationResult r;
  SpatialLoopWorkspace w = loop.make_workspace();
  // The monitor's contact is the wall's: its surface at 0 and the tool at −δ, so that x0 − x = δ.
  auto rec = integrate::grid_recorder<SpatialState, SpatialSample>(
      o, r, AssumptionMonitor(o.singular_det, 0.0, "the wall", r.events, r.status, "n^T(p_w - p_t)"),
      [&](double t, const SpatialState& x, SpatialSample& s) { loop.evaluate(t, x, w, s); }, finite,
      [&w](AssumptionMonitor& m, const SpatialSample& s) {
        m.watch(s.t, s.manipulability, "sqrt det(J_y J_y^T)", s.in_contact, -w.plant.penetration,
                w.plant.image_depth > 0, Vec2(s.image[0], s.image[1]));
      });
  integrate::run(SpatialSystem{loop, w}, x0, o, segment_ends(loop.parameters(), o.duration), rec, r);
  return r;
}

}  // namespace visforce
