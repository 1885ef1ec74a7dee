// The equilibrium of a scenario and the sampled loop linearised there.
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "analysis/at_rest.hpp"
#include "core/format.hpp"
#include "visforce/analysis/margins.hpp"

namespace visforce {
namespace {

using analysis_detail::at_rest;
using analysis_detail::kDefaultStep;

LoopState state(const Vec2& q, const Vec2& dq) { return ClosedLoop::initial_state(q, dq); }

}  // namespace

Equilibrium equilibrium(const Scenario& sc) {
  Equilibrium e;
  const PlantParameters& p = sc.plant;
  e.p_wo = p.target.position_at(sc.simulation.duration);
  const double k_ex = p.wall.stiffness[0];
  const Camera camera(p.camera);
  e.p_wc << p.wall.rest_point[0] - sc.controller.desired_force / k_ex,
      e.p_wo[1] - sc.controller.desired_image / camera.scale();
  const double l1 = p.arm.lengths[0], l2 = p.arm.lengths[1];
  const double r2 = e.p_wc.squaredNorm();
  const double c2 = (r2 - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  const std::string where = "the equilibrium p_wc* = (" + format_short(e.p_wc[0]) + ", " + format_short(e.p_wc[1]) + ") m";
  if (!(std::abs(c2) <= 1.0)) {
    throw std::invalid_argument(where + " is out of the arm's reach (|p_wc*| = " + format_short(std::sqrt(r2)) +
                                " m, the links reach [" + format_short(std::abs(l1 - l2)) + ", " +
                                format_short(l1 + l2) + "] m)");
  }
  // The elbow branch of q(0): q2 of the same sign.
  const double q2 = (sc.q0[1] >= 0 ? 1.0 : -1.0) * std::acos(c2);
  const double q1 = std::atan2(e.p_wc[1], e.p_wc[0]) - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2));
  e.q << q1, q2;
  const double det = l1 * l2 * std::sin(q2);
  if (std::abs(det) < sc.simulation.singular_det) {
    throw std::invalid_argument(where + " is singular: |det J_p| = " + format_short(std::abs(det)) + " m^2 < " +
                                format_short(sc.simulation.singular_det) + " (Assumption 1)");
  }
  const ClosedLoop loop = make_closed_loop(at_rest(sc));
  LoopSample s;
  loop.evaluate(0.0, state(e.q, Vec2::Zero()), s);
  e.tau = s.tau;
  return e;
}

