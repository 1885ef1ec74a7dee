// The equilibrium of a three-dimensional scenario, its sampled loop linearised there and the
// monodromy on the quotient by the self-motion (analysis/spatial_margins.hpp).
#include "visforce/analysis/spatial_margins.hpp"

#if VISFORCE_HAS_URDF
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/SVD>

#include "analysis/at_rest.hpp"
#include "analysis/monodromy_of.hpp"
#include "core/format.hpp"

namespace visforce {
namespace {

using analysis_detail::kMaxGaussNewtonStep;
using analysis_detail::kMaxGaussNewtonSteps;
using analysis_detail::vector_text;

// The scenario with the target at rest where the run ends and no disturbance.
SpatialScenario at_rest(const SpatialScenario& sc) {
  SpatialScenario r = sc;
  const Vec2 p = sc.plant.target.position_at(sc.simulation.duration);
  r.plant.target = TargetMotion{};
  r.plant.target.kind = TargetMotionKind::static_target;
  r.plant.target.position = p;
  r.plant.disturbance = SpatialDisturbance{};
  return r;
}

}  // namespace

SpatialEquilibrium spatial_equilibrium(const SpatialScenario& scenario) {
  const SpatialScenario sc = at_rest(scenario);
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  const WallTask& task = loop.plant();
  const int n = loop.dof();
  SpatialEquilibrium e;
  e.p_o = target_position(task.parameters(), sc.plant.target, 0.0);
  WallTaskData d = task.make_data();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd q = sc.q0;
  const auto residual = [&](const Eigen::VectorXd& at) {
    task.evaluate(at, zero, e.p_o, d);
    return d.s.cwiseAbs().maxCoeff();
  };
  double r = residual(q);
  for (; e.iterations < kMaxGaussNewtonSteps; ++e.iterations) {
    // s(q + δq) ≈ s(q) − K J_y δq: the minimum-norm δq that zeroes it.
    const TaskJacobian6 KJ = d.K * d.J_y;
    Eigen::VectorXd step = KJ.transpose() * (KJ * KJ.transpose()).ldlt().solve(d.s);
    const double length = step.norm();
    if (!std::isfinite(length)) break;
    if (length > kMaxGaussNewtonStep) step *= kMaxGaussNewtonStep / length;
    const Eigen::VectorXd next = q + step;
    const double r_next = residual(next);
    if (!(r_next < r)) break;
    q = next;
    r = r_next;
  }
  task.evaluate(q, zero, e.p_o, d);
  e.q = q;
  e.residual = r;
  e.p_tool = d.tool.p;
  e.p_cam = d.camera.p;
  const std::string where = "the equilibrium (normal force F_d, image error 0, R_c = R_d, the target at rest at its "
                            "position at simulation.duration)";
  // 1e-9 in N, px and 1: rounding leaves about k_e · 1e-16 m = 5e-13 N and (λ/z_d) · 1e-16 m = 1e-12
  // px; Gauss–Newton converges quadratically to it.
  if (!(e.residual <= 1e-9)) {
    throw std::invalid_argument(where + " is not reached from initial.q = " + vector_text(sc.q0) + " (max |s| " +
                                format_short(e.residual) + " after Gauss-Newton): out of the arm's reach, or start it nearer");
  }
  e.manipulability = std::sqrt(std::max(0.0, (d.J_y * d.J_y.transpose()).determinant()));
  if (e.manipulability < sc.simulation.singular_det) {
    throw std::invalid_argument(where + " is singular at q = " + vector_text(q) + ": sqrt(det(J_y J_y^T)) = " +
                                format_short(e.manipulability) + " < " + format_short(sc.simulation.singular_det) +
                                " (Assumption 1)");
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(d.J_y), Eigen::ComputeFullV);
  e.self_motion = svd.matrixV().rightCols(std::max(0, n - 6));
  SpatialLoopWorkspace w = loop.make_workspace();
  SpatialSample s;
  loop.evaluate(0.0, loop.initial_state(q, zero), w, s);
  e.tau = s.tau;
  return e;
}

SpatialSampledLinearisation linearise_spatial_sampled_loop(const SpatialScenario& scenario, double step) {
  SpatialSampledLinearisation L;
  L.x_star = spatial_equilibrium(scenario);
  const SpatialScenario sc = at_rest(scenario);
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  const SpatialController& controller = loop.controller();
  const WallTask& model = controller.task();
  const Eigen::Vector3d& normal = model.parameters().wall.normal;
  const double F_d = model.parameters().desired_force;
  const int n = loop.dof(), nx = 2 * n;
  const Eigen::VectorXd tau = L.x_star.tau;
  SpatialLoopWorkspace w = loop.make_workspace();
  SpatialSample sample;
  SpatialState xs, dxs;

  // The plant under a held torque, and what its sensors read: a frame's s_c and the normal force.
  const auto plant = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& t, Eigen::VectorXd& dx, Eigen::Vector2d& s_c,
                         double& F_n) {
    xs = loop.initial_state(x.head(n), x.tail(n));
    dxs.assign(xs.size(), 0.0);
    loop.rhs(xs, dxs, 0.0, t, w);
    dx = Eigen::Map<const Eigen::VectorXd>(dxs.data(), nx);
    loop.evaluate(0.0, xs, t, w, sample);
    s_c = model.frame_image_error(sample.image, w.plant.camera);
    F_n = normal.dot(sample.F);
  };
  L.A.resize(nx, nx);
  L.B.resize(nx, n);
  L.C_c.resize(2, nx);
  L.C_F = Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, nx);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(nx);
  x0.head(n) = L.x_star.q;
  Eigen::VectorXd dp, dm;
  for (int i = 0; i < nx + n; ++i) {
    Eigen::VectorXd xp = x0, xm = x0, tp = tau, tm = tau;
    double h;
    if (i < nx) {
      h = step * std::max(1.0, std::abs(x0[i]));
      xp[i] += h;
      xm[i] -= h;
    } else {
      h = step * std::max(1.0, std::abs(tau[i - nx]));
      tp[i - nx] += h;
      tm[i - nx] -= h;
    }
    Eigen::Vector2d cp, cm;
    double Fp, Fm;
    plant(xp, tp, dp, cp, Fp);
    plant(xm, tm, dm, cm, Fm);
    if (i < nx) {
      L.A.col(i) = (dp - dm) / (2 * h);
      L.C_c.col(i) = (cp - cm) / (2 * h);
      L.C_F(0, i) = (Fp - Fm) / (2 * h);
    } else {
      L.B.col(i - nx) = (dp - dm) / (2 * h);
    }
  }

  // The controller's torque from exact q, q̇ and the readings F̃_n and s_c, with the target at rest.
  SpatialControllerOutput out = controller.make_output();
  const auto torque = [&](const Eigen::VectorXd& x, double F_n, const Eigen::Vector2d& s_c) {
    controller.update_from_measurements(x.head(n), x.tail(n), F_n - F_d, s_c, Eigen::Vector2d::Zero(), F_n * normal, out);
    return Eigen::VectorXd(out.tau);
  };
  const double F0 = F_d;                                // s_F = 0
  const Eigen::Vector2d c0 = Eigen::Vector2d::Zero();   // s_c = 0
  L.G_x.resize(n, nx);
  L.G_F = Eigen::Matrix<double, Eigen::Dynamic, 2>::Zero(n, 2);
  L.G_c.resize(n, 2);
  for (int i = 0; i < nx + 3; ++i) {
    Eigen::VectorXd xp = x0, xm = x0;
    double Fp = F0, Fm = F0, h;
    Eigen::Vector2d cp = c0, cm = c0;
    if (i < nx) {
      h = step * std::max(1.0, std::abs(x0[i]));
      xp[i] += h;
      xm[i] -= h;
    } else if (i == nx) {
      h = step * std::max(1.0, std::abs(F0));
      Fp += h;
      Fm -= h;
    } else {
      h = step;
      cp[i - nx - 1] += h;
      cm[i - nx - 1] -= h;
    }
    const Eigen::VectorXd dt = (torque(xp, Fp, cp) - torque(xm, Fm, cm)) / (2 * h);
    if (i < nx) {
      L.G_x.col(i) = dt;
    } else if (i == nx) {
      L.G_F.col(0) = dt;
    } else {
      L.G_c.col(i - nx - 1) = dt;
    }
  }
  return L;
}

Monodromy monodromy(const SpatialSampledLinearisation& L, const SensingOptions& s) {
  return analysis_detail::monodromy_on_quotient(L, s);
}

std::vector<std::complex<double>> spatial_continuous_eigenvalues(const SpatialScenario& scenario) {
  const SpatialEquilibrium e = spatial_equilibrium(scenario);
  const SpatialClosedLoop loop = make_spatial_loop(at_rest(scenario));
  return analysis_detail::continuous_eigenvalues_of(loop, loop.initial_state(e.q, Eigen::VectorXd::Zero(loop.dof())),
                                                    e.self_motion);
}

}  // namespace visforce
#endif
