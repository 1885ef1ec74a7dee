// Lemma 1: with w = 0, the system (21) under the control law (19) satisfies V(T) − V(0) = ∫₀ᵀ uᵀν dt
// (25) for ANY inputs u = [u_ξ; u_d], not only those of (26). The loop is assembled here from the
// library's pieces with prescribed inputs u_ξ(t) = a sin(ω1 t), u_d(t) = b sin(ω2 t) + c.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include <boost/numeric/odeint.hpp>

#include "visforce/core/arm.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/core/controller.hpp"
#include "visforce/core/storage.hpp"
#include "visforce/core/visual_force_error.hpp"
#include "visforce/core/wall.hpp"

namespace {

using namespace visforce;
namespace odeint = boost::numeric::odeint;

// q1, q2, q̇1, q̇2, ∫uᵀν dt, ∫|uᵀν| dt (the latter only as the scale of the tolerance).
using State = std::array<double, 6>;

struct Eval {
  ArmData arm;
  Vec2 F, s, xi, u_xi, u_d, du_d, ddq;
  double V = 0, uv = 0;
};

struct Lemma1Loop {
  TwoLinkArm arm;
  Wall wall;
  Camera camera;
  Vec2 p_wo;  // static target: ṗ_wo = 0, and d = 0, so w = 0
  double F_dx = 18.0, c_dy = 0.0;
  Vec2 K_Fc{10.0, 0.1};
  Vec2 a{0.05, -0.03}, b{0.4, -0.3}, c{0.1, -0.05};
  double w1 = 3.0, w2 = 5.0;
  bool wrong_feedforward = false;  // drop M u̇_d from (19): a deliberately broken law

  Eval evaluate(double t, const State& x) const {
    Eval e;
    const Vec2 q(x[0], x[1]), dq(x[2], x[3]);
    arm.compute(q, dq, e.arm);
    e.F = wall.force(e.arm.p_wc);
    const Vec2 f = camera.image(e.arm.theta, e.arm.p_wc, p_wo);
    e.s = visual_force_error(e.F, F_dx, e.arm.theta, f, c_dy);
    e.u_xi = a * std::sin(w1 * t);
    e.u_d = b * std::sin(w2 * t) + c;
    e.du_d = b * (w2 * std::cos(w2 * t));
    e.xi = dq - e.u_d;
    const Vec2 tau = control_torque(e.arm, K_Fc, e.s, e.F, e.u_xi, e.u_d, wrong_feedforward ? Vec2::Zero() : e.du_d);
    e.ddq = TwoLinkArm::forward_dynamics(e.arm, dq, tau + e.arm.J_p.transpose() * e.F);  // (17), d = 0
    e.V = storage_function(e.arm.M, e.xi, e.s, K_Fc, wall.parameters().stiffness[0], camera.scale());
    e.uv = supply_rate(e.arm.J_p, K_Fc, e.xi, e.s, e.u_xi, e.u_d);
    return e;
  }