SampledLinearisation linearise_sampled_loop(const Scenario& scenario, double step) {
  SampledLinearisation L;
  L.x_star = equilibrium(scenario);
  const Scenario sc = at_rest(scenario);
  const ClosedLoop loop = make_closed_loop(sc);
  const PassivityController& controller = loop.controller();
  const Vec2 q = L.x_star.q, tau = L.x_star.tau;

  // The plant under a held torque, and what its sensors read, around (x*, τ*).
  using Vec4d = Eigen::Vector4d;
  // `meas`: the frame's measurement of the target (the estimated loop's), from its image and q.
  const auto plant = [&](const Vec4d& x, const Vec2& t, Vec4d& dx, double& c_y, Vec2& F, Vec2& meas) {
    LoopState xa = state(x.head<2>(), x.tail<2>()), d{};
    loop.derivative(xa, d, 0.0, t);
    dx << d[kQ1], d[kQ2], d[kDq1], d[kDq2];
    LoopSample s;
    loop.evaluate(0.0, xa, t, s);
    c_y = s.c[1];
    F = s.F;
    meas = controller.target_measurement(x.head<2>(), s.f);
  };
  const bool estimated = controller.parameters().target_velocity == TargetVelocity::estimated;
  Eigen::Matrix<double, 1, 4> C_m = Eigen::Matrix<double, 1, 4>::Zero();
  Vec4d x0;
  x0 << q, 0.0, 0.0;
  for (int i = 0; i < 6; ++i) {
    Vec4d xp = x0, xm = x0;
    Vec2 tp = tau, tm = tau;
    double h;
    if (i < 4) {
      h = step * std::max(1.0, std::abs(x0[i]));
      xp[i] += h;
      xm[i] -= h;
    } else {
      h = step * std::max(1.0, std::abs(tau[i - 4]));
      tp[i - 4] += h;
      tm[i - 4] -= h;
    }
    Vec4d dp, dm;
    double cp, cm;
    Vec2 Fp, Fm, mp, mm;
    plant(xp, tp, dp, cp, Fp, mp);
    plant(xm, tm, dm, cm, Fm, mm);
    if (i < 4) {
      L.A.col(i) = (dp - dm) / (2 * h);
      L.C_c(0, i) = (cp - cm) / (2 * h);
      L.C_F.col(i) = (Fp - Fm) / (2 * h);
      C_m(0, i) = (mp[1] - mm[1]) / (2 * h);
    } else {
      L.B.col(i - 4) = (dp - dm) / (2 * h);
    }
  }

  // The controller's torque from exact q, q̇, the readings F̃, c_y and, in the estimated loop, the
  // observer's p̂_wo (its y: p_y) and ṗ̂_wo,y (v_y) predicted to the tick.
  const ControllerParameters& cp = controller.parameters();
  LoopSample s0;
  loop.evaluate(0.0, state(q, Vec2::Zero()), tau, s0);
  // At x* the posterior is the measurement itself, at rest: p̂_wo* = p_wo(q*, f*), ṗ̂_wo* = 0.
  const Vec2 p_hat0 = controller.target_measurement(q, s0.f);
  const auto torque = [&](const Vec4d& x, const Vec2& F, double c_y, double p_y, double v_y) {
    const Vec2 qq = x.head<2>(), dq = x.tail<2>();
    const Vec2 s(F[0] - cp.desired_force, c_y - cp.desired_image);
    ControllerOutput out;
    const Measurement m{0.0, qq, dq, F, Vec2::Zero()};
    if (estimated) {
      TargetEstimate e;
      e.position << p_hat0[0], p_y;
      e.velocity << 0.0, v_y;
      controller.update_estimated(m, TwoLinkArm::trig(qq), s, e, out);
    } else {
      controller.update_from_error(m, TwoLinkArm::trig(qq), s, out);
    }
    return Vec2(out.tau);
  };
  const Vec2 F0 = s0.F;
  const double c0 = s0.c[1];
  Eigen::Matrix<double, 2, 1> G_p = Eigen::Matrix<double, 2, 1>::Zero(), G_v = G_p;
  for (int i = 0; i < (estimated ? 9 : 7); ++i) {
    Vec4d xp = x0, xm = x0;
    Vec2 Fp = F0, Fm = F0;
    double cpl = c0, cmi = c0, pp = p_hat0[1], pm = p_hat0[1], vp = 0, vm = 0, h;
    if (i == 7) {
      h = step * std::max(1.0, std::abs(p_hat0[1]));
      pp += h;
      pm -= h;
    } else if (i == 8) {
      h = step;
      vp += h;
      vm -= h;
    } else if (i < 4) {
      h = step * std::max(1.0, std::abs(x0[i]));
      xp[i] += h;
      xm[i] -= h;
    } else if (i < 6) {
      h = step * std::max(1.0, std::abs(F0[i - 4]));
      Fp[i - 4] += h;
      Fm[i - 4] -= h;
    } else {
      h = step * std::max(1.0, std::abs(c0));
      cpl += h;
      cmi -= h;
    }
    const Vec2 d = (torque(xp, Fp, cpl, pp, vp) - torque(xm, Fm, cmi, pm, vm)) / (2 * h);
    if (i < 4) {
      L.G_x.col(i) = d;
    } else if (i < 6) {
      L.G_F.col(i - 4) = d;
    } else if (i == 6) {
      L.G_c.col(0) = d;
    } else if (i == 7) {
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

std::vector<std::complex<double>> continuous_eigenvalues(const Scenario& scenario) {
  const Equilibrium e = equilibrium(scenario);
  const ClosedLoop loop = make_closed_loop(at_rest(scenario));
  Eigen::Matrix4d J;
  for (int i = 0; i < 4; ++i) {
    LoopState xp = state(e.q, Vec2::Zero()), xm = xp, dp{}, dm{};
    const double h = kDefaultStep * std::max(1.0, std::abs(xp[i]));
    xp[i] += h;
    xm[i] -= h;
    loop(xp, dp, 0.0);
    loop(xm, dm, 0.0);
    for (int r = 0; r < 4; ++r) J(r, i) = (dp[r] - dm[r]) / (2 * h);
  }
  const Eigen::EigenSolver<Eigen::Matrix4d> solver(J, false);
  std::vector<std::complex<double>> out(solver.eigenvalues().begin(), solver.eigenvalues().end());
  std::sort(out.begin(), out.end(), [](auto a, auto b) { return a.real() > b.real() || (a.real() == b.real() && a.imag() > b.imag()); });
  return out;
}

}  // namespace visforce
