// Two-link arm model, eqs. (1)-(3) and (5): Properties 1 and 2, the Jacobian and its rate, the
// gravity vector, and the forward dynamics against an independent Euler-Lagrange derivation.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "finite_difference.hpp"
#include "visforce/core/arm.hpp"

namespace visforce {
namespace {

constexpr int kStates = 200;  // random states per property (the brief asks for >= 100)

ArmParameters default_arm() { return ArmParameters{}; }

ArmParameters other_arm() {  // deliberately unlike the default in every parameter
  ArmParameters p;
  p.lengths = {0.5, 0.25};
  p.masses = {2.0, 0.7};
  p.com = {0.3, 0.1};
  p.inertia = {0.03, 0.004};
  return p;
}

ArmParameters with_gravity(ArmParameters p, double g) {
  p.gravity = g;
  return p;
}

struct NamedArm {
  std::string name;
  ArmParameters parameters;
};

std::vector<NamedArm> arms() {
  return {{"default, no gravity", default_arm()},
          {"default, gravity 9.81", with_gravity(default_arm(), 9.81)},
          {"other, no gravity", other_arm()},
          {"other, gravity 9.81", with_gravity(other_arm(), 9.81)}};
}

class RandomStates {
 public:
  explicit RandomStates(unsigned seed) : gen_(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen_); }
  Vec2 vec(double a, double b) { return Vec2(uniform(a, b), uniform(a, b)); }
  Vec2 q() { return vec(-std::numbers::pi, std::numbers::pi); }
  Vec2 dq() { return vec(-3.0, 3.0); }  // rad/s

