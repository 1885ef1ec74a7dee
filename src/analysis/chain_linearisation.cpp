// The equilibrium of a URDF arm's scenario, its sampled loop linearised there and the monodromy on
// the quotient by the self-motion (analysis/chain_margins.hpp).
#include "visforce/analysis/chain_margins.hpp"

#if VISFORCE_HAS_URDF
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "analysis/at_rest.hpp"
#include "analysis/monodromy_of.hpp"
#include "core/format.hpp"
#include "visforce/chain/chain_scenario.hpp"

namespace visforce {
namespace {

using analysis_detail::kMaxGaussNewtonStep;
using analysis_detail::kMaxGaussNewtonSteps;
using analysis_detail::vector_text;

}  // namespace

ChainEquilibrium chain_equilibrium(const Scenario& sc) {
  if (!sc.urdf_arm) throw std::invalid_argument("arm: the chain's equilibrium is of a URDF arm (arm.urdf)");
  const ChainClosedLoop loop = make_chain_loop(analysis_detail::at_rest(sc));
  const PlanarChain& arm = loop.plant_arm();
  const int n = arm.dof();
  ChainEquilibrium e;
  e.p_wo = sc.plant.target.position_at(sc.simulation.duration);
  const double x_star = sc.plant.wall.rest_point[0] - sc.controller.desired_force / sc.plant.wall.stiffness[0];
  const double scale = sc.plant.camera.focal_length / sc.plant.camera.depth;
  const double y_star = e.p_wo[1] - sc.controller.desired_image / scale;
  const std::string where = "the equilibrium (tool x = " + format_short(x_star) + " m, camera y = " + format_short(y_star) + " m)";

  PlanarChainData d = arm.make_data();
  Eigen::VectorXd q = sc.urdf_arm->q0;
  const auto residual = [&](const Eigen::VectorXd& at) {
    arm.kinematics(at, d);
    return Vec2(d.p_tool[0] - x_star, d.p_cam[1] - y_star);
  };
  Vec2 r = residual(q);
  for (; e.iterations < kMaxGaussNewtonSteps; ++e.iterations) {
    const Eigen::Matrix2d JJt = d.J_y * d.J_y.transpose();
    Eigen::VectorXd step = d.J_y.transpose() * JJt.ldlt().solve(r);
    const double length = step.norm();
    if (!std::isfinite(length)) break;
    if (length > kMaxGaussNewtonStep) step *= kMaxGaussNewtonStep / length;
    const Eigen::VectorXd next = q - step;
    const Vec2 r_next = residual(next);
    if (!(r_next.cwiseAbs().maxCoeff() < r.cwiseAbs().maxCoeff())) break;
    q = next;
    r = r_next;
  }
  arm.kinematics(q, d);
  e.q = q;
  e.residual = r.cwiseAbs().maxCoeff();
  e.p_tool = d.p_tool;
  e.p_cam = d.p_cam;
  // 1e-12 m: Gauss–Newton converges quadratically to the rounding of the kinematics (about 1e-16 m
  // times the chain's length); a residual far above it is no equilibrium.
  if (!(e.residual <= 1e-12)) {
    throw std::invalid_argument(where + " is not reached from arm.q0 = " + vector_text(sc.urdf_arm->q0) +
                                " (residual " + format_short(e.residual) +
                                " m after Gauss-Newton): out of the arm's reach, or start the arm nearer it");
  }
  e.manipulability = std::sqrt(std::max(0.0, (d.J_y * d.J_y.transpose()).determinant()));
  if (e.manipulability < sc.simulation.singular_det) {
    throw std::invalid_argument(where + " is singular at q = " + vector_text(q) + ": sqrt(det(J_y J_y^T)) = " +
                                format_short(e.manipulability) + " m^2 < " + format_short(sc.simulation.singular_det) +
                                " (Assumption 1)");
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(d.J_y), Eigen::ComputeFullV);
  e.self_motion = svd.matrixV().rightCols(n - 2);

  ChainLoopWorkspace w = loop.make_workspace();
  ChainSample s;
  loop.evaluate(0.0, loop.initial_state(q, Eigen::VectorXd::Zero(n)), w, s);
  e.tau = s.tau;
  return e;
}

ChainSampledLinearisation linearise_chain_sampled_loop(const Scenario& scenario, double step) {
  ChainSampledLinearisation L;
  L.x_star = chain_equilibrium(scenario);
  const Scenario sc = analysis_detail::at_rest(scenario);
  const ChainClosedLoop loop = make_chain_loop(sc);
  const ChainController& controller = loop.controller();
  const int n = loop.dof(), nx = 2 * n;
  const Eigen::VectorXd q = L.x_star.q, tau = L.x_star.tau;
  ChainLoopWorkspace w = loop.make_workspace();
  PlanarChainData scratch = controller.arm().make_data();
  ChainSample sample;
  ChainState xs, dxs;

  // The plant under a held torque, and what its sensors read, around (x*, τ*); `meas`: the frame's
  // measurement of the target (the estimated loop's), from its image and q.
  const auto plant = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& t, Eigen::VectorXd& dx, double& c_y, Vec2& F,
                         Vec2& meas) {
    xs = loop.initial_state(x.head(n), x.tail(n));
    dxs.assign(xs.size(), 0.0);
    loop.rhs(xs, dxs, 0.0, t, w);
    dx = Eigen::Map<const Eigen::VectorXd>(dxs.data(), nx);
    loop.evaluate(0.0, xs, t, w, sample);
    c_y = sample.c[1];
    F = sample.F;
    meas = controller.target_measurement(x.head(n), sample.f, scratch);
  };
  const bool estimated = controller.parameters().target_velocity == TargetVelocity::estimated;
  L.A.resize(nx, nx);
  L.B.resize(nx, n);
  L.C_c.resize(1, nx);
  L.C_F.resize(2, nx);
  Eigen::Matrix<double, 1, Eigen::Dynamic> C_m = Eigen::Matrix<double, 1, Eigen::Dynamic>::Zero(1, nx);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(nx);
  x0.head(n) = q;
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
    double cp, cm;
    Vec2 Fp, Fm, mp, mm;
    plant(xp, tp, dp, cp, Fp, mp);
    plant(xm, tm, dm, cm, Fm, mm);
    if (i < nx) {
      L.A.col(i) = (dp - dm) / (2 * h);
      L.C_c(0, i) = (cp - cm) / (2 * h);
      L.C_F.col(i) = (Fp - Fm) / (2 * h);
      C_m(0, i) = (mp[1] - mm[1]) / (2 * h);
    } else {
      L.B.col(i - nx) = (dp - dm) / (2 * h);
    }
  }

  // The controller's torque from exact q, q̇, the readings F̃, c_y and, in the estimated loop, the
  // observer's p̂_wo,y and ṗ̂_wo,y predicted to the tick.
  const ChainControllerParameters& cp = controller.parameters();
  loop.evaluate(0.0, loop.initial_state(q, Eigen::VectorXd::Zero(n)), tau, w, sample);
  // At x* the posterior is the measurement itself, at rest: p̂_wo* = p_wo(q*, f*), ṗ̂_wo* = 0.
  const Vec2 p_hat0 = controller.target_measurement(q, sample.f, scratch);
  ChainControllerOutput out = controller.make_output();
  const auto torque = [&](const Eigen::VectorXd& x, const Vec2& F, double c_y, double p_y, double v_y) {
    const Eigen::VectorXd qq = x.head(n), dq = x.tail(n);
    const Vec2 s(F[0] - cp.desired_force, c_y - cp.desired_image);
    const ChainMeasurement m{0.0, qq, dq, F, Vec2::Zero()};
    if (estimated) {
      TargetEstimate e;
      e.position << p_hat0[0], p_y;
      e.velocity << 0.0, v_y;
      controller.update_estimated(m, s, e, out);
    } else {
      controller.update_from_error(m, s, out);
    }
    return Eigen::VectorXd(out.tau);
  };
  const Vec2 F0 = sample.F;
  const double c0 = sample.c[1];
  L.G_x.resize(n, nx);
  L.G_F.resize(n, 2);
  L.G_c.resize(n);
  Eigen::VectorXd G_p = Eigen::VectorXd::Zero(n), G_v = G_p;
  const int n_inputs = nx + 3 + (estimated ? 2 : 0);
  for (int i = 0; i < n_inputs; ++i) {
    Eigen::VectorXd xp = x0, xm = x0;
    Vec2 Fp = F0, Fm = F0;
    double cpl = c0, cmi = c0, pp = p_hat0[1], pm = p_hat0[1], vp = 0, vm = 0, h;
    if (i < nx) {
      h = step * std::max(1.0, std::abs(x0[i]));
      xp[i] += h;
      xm[i] -= h;
    } else if (i < nx + 2) {
      h = step * std::max(1.0, std::abs(F0[i - nx]));
      Fp[i - nx] += h;
      Fm[i - nx] -= h;
    } else if (i == nx + 2) {
      h = step * std::max(1.0, std::abs(c0));
      cpl += h;
      cmi -= h;
    } else if (i == nx + 3) {
      h = step * std::max(1.0, std::abs(p_hat0[1]));
      pp += h;
      pm -= h;
    } else {
      h = step;
      vp += h;
      vm -= h;
    }
    const Eigen::VectorXd d = (torque(xp, Fp, cpl, pp, vp) - torque(xm, Fm, cmi, pm, vm)) / (2 * h);
    if (i < nx) {
      L.G_x.col(i) = d;
    } else if (i < nx + 2) {
      L.G_F.col(i - nx) = d;
    } else if (i == nx + 2) {
      L.G_c = d;
    } else if (i == nx + 3) {
      G_p = d;
    } else {
      G_v = d;
    }
  }
  if (estimated) {
    analysis_detail::set_observer(L.observer.emplace(), cp, controller.camera_scale(), sc, p_hat0[1], C_m, G_p, G_v);
  }
  return L;
}

Monodromy monodromy(const ChainSampledLinearisation& L, const SensingOptions& s) {
  return analysis_detail::monodromy_on_quotient(L, s);
}

std::vector<std::complex<double>> chain_continuous_eigenvalues(const Scenario& scenario) {
  const ChainEquilibrium e = chain_equilibrium(scenario);
  const ChainClosedLoop loop = make_chain_loop(analysis_detail::at_rest(scenario));
  return analysis_detail::continuous_eigenvalues_of(loop, loop.initial_state(e.q, Eigen::VectorXd::Zero(loop.dof())),
                                                    e.self_motion);
}

}  // namespace visforce
#endif
