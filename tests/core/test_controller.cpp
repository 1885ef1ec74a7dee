// The passivity-based controller (19), (26): the closed-loop error dynamics (21), the controller's
// ṡ against the physical one, the unknown-target-velocity law (conventions.md, loose end 3), gain
// validation, and that update() is a pure, noexcept function of its measurement.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "visforce/sim/closed_loop.hpp"
#include "visforce/core/controller.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/core/visual_force_error.hpp"

namespace {

using namespace visforce;

// paper_l2_gain_a with a disturbance force d and a target that also moves normal to the wall, so
// that every w-term of (21) and the K_o-vs-K_xy distinction are exercised.
Scenario moving_target_scenario(double gravity, const char* target_velocity = "known") {
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml",
                            {"arm.gravity=" + std::to_string(gravity), "target.velocity=[0.03, 0.05]",
                             "disturbance.force=[0.7, -0.4]", std::string("controller.target_velocity=") + target_velocity});
}

// A random state near q(0) = (π/2, −π/2), away from singularities, at a time inside the target's
// motion interval [0, 2) with a margin for the finite differences below.
struct RandomState {
  double t;
  LoopState x;
};
RandomState random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> dq(-2.0, 2.0), dev(-0.3, 0.3), time(0.1, 1.9);
  const double pi2 = std::numbers::pi / 2;
  return {time(rng), {pi2 + dev(rng), -pi2 + dev(rng), dq(rng), dq(rng), 0.0, 0.0, 0.0}};
}

// Central difference of a quantity g(t, x) along the motion: q moves with q̇, t with 1, so the result
// is the total time derivative of a function of (q, t) such as u_d or s.
template <class Get>
Vec2 rate_along_motion(const ClosedLoop& loop, const RandomState& st, double h, Get get) {
  LoopState xp = st.x, xm = st.x;
  for (int i = 0; i < 2; ++i) {
    xp[i] += h * st.x[2 + i];
    xm[i] -= h * st.x[2 + i];
  }
  LoopSample sp, sm;
  loop.evaluate(st.t + h, xp, sp);
  loop.evaluate(st.t - h, xm, sm);
  return (get(sp) - get(sm)) / (2 * h);
}

// h for the central differences: the truncation error is (h²/6)|g'''| ≈ (h ω)²/6 |g'| with rates
// ω ≲ 10 rad/s here, i.e. ≈ 2e-9 relative; the rounding error is ≈ eps |g| / h ≈ 2e-11 |g|.
constexpr double kStep = 1e-5;

TEST(ControllerClosedLoop, XiObeysEq21AtRandomStates) {
  for (const double gravity : {0.0, 9.81}) {
    SCOPED_TRACE("gravity " + std::to_string(gravity));
    const Scenario sc = moving_target_scenario(gravity);
    const ClosedLoop loop = make_closed_loop(sc);  // plant = controller model
    const TwoLinkArm& arm = loop.plant().arm();
    const Vec2 K_Fc = sc.controller.K_Fc;
    std::mt19937 rng(20240521);
    double worst = 0;
    for (int n = 0; n < 200; ++n) {
      const RandomState st = random_state(rng);
      LoopSample o;
      loop.evaluate(st.t, st.x, o);
      // ξ̇ = q̈ − u̇_d with u̇_d the physical time derivative of u_d(q, t), not the controller's.
      const Vec2 du_d = rate_along_motion(loop, st, kStep, [](const LoopSample& s) { return s.u_d; });
      const Vec2 dxi = o.ddq - du_d;
      const Mat2 M = arm.mass_matrix(o.q), C = arm.coriolis(o.q, o.dq), J = arm.jacobian(o.q);
      const Vec2 rhs = M.inverse() * (-C * o.xi + J.transpose() * K_Fc.cwiseProduct(o.s) + o.u_xi + J.transpose() * o.d);
      // Scale: the two terms whose difference ξ̇ is. 1e-6 of it is 500x the finite-difference error
      // estimated at kStep, while a missing term of (19) would change ξ̇ by O(1) of the scale.
      const double scale = o.ddq.cwiseAbs().maxCoeff() + du_d.cwiseAbs().maxCoeff();
      const double err = (dxi - rhs).cwiseAbs().maxCoeff();
      worst = std::max(worst, err / scale);
      ASSERT_LE(err, 1e-6 * scale) << "t = " << st.t << ", ξ̇ = " << dxi.transpose() << ", (21) = " << rhs.transpose();
    }
    std::printf("[ measured ] max |ξ̇ − (21)| / scale = %.3g (gravity %g)\n", worst, gravity);
  }
}

