#include "visforce/core/arm.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"

namespace visforce {
namespace {

void require(bool ok, const char* name, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument(std::string("arm.") + name + " = " + format_shortest(value) + ": " + rule);
  }
}

}  // namespace

TwoLinkArm::TwoLinkArm(const ArmParameters& p) : p_(p) {
  static const char* kLengths[] = {"lengths[0]", "lengths[1]"};
  static const char* kMasses[] = {"masses[0]", "masses[1]"};
  static const char* kCom[] = {"com[0]", "com[1]"};
  static const char* kInertia[] = {"inertia[0]", "inertia[1]"};
  for (int i = 0; i < 2; ++i) {
    require(std::isfinite(p.lengths[i]) && p.lengths[i] > 0, kLengths[i], p.lengths[i], "must be > 0");
    require(std::isfinite(p.masses[i]) && p.masses[i] > 0, kMasses[i], p.masses[i], "must be > 0");
    require(std::isfinite(p.com[i]) && p.com[i] >= 0 && p.com[i] <= p.lengths[i], kCom[i], p.com[i],
            "must lie in [0, the link's length]");
    require(std::isfinite(p.inertia[i]) && p.inertia[i] > 0, kInertia[i], p.inertia[i], "must be > 0");
  }
  require(std::isfinite(p.gravity), "gravity", p.gravity, "must be finite");
  const double m1 = p.masses[0], m2 = p.masses[1], l1 = p.lengths[0];
  const double lc1 = p.com[0], lc2 = p.com[1], I1 = p.inertia[0], I2 = p.inertia[1];
  a1_ = m1 * lc1 * lc1 + I1 + m2 * (l1 * l1 + lc2 * lc2) + I2;
  a2_ = m2 * l1 * lc2;
  a3_ = m2 * lc2 * lc2 + I2;
  g1_ = m1 * lc1 + m2 * l1;
  g2_ = m2 * lc2;
}

JointTrig TwoLinkArm::trig(const Vec2& q) {
  JointTrig t;
  // sin and cos of the same angle: the compiler makes each pair one sincos call.
  t.c1 = std::cos(q[0]);
  t.s1 = std::sin(q[0]);
  t.c2 = std::cos(q[1]);
  t.s2 = std::sin(q[1]);
  t.c12 = t.c1 * t.c2 - t.s1 * t.s2;
  t.s12 = t.s1 * t.c2 + t.c1 * t.s2;
  return t;
}

void TwoLinkArm::compute(const Vec2& q, const Vec2& dq, ArmData& d) const { compute(trig(q), q, dq, d); }

void TwoLinkArm::compute(const JointTrig& t, const Vec2& q, const Vec2& dq, ArmData& d) const {
  const double l1 = p_.lengths[0], l2 = p_.lengths[1];
  d.theta = q[0] + q[1];
  d.c1 = t.c1;
  d.s1 = t.s1;
  d.c2 = t.c2;
  d.s2 = t.s2;
  d.c12 = t.c12;
  d.s12 = t.s12;
  const double x1 = l1 * t.c1, y1 = l1 * t.s1, x2 = l2 * t.c12, y2 = l2 * t.s12;
  d.p_wc << x1 + x2, y1 + y2;
  d.J_p << -y1 - y2, -y2,  //
      x1 + x2, x2;
  const double dtheta = dq[0] + dq[1];
  d.dJ_p << -x1 * dq[0] - x2 * dtheta, -x2 * dtheta,  //
      -y1 * dq[0] - y2 * dtheta, -y2 * dtheta;
  const double m12 = a3_ + a2_ * t.c2;
  d.M << a1_ + 2.0 * a2_ * t.c2, m12, m12, a3_;
  const double h = -a2_ * t.s2;  // h = -m2 l1 lc2 sin q2
  d.C << h * dq[1], h * dtheta, -h * dq[0], 0.0;
  d.g << p_.gravity * (g1_ * t.c1 + g2_ * t.c12), p_.gravity * g2_ * t.c12;
}

Vec2 TwoLinkArm::end_effector(const Vec2& q) const {
  ArmData d;
  compute(q, Vec2::Zero(), d);
  return d.p_wc;
}

Mat2 TwoLinkArm::jacobian(const Vec2& q) const {
  ArmData d;
  compute(q, Vec2::Zero(), d);
  return d.J_p;
}

Mat2 TwoLinkArm::jacobian_derivative(const Vec2& q, const Vec2& dq) const {
  ArmData d;
  compute(q, dq, d);
  return d.dJ_p;
}

double TwoLinkArm::jacobian_determinant(const Vec2& q) const {
  return p_.lengths[0] * p_.lengths[1] * std::sin(q[1]);
}

Mat2 TwoLinkArm::mass_matrix(const Vec2& q) const {
  ArmData d;
  compute(q, Vec2::Zero(), d);
  return d.M;
}

Mat2 TwoLinkArm::coriolis(const Vec2& q, const Vec2& dq) const {
  ArmData d;
  compute(q, dq, d);
  return d.C;
}

Vec2 TwoLinkArm::gravity(const Vec2& q) const {
  ArmData d;
  compute(q, Vec2::Zero(), d);
  return d.g;
}

double TwoLinkArm::kinetic_energy(const Vec2& q, const Vec2& dq) const {
  return 0.5 * dq.dot(mass_matrix(q) * dq);
}

double TwoLinkArm::potential_energy(const Vec2& q) const {
  // Heights of the two centres of mass; g(q) = ∂P/∂q.
  const double y1 = p_.com[0] * std::sin(q[0]);
  const double y2 = p_.lengths[0] * std::sin(q[0]) + p_.com[1] * std::sin(q[0] + q[1]);
  return p_.gravity * (p_.masses[0] * y1 + p_.masses[1] * y2);
}

Vec2 TwoLinkArm::forward_dynamics(const ArmData& d, const Vec2& dq, const Vec2& tau_total) {
  // M is 2x2 symmetric positive definite (Property 1): invert in closed form.
  const double det = d.M(0, 0) * d.M(1, 1) - d.M(0, 1) * d.M(1, 0);
  const Vec2 rhs = tau_total - d.C * dq - d.g;
  return Vec2(d.M(1, 1) * rhs[0] - d.M(0, 1) * rhs[1], -d.M(1, 0) * rhs[0] + d.M(0, 0) * rhs[1]) / det;
}

Vec2 TwoLinkArm::forward_dynamics(const Vec2& q, const Vec2& dq, const Vec2& tau_total) const {
  ArmData d;
  compute(q, dq, d);
  return forward_dynamics(d, dq, tau_total);
}

}  // namespace visforce