  void operator()(const State& x, State& dxdt, double t) const {
    const Eval e = evaluate(t, x);
    dxdt = {x[2], x[3], e.ddq[0], e.ddq[1], e.uv, std::abs(e.uv)};
  }
};

Lemma1Loop make_loop(const ArmParameters& ap, const WallParameters& wp, const State& x0) {
  Lemma1Loop loop{TwoLinkArm(ap), Wall(wp), Camera(CameraParameters{}), Vec2::Zero()};
  // Target 2 cm above the end-effector: s2(0) ≈ 40 px; the wall sets s1(0) = F_x − F_dx.
  loop.p_wo = loop.arm.end_effector(Vec2(x0[0], x0[1])) + Vec2(0.0, 0.02);
  return loop;
}

struct RunResult {
  double V0, VT, supply, abs_supply;
  std::vector<std::pair<double, State>> trajectory;  // (t, x) at every accepted step
};

RunResult integrate(const Lemma1Loop& loop, State x, double T) {
  RunResult r{loop.evaluate(0.0, x).V, 0, 0, 0, {}};
  // Tight local tolerances (abs and rel 1e-12) so that the check below is about the identity, not
  // about the integrator.
  odeint::integrate_adaptive(odeint::make_controlled<odeint::runge_kutta_dopri5<State>>(1e-12, 1e-12),
                             std::cref(loop), x, 0.0, T, 1e-4,
                             [&](const State& s, double t) { r.trajectory.emplace_back(t, s); });
  r.VT = loop.evaluate(T, x).V;
  r.supply = x[4];
  r.abs_supply = x[5];
  return r;
}

// The equality V(T) − V(0) = ∫uᵀν, and (21) along the trajectory.
void check_lemma1(const Lemma1Loop& loop, const State& x0, const char* label) {
  const RunResult r = integrate(loop, x0, 3.0);
  const double residual = r.VT - r.V0 - r.supply;
  // Relative to the scale of the quantities integrated: dopri5 with local tolerance 1e-12 over
  // 6000-9000 steps accumulates at most ~1e-12 per step, ≲ 1e-8 in the worst case; it measures
  // ~5e-12. 1e-9 is 200x the measurement, and far below a missing term (see the last test).
  const double scale = r.V0 + r.VT + r.abs_supply;
  const double tol = 1e-9 * scale;
  std::printf("[ measured ] %s: V(0) = %.6g, V(T) = %.6g, ∫uᵀν = %.6g, residual = %.3g (%.3g relative), %zu steps\n",
              label, r.V0, r.VT, r.supply, residual, residual / scale, r.trajectory.size());
  EXPECT_LE(std::abs(residual), tol);
  // Not vacuous: V changes, and the supply is far from zero, by much more than the tolerance.
  EXPECT_GT(std::abs(r.VT - r.V0), 1e4 * tol);
  EXPECT_GT(std::abs(r.supply), 1e4 * tol);

  // (21) with these inputs: ξ̇ = q̈ − u̇_d = M⁻¹(−Cξ + J_pᵀK_Fc s + u_ξ), and ṡ = −K_xy J_p (ξ + u_d),
  // the latter by central differences of s along the motion (static target).
  const Mat2 Kxy = K_xy(loop.wall.parameters().stiffness[0], loop.camera.scale());
  for (std::size_t k = 0; k < r.trajectory.size(); k += 25) {
    const auto& [t, x] = r.trajectory[k];
    const Eval e = loop.evaluate(t, x);
    const Vec2 rhs = e.arm.M.inverse() * (-e.arm.C * e.xi + e.arm.J_p.transpose() * loop.K_Fc.cwiseProduct(e.s) + e.u_xi);
    // Rounding of M⁻¹ times terms as large as |τ| (M ~ 0.1 kg m²).
    EXPECT_LE((e.ddq - e.du_d - rhs).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + e.ddq.cwiseAbs().maxCoeff())) << "t = " << t;
    const double h = 1e-6;  // truncation (h ω)² ≈ 1e-10 relative for ω ≲ 10 rad/s; rounding eps |s| / h ≈ 1e-8 px/s
    State xp = x, xm = x;
    for (int i = 0; i < 2; ++i) {
      xp[i] += h * x[2 + i];
      xm[i] -= h * x[2 + i];
    }
    const Vec2 ds = (loop.evaluate(t, xp).s - loop.evaluate(t, xm).s) / (2 * h);
    const Vec2 ds21 = -Kxy * e.arm.J_p * (e.xi + e.u_d);
    EXPECT_LE((ds - ds21).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + ds21.cwiseAbs().maxCoeff())) << "t = " << t;
  }
}

const State kX0{1.4707963267948966, -1.3707963267948966, 0.2, -0.1, 0.0, 0.0};

WallParameters wall_in_front_of(const ArmParameters& ap, double push) {
  WallParameters w;
  w.rest_point = Vec2(TwoLinkArm(ap).end_effector(Vec2(kX0[0], kX0[1]))[0] + push, 0.0);
  return w;
}

TEST(Lemma1, PassivityEqualityHorizontalArm) {
  const ArmParameters ap;  // defaults, gravity 0
  check_lemma1(make_loop(ap, wall_in_front_of(ap, 0.1), kX0), kX0, "gravity 0");
}

TEST(Lemma1, PassivityEqualityVerticalArm) {
  ArmParameters ap;
  ap.gravity = 9.81;
  check_lemma1(make_loop(ap, wall_in_front_of(ap, 0.1), kX0), kX0, "gravity 9.81");
}

TEST(Lemma1, PassivityEqualityNonDefaultArm) {
  ArmParameters ap;
  ap.lengths = {0.4, 0.25};
  ap.masses = {1.5, 0.8};
  ap.com = {0.18, 0.1};
  ap.inertia = {0.02, 0.005};
  ap.gravity = 9.81;
  WallParameters wp = wall_in_front_of(ap, 0.07);
  wp.stiffness = {350.0, 80.0};  // a tangential stiffness too: −J_pᵀF in (19) cancels all of F
  Lemma1Loop loop = make_loop(ap, wp, kX0);
  loop.K_Fc = Vec2(4.0, 0.3);
  loop.camera = Camera(CameraParameters{800.0, 0.4, std::nullopt});
  check_lemma1(loop, kX0, "non-default arm");
}

TEST(Lemma1, BrokenFeedforwardViolatesEquality) {
  // Sensitivity of the check above: without M u̇_d in (19), V̇ = uᵀν − ξᵀM u̇_d, and the residual is
  // many times the tolerance used there.
  const ArmParameters ap;
  Lemma1Loop loop = make_loop(ap, wall_in_front_of(ap, 0.1), kX0);
  loop.wrong_feedforward = true;
  const RunResult r = integrate(loop, kX0, 3.0);
  const double residual = r.VT - r.V0 - r.supply, scale = r.V0 + r.VT + r.abs_supply;
  EXPECT_GT(std::abs(residual), 1e3 * 1e-9 * scale);
  std::printf("[ measured ] without M u̇_d: residual = %.3g (%.3g relative)\n", residual, residual / scale);
}

}  // namespace