TEST(ControllerRate, KnownTargetVelocityGivesPhysicalSdot) {
  const Scenario known = moving_target_scenario(0.0, "known"), unknown = moving_target_scenario(0.0, "unknown");
  const ClosedLoop loop = make_closed_loop(known);
  const PassivityController ctrl_known(known.controller), ctrl_unknown(unknown.controller);
  const double scale = loop.plant().camera().scale();
  std::mt19937 rng(7);
  for (int n = 0; n < 100; ++n) {
    const RandomState st = random_state(rng);
    LoopSample o;
    loop.evaluate(st.t, st.x, o);
    const Vec2 ds = rate_along_motion(loop, st, kStep, [](const LoopSample& s) { return s.s; });
    const Measurement m{st.t, o.q, o.dq, o.F, o.f};
    ControllerOutput k, u;
    ctrl_known.update(m, k);
    ctrl_unknown.update(m, u);
    // |ṡ| reaches ~1e3 px/s; relative 1e-7 is far above the finite-difference error (see kStep).
    const double tol = 1e-7 * (1.0 + ds.cwiseAbs().maxCoeff());
    EXPECT_LE((k.ds - ds).cwiseAbs().maxCoeff(), tol) << k.ds.transpose() << " vs " << ds.transpose();
    // Unknown: the controller misses exactly the target term K_o ṗ_wo = (0, λ/z_wo ẏ_wo); the normal
    // component ẋ_wo of the target does not enter ṡ1 = Ḟ_x at all (K_o, not K_xy of (18) as printed).
    const Vec2 missed = ds - u.ds;
    EXPECT_NEAR(missed[0], 0.0, tol);
    EXPECT_NEAR(missed[1], scale * o.dp_wo[1], tol);
  }
}

TEST(ControllerTargetVelocity, UnknownTorqueDiffersByTargetTerm) {
  // τ_known − τ_unknown = M (u̇_d,known − u̇_d,unknown), and u̇_d = K_p (J̇_pᵀ K_Fc s + J_pᵀ K_Fc ṡ)
  // differs only through ṡ, by K_p J_pᵀ K_Fc K_o ṗ_wo. So τ_unknown − τ_known = −M K_p J_pᵀ K_Fc K_o ṗ_wo.
  const Scenario known = moving_target_scenario(9.81, "known"), unknown = moving_target_scenario(9.81, "unknown");
  const ClosedLoop loop = make_closed_loop(known);
  const PassivityController ctrl_known(known.controller), ctrl_unknown(unknown.controller);
  const TwoLinkArm& arm = loop.plant().arm();
  const Mat2 Ko = K_o(loop.plant().camera().scale());
  const Mat2 K_p = known.controller.K_p.asDiagonal(), K_Fc = known.controller.K_Fc.asDiagonal();
  std::mt19937 rng(11);
  for (int n = 0; n < 100; ++n) {
    RandomState st = random_state(rng);
    if (n % 4 == 0) st.t += 2.5;  // some after the target stopped: then the two laws coincide
    LoopSample o;
    loop.evaluate(st.t, st.x, o);
    const Measurement m{st.t, o.q, o.dq, o.F, o.f};
    const Vec2 tk = ctrl_known.update(m), tu = ctrl_unknown.update(m);
    const Mat2 J = arm.jacobian(o.q);
    const Vec2 expected = -arm.mass_matrix(o.q) * K_p * J.transpose() * K_Fc * Ko * known.plant.target.velocity_at(st.t);
    if (st.t >= 2.0) {
      EXPECT_EQ(tu, tk) << "t = " << st.t;  // ṗ_wo = 0: identical arithmetic
      continue;
    }
    ASSERT_GT(expected.norm(), 1e-2);  // the difference under test is not negligible
    // Rounding of the two torques, each a sum of terms as large as |τ|.
    const double tol = 1e-12 * (1.0 + tk.cwiseAbs().maxCoeff() + tu.cwiseAbs().maxCoeff());
    EXPECT_LE((tu - tk - expected).cwiseAbs().maxCoeff(), tol) << (tu - tk).transpose() << " vs " << expected.transpose();
  }
}

