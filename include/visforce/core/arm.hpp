#pragma once
// Two-link planar manipulator: eqs. (1)-(3) and (5) of the paper.
#include <array>

#include "visforce/core/types.hpp"

namespace visforce {

/// Physical parameters of the two-link arm. Lengths l_i [m], masses m_i [kg], centre-of-mass
/// distances lc_i from joint i [m], inertias I_i about the centre of mass [kg m^2], gravity
/// [m/s^2] acting along -Y_w (0: the arm moves in a horizontal plane).
struct ArmParameters {
  std::array<double, 2> lengths{0.3, 0.3};
  std::array<double, 2> masses{1.0, 1.0};
  std::array<double, 2> com{0.15, 0.15};
  std::array<double, 2> inertia{0.0075, 0.0075};
  double gravity = 0.0;
};

/// Sines and cosines of q1, q2 and θ = q1 + q2: the only transcendental functions the arm needs.
/// They depend on the joint angles alone, not on the arm's parameters, so a plant and a controller
/// with different models of the arm can share them at the same q.
struct JointTrig {
  double c1 = 1, s1 = 0, c2 = 1, s2 = 0, c12 = 1, s12 = 0;
};

/// Everything the arm model computes at one state (q, q̇), from one set of sines and cosines.
/// The workspace of TwoLinkArm::compute; fixed-size, so filling it never allocates.
struct ArmData {
  double c1 = 0, s1 = 0, c2 = 0, s2 = 0, c12 = 0, s12 = 0;
  double theta = 0;  ///< θ = q1 + q2 [rad]
  Vec2 p_wc;         ///< end-effector (camera, contact point) position in Σ_w [m]
  Mat2 J_p;          ///< J_p = ∂p_wc/∂q (5) [m/rad]
  Mat2 dJ_p;         ///< J̇_p(q, q̇) [m/(rad s)]
  Mat2 M;            ///< inertia matrix M(q) of (1) [kg m^2]
  Mat2 C;            ///< Coriolis matrix C(q, q̇) of (1), Christoffel form [kg m^2/s]
  Vec2 g;            ///< gravity vector g(q) of (1) [N m]
};

/// The two-link planar arm: immutable model; all functions are const and allocation-free.
/// q1 is measured from X_w, q2 relative to link 1, θ = q1 + q2.
class TwoLinkArm {
 public:
  /// Throws std::invalid_argument naming the parameter when a length, mass or inertia is not
  /// positive and finite, a centre of mass lies outside [0, l_i], or gravity is not finite.
  explicit TwoLinkArm(const ArmParameters& parameters);

  const ArmParameters& parameters() const { return p_; }

  /// Fills `data` with kinematics, J_p, J̇_p, M, C and g at (q, q̇).
  void compute(const Vec2& q, const Vec2& dq, ArmData& data) const;
  /// The same from the sines and cosines of q computed beforehand: `trig` must be trig(q).
  void compute(const JointTrig& trig, const Vec2& q, const Vec2& dq, ArmData& data) const;
  /// Two sine/cosine pairs (q1, q2); θ's pair from the angle-sum formulas.
  static JointTrig trig(const Vec2& q);

  /// End-effector position p_wc(q) [m].
  Vec2 end_effector(const Vec2& q) const;
  /// Manipulator Jacobian J_p(q) of (2), (5).
  Mat2 jacobian(const Vec2& q) const;
  /// Its time derivative J̇_p(q, q̇).
  Mat2 jacobian_derivative(const Vec2& q, const Vec2& dq) const;
  /// det J_p(q) = l1 l2 sin q2 [m^2]; zero at the singular configurations (Assumption 1).
  double jacobian_determinant(const Vec2& q) const;
  /// Inertia matrix M(q) of (1) (Property 1: symmetric positive definite).
  Mat2 mass_matrix(const Vec2& q) const;
  /// Coriolis matrix C(q, q̇) of (1) in the Christoffel form (Property 2).
  Mat2 coriolis(const Vec2& q, const Vec2& dq) const;
  /// Gravity vector g(q) of (1).
  Vec2 gravity(const Vec2& q) const;

  /// Kinetic energy ½ q̇ᵀ M q̇ and potential energy (zero at y = 0 of each centre of mass) [J].
  double kinetic_energy(const Vec2& q, const Vec2& dq) const;
  double potential_energy(const Vec2& q) const;

  /// Forward dynamics of (3): q̈ = M⁻¹(τ_total − C q̇ − g), where τ_total = τ + J_pᵀ(F + d) is
  /// every generalised force on the joints. Uses the data of compute() at the same (q, q̇).
  static Vec2 forward_dynamics(const ArmData& data, const Vec2& dq, const Vec2& tau_total);
  /// Convenience form that computes the data itself.
  Vec2 forward_dynamics(const Vec2& q, const Vec2& dq, const Vec2& tau_total) const;

 private:
  ArmParameters p_;
  // Constant terms of M, C and g, precomputed at construction.
  double a1_, a2_, a3_;     // M11 = a1 + 2 a2 c2, M12 = a3 + a2 c2, M22 = a3
  double g1_, g2_;          // g = gravity * [g1 c1 + g2 c12, g2 c12]
};

}  // namespace visforce