 private:
  std::mt19937 gen_;
};

// ---------------------------------------------------------------------------------------------
// Independent model, written here from the link geometry only (no use of the library's M, C, g).

struct LinkState {
  Vec2 p1, v1, p2, v2;  // centres of mass of link 1 and 2 and their velocities
  double w1, w2;        // link angular velocities
};

LinkState link_state(const ArmParameters& p, const Vec2& q, const Vec2& dq) {
  const double l1 = p.lengths[0], lc1 = p.com[0], lc2 = p.com[1];
  const double a1 = q[0], a12 = q[0] + q[1], w1 = dq[0], w12 = dq[0] + dq[1];
  LinkState s;
  s.p1 = lc1 * Vec2(std::cos(a1), std::sin(a1));
  s.v1 = lc1 * w1 * Vec2(-std::sin(a1), std::cos(a1));
  s.p2 = l1 * Vec2(std::cos(a1), std::sin(a1)) + lc2 * Vec2(std::cos(a12), std::sin(a12));
  s.v2 = l1 * w1 * Vec2(-std::sin(a1), std::cos(a1)) + lc2 * w12 * Vec2(-std::sin(a12), std::cos(a12));
  s.w1 = w1;
  s.w2 = w12;
  return s;
}

// L = T - P with T = sum ½ m |v_com|² + ½ I ω², P = sum m g y_com.
double lagrangian(const ArmParameters& p, const Vec2& q, const Vec2& dq) {
  const LinkState s = link_state(p, q, dq);
  const double T = 0.5 * p.masses[0] * s.v1.squaredNorm() + 0.5 * p.inertia[0] * s.w1 * s.w1 +
                   0.5 * p.masses[1] * s.v2.squaredNorm() + 0.5 * p.inertia[1] * s.w2 * s.w2;
  const double P = p.gravity * (p.masses[0] * s.p1[1] + p.masses[1] * s.p2[1]);
  return T - P;
}

// The generalised force d/dt ∂L/∂q̇ − ∂L/∂q that produces acceleration ddq at (q, dq), all
// derivatives numerical. The time derivative is taken along q(t) = q + t dq + ½ t² ddq, by the
// fourth-order stencil: forward dynamics reaches |q̈| ~ 1e3 rad/s² on the light second link of
// other_arm(), and the second-order stencil's h² truncation term would then reach ~1e-5 N m.
Vec2 euler_lagrange_torque(const ArmParameters& p, const Vec2& q, const Vec2& dq, const Vec2& ddq) {
  auto momentum_at = [&](double t) {
    const Vec2 qt = q + t * dq + 0.5 * t * t * ddq;
    const Vec2 dqt = dq + t * ddq;
    return fd::gradient([&](const Vec2& v) { return lagrangian(p, qt, v); }, dqt, fd::kNestedStep);
  };
  const Vec2 dmomentum = fd::derivative_fourth_order(momentum_at, 0.0, fd::kNestedStep);
  const Vec2 dL_dq = fd::gradient([&](const Vec2& x) { return lagrangian(p, x, dq); }, q);
  return dmomentum - dL_dq;
}

// ---------------------------------------------------------------------------------------------
// Property 1 and Property 2

TEST(ArmProperties, MassMatrixIsSymmetricPositiveDefinite) {
  for (const auto& arm_case : arms()) {
    SCOPED_TRACE(arm_case.name);
    const TwoLinkArm arm(arm_case.parameters);
    RandomStates rng(11);
    for (int i = 0; i < kStates; ++i) {
      const Vec2 q = rng.q();
      const Mat2 M = arm.mass_matrix(q);
      // Symmetry is exact: both off-diagonal entries come from the same expression.
      EXPECT_EQ(M(0, 1), M(1, 0));
      // Sylvester's criterion; det M >= I1 I2 + ... > 0, so a strict > 0 is a real check.
      EXPECT_GT(M(0, 0), 0.0);
      EXPECT_GT(M.determinant(), 0.0);
    }
  }
}

TEST(ArmProperties, MdotMinusTwoCIsSkewSymmetric) {
  for (const auto& arm_case : arms()) {
    SCOPED_TRACE(arm_case.name);
    const TwoLinkArm arm(arm_case.parameters);
    RandomStates rng(12);
    for (int i = 0; i < kStates; ++i) {
      const Vec2 q = rng.q(), dq = rng.dq(), x = rng.vec(-1.0, 1.0);
      const Mat2 Mdot = fd::derivative_along([&](const Vec2& qt) { return arm.mass_matrix(qt); }, q, dq);
      const Mat2 N = Mdot - 2.0 * arm.coriolis(q, dq);
      // |M| <= 0.4 kg m², |q̇| <= 3 rad/s: the FD error of Ṁ is ~1e-10; |x| <= 1.5 -> 1e-8.
      EXPECT_NEAR(x.dot(N * x), 0.0, 1e-8);
      EXPECT_NEAR((N + N.transpose()).norm(), 0.0, 1e-8);
      // And Ṁ = C + Cᵀ, which is the same identity for the Christoffel C.
      const Mat2 C = arm.coriolis(q, dq);
      EXPECT_NEAR((Mdot - C - C.transpose()).norm(), 0.0, 1e-8);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Kinematics

TEST(ArmKinematics, JacobianMatchesFiniteDifferenceOfEndEffector) {
  for (const auto& arm_case : arms()) {
    SCOPED_TRACE(arm_case.name);
    const TwoLinkArm arm(arm_case.parameters);
    RandomStates rng(21);
    for (int i = 0; i < kStates; ++i) {
      const Vec2 q = rng.q();
      const Mat2 J_fd = fd::jacobian([&](const Vec2& x) { return arm.end_effector(x); }, q);
      // |p_wc| <= 0.75 m: FD error ~2e-10 m/rad; 1e-8 leaves a factor 50.
      EXPECT_LT((arm.jacobian(q) - J_fd).cwiseAbs().maxCoeff(), 1e-8);
    }
  }
}

TEST(ArmKinematics, JacobianRateMatchesTimeDerivativeOfJacobian) {
  for (const auto& arm_case : arms()) {
    SCOPED_TRACE(arm_case.name);
    const TwoLinkArm arm(arm_case.parameters);
    RandomStates rng(22);
    for (int i = 0; i < kStates; ++i) {
      const Vec2 q = rng.q(), dq = rng.dq();
      const Mat2 dJ_fd = fd::derivative_along([&](const Vec2& x) { return arm.jacobian(x); }, q, dq);
      // |J_p| <= 0.75 m, rates of 3 rad/s: FD error ~2e-10 (worst seen); 1e-8 is 50 above it.
      EXPECT_LT((arm.jacobian_derivative(q, dq) - dJ_fd).cwiseAbs().maxCoeff(), 1e-8);
    }
  }
}

TEST(ArmKinematics, JacobianDeterminantIsL1L2SinQ2) {
  for (const auto& arm_case : arms()) {
    SCOPED_TRACE(arm_case.name);
    const TwoLinkArm arm(arm_case.parameters);
    const double l1 = arm_case.parameters.lengths[0], l2 = arm_case.parameters.lengths[1];
    RandomStates rng(23);
    for (int i = 0; i < kStates; ++i) {
      const Vec2 q = rng.q();
      // A 2x2 determinant of O(0.5 m) entries: a few ulps of 0.25 m², so 1e-14.
      EXPECT_NEAR(arm.jacobian_determinant(q), l1 * l2 * std::sin(q[1]), 1e-14);
      EXPECT_NEAR(arm.jacobian(q).determinant(), l1 * l2 * std::sin(q[1]), 1e-14);
    }
    // Singular (Assumption 1) with the arm stretched or folded.
    EXPECT_NEAR(arm.jacobian(Vec2(0.7, 0.0)).determinant(), 0.0, 1e-14);
    EXPECT_NEAR(arm.jacobian(Vec2(0.7, std::numbers::pi)).determinant(), 0.0, 1e-14);
  }
}

TEST(ArmKinematics, EndEffectorAtPaperInitialPose) {
  // conventions.md: q(0) = (π/2, −π/2) puts the default arm's tip at (0.3, 0.3) with θ = 0.
  const TwoLinkArm arm(default_arm());
  ArmData d;
  arm.compute(Vec2(std::numbers::pi / 2, -std::numbers::pi / 2), Vec2::Zero(), d);
  EXPECT_NEAR(d.p_wc[0], 0.3, 1e-15);  // cos(π/2) ≈ 6e-17 is the only rounding
  EXPECT_NEAR(d.p_wc[1], 0.3, 1e-15);
  EXPECT_NEAR(d.theta, 0.0, 1e-15);
}

TEST(ArmKinematics, ComputeAgreesWithSingleQuantityAccessors) {
  const TwoLinkArm arm(with_gravity(other_arm(), 9.81));
  RandomStates rng(24);
  for (int i = 0; i < 20; ++i) {
    const Vec2 q = rng.q(), dq = rng.dq();
    ArmData d;
    arm.compute(q, dq, d);
    // Same code path, so exact equality.
    EXPECT_EQ(d.p_wc, arm.end_effector(q));
    EXPECT_EQ(d.J_p, arm.jacobian(q));
    EXPECT_EQ(d.dJ_p, arm.jacobian_derivative(q, dq));
    EXPECT_EQ(d.M, arm.mass_matrix(q));
    EXPECT_EQ(d.C, arm.coriolis(q, dq));
    EXPECT_EQ(d.g, arm.gravity(q));
  }
}

// ---------------------------------------------------------------------------------------------
// Energy and dynamics

TEST(ArmDynamics, GravityIsGradientOfPotentialEnergy) {
  for (const auto& arm_case : arms()) {
    SCOPED_TRACE(arm_case.name);
    const TwoLinkArm arm(arm_case.parameters);
    RandomStates rng(31);
    for (int i = 0; i < kStates; ++i) {
      const Vec2 q = rng.q();
      const Vec2 g_fd = fd::gradient([&](const Vec2& x) { return arm.potential_energy(x); }, q);
      // |P| <= 9.81 · 2.7 kg · 0.75 m ≈ 20 J: FD error ~5e-9 N m; 1e-7 is a factor 20 above it.
      EXPECT_LT((arm.gravity(q) - g_fd).cwiseAbs().maxCoeff(), 1e-7);
    }
  }
}

TEST(ArmDynamics, KineticEnergyMatchesLinkVelocities) {
  for (const auto& arm_case : arms()) {
    SCOPED_TRACE(arm_case.name);
    const ArmParameters& p = arm_case.parameters;
    const TwoLinkArm arm(p);
    RandomStates rng(32);
    for (int i = 0; i < kStates; ++i) {
      const Vec2 q = rng.q(), dq = rng.dq();
      const double T = lagrangian(with_gravity(p, 0.0), q, dq);  // P = 0 without gravity
      // T <= ~10 J, computed two ways in double: 1e-12 is many ulps of it.
      EXPECT_NEAR(arm.kinetic_energy(q, dq), T, 1e-12);
    }
  }
}

TEST(ArmDynamics, MassCoriolisGravityMatchEulerLagrange) {
  for (const auto& arm_case : arms()) {
    SCOPED_TRACE(arm_case.name);
    const ArmParameters& p = arm_case.parameters;
    const TwoLinkArm arm(p);
    RandomStates rng(33);
    for (int i = 0; i < kStates; ++i) {
      const Vec2 q = rng.q(), dq = rng.dq(), ddq = rng.vec(-20.0, 20.0);
      const Vec2 tau_model = arm.mass_matrix(q) * ddq + arm.coriolis(q, dq) * dq + arm.gravity(q);
      // Nested differences (kNestedStep): rounding ~eps |L| / h² ~ 1e-8 N m dominates (worst
      // seen 8e-8); 1e-6 N m against torques of O(1..10) N m still catches any wrong term.
      EXPECT_LT((tau_model - euler_lagrange_torque(p, q, dq, ddq)).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
}

TEST(ArmDynamics, ForwardDynamicsSatisfiesEulerLagrange) {
  for (const auto& arm_case : arms()) {
    SCOPED_TRACE(arm_case.name);
    const ArmParameters& p = arm_case.parameters;
    const TwoLinkArm arm(p);
    RandomStates rng(34);
    for (int i = 0; i < kStates; ++i) {
      const Vec2 q = rng.q(), dq = rng.dq(), tau = rng.vec(-5.0, 5.0);
      const Vec2 ddq = arm.forward_dynamics(q, dq, tau);
      // Library-internal consistency: one 2x2 solve, relative rounding ~1e-15 of |M q̈| which
      // can reach ~1e2 N m at near-singular M directions; 1e-10 N m.
      const Vec2 tau_model = arm.mass_matrix(q) * ddq + arm.coriolis(q, dq) * dq + arm.gravity(q);
      EXPECT_LT((tau_model - tau).cwiseAbs().maxCoeff(), 1e-10);
      // Independent check, same tolerance reasoning as MassCoriolisGravityMatchEulerLagrange.
      EXPECT_LT((euler_lagrange_torque(p, q, dq, ddq) - tau).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
}

TEST(ArmDynamics, StaticFormOfForwardDynamicsMatchesConvenienceForm) {
  const TwoLinkArm arm(with_gravity(other_arm(), 9.81));
  RandomStates rng(35);
  for (int i = 0; i < 20; ++i) {
    const Vec2 q = rng.q(), dq = rng.dq(), tau = rng.vec(-5.0, 5.0);
    ArmData d;
    arm.compute(q, dq, d);
    EXPECT_EQ(TwoLinkArm::forward_dynamics(d, dq, tau), arm.forward_dynamics(q, dq, tau));  // same path
  }
}

// ---------------------------------------------------------------------------------------------
// Parameter validation

struct BadParameter {
  std::string name;  // the text the message must contain
  std::function<void(ArmParameters&)> spoil;
};

TEST(ArmValidation, ConstructorRejectsInvalidParametersNamingThem) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<BadParameter> cases;
  for (int i = 0; i < 2; ++i) {
    const std::string k = "[" + std::to_string(i) + "]";
    for (double v : {0.0, -0.1, nan, inf}) {
      cases.push_back({"arm.lengths" + k, [i, v](ArmParameters& p) { p.lengths[i] = v; }});
      cases.push_back({"arm.masses" + k, [i, v](ArmParameters& p) { p.masses[i] = v; }});
      cases.push_back({"arm.inertia" + k, [i, v](ArmParameters& p) { p.inertia[i] = v; }});
    }
    for (double v : {-1e-9, 0.3 + 1e-9, nan}) {  // outside [0, l] with l = 0.3
      cases.push_back({"arm.com" + k, [i, v](ArmParameters& p) { p.com[i] = v; }});
    }
  }
  cases.push_back({"arm.gravity", [nan](ArmParameters& p) { p.gravity = nan; }});
  cases.push_back({"arm.gravity", [inf](ArmParameters& p) { p.gravity = inf; }});

  for (const auto& c : cases) {
    ArmParameters p;
    c.spoil(p);
    SCOPED_TRACE(c.name);
    try {
      TwoLinkArm arm(p);
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.name), std::string::npos) << e.what();
    }
  }
}

TEST(ArmValidation, ConstructorAcceptsCentreOfMassAtLinkEnds) {
  ArmParameters p;
  p.com = {0.0, 0.3};  // both ends of [0, l] are allowed
  EXPECT_NO_THROW(TwoLinkArm{p});
  p.gravity = -9.81;  // any finite gravity
  EXPECT_NO_THROW(TwoLinkArm{p});
}

}  // namespace
}  // namespace visforce