void expect_rejected(void (*edit)(ControllerParameters&), const std::string& name) {
  ControllerParameters p;
  edit(p);
  try {
    PassivityController c(p);
    ADD_FAILURE() << name << ": accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(ControllerGains, MustBePositive) {
  EXPECT_NO_THROW(PassivityController(ControllerParameters{}));
  expect_rejected([](ControllerParameters& p) { p.K_p[1] = 0.0; }, "controller.K_p[1]");
  expect_rejected([](ControllerParameters& p) { p.K_p[0] = -1.0; }, "controller.K_p[0]");
  expect_rejected([](ControllerParameters& p) { p.K_xi[0] = -0.1; }, "controller.K_xi[0]");
  expect_rejected([](ControllerParameters& p) { p.K_Fc[1] = std::nan(""); }, "controller.K_Fc[1]");
  expect_rejected([](ControllerParameters& p) { p.K_Fc[0] = INFINITY; }, "controller.K_Fc[0]");
}

TEST(ControllerUpdate, PureFunctionOfMeasurement) {
  const Scenario sc = moving_target_scenario(9.81);
  const PassivityController ctrl(sc.controller);
  const Measurement m1{0.5, Vec2(1.4, -1.7), Vec2(0.3, -0.8), Vec2(17.0, 0.5), Vec2(12.0, -40.0)};
  const Measurement m2{1.5, Vec2(1.7, -1.2), Vec2(-2.0, 1.0), Vec2(25.0, -3.0), Vec2(-80.0, 30.0)};
  ControllerOutput a, b, c;
  ctrl.update(m1, a);
  ctrl.update(m2, b);
  ctrl.update(m1, c);
  // Bitwise equal: no state carried between updates.
  EXPECT_EQ(a.tau, c.tau);
  EXPECT_EQ(a.du_d, c.du_d);
  EXPECT_NE(a.tau, b.tau);  // and the measurement does matter
  EXPECT_EQ(ctrl.update(m1), a.tau);
  // The inputs (26), and τ = (19) with them.
  const Vec2 u_d = sc.controller.K_p.cwiseProduct(a.arm.J_p.transpose() * sc.controller.K_Fc.cwiseProduct(a.s));
  EXPECT_EQ(a.u_d, u_d);
  EXPECT_EQ(a.xi, m1.dq - u_d);
  EXPECT_EQ(a.u_xi, -sc.controller.K_xi.cwiseProduct(m1.dq - u_d));
  EXPECT_EQ(a.tau, control_torque(a.arm, sc.controller.K_Fc, a.s, m1.F, a.u_xi, a.u_d, a.du_d));
}

// The update that takes the sines and cosines computed beforehand (as the closed loop does) is the
// same function, bit for bit, and s and ṡ are (13) and (16), (18) as visual_force_error() and
// visual_force_error_rate() compute them. θ's sine and cosine come from the angle-sum formulas in
// the arm, std::sin(θ) there: they differ by a few ulps, so s2 (|f| ≲ 100 px) agrees to 1e-12 px.
TEST(ControllerUpdate, PrecomputedTrigAndTheHomesOfSAndSdot) {
  const Scenario sc = moving_target_scenario(9.81);
  const PassivityController ctrl(sc.controller);
  std::mt19937 rng(5);
  for (int i = 0; i < 100; ++i) {
    const RandomState st = random_state(rng);
    const Measurement m{st.t, Vec2(st.x[0], st.x[1]), Vec2(st.x[2], st.x[3]), Vec2(17.0, 0.5), Vec2(12.0, -40.0)};
    ControllerOutput a, b;
    ctrl.update(m, a);
    ctrl.update(m, TwoLinkArm::trig(m.q), b);
    EXPECT_EQ(a.tau, b.tau);
    EXPECT_EQ(a.s, b.s);
    const Vec2 s = visual_force_error(m.F, sc.controller.desired_force, m.q.sum(), m.f, sc.controller.desired_image);
    EXPECT_EQ(a.s[0], s[0]);
    EXPECT_NEAR(a.s[1], s[1], 1e-12);
    const Vec2 ds = visual_force_error_rate(sc.controller.k_ex, ctrl.camera_scale(), a.arm.J_p, m.dq,
                                            sc.controller.target.velocity_at(m.t));
    EXPECT_EQ(a.ds, ds);
  }
}

TEST(ControllerUpdate, IsNoexcept) {
  const PassivityController ctrl{ControllerParameters{}};
  Measurement m;
  ControllerOutput out;
  static_assert(noexcept(ctrl.update(m, out)));
  static_assert(noexcept(ctrl.update(m)));
  SUCCEED();
}

}  // namespace
