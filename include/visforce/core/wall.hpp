#pragma once
// Frictionless, elastically compliant wall: eq. (8) of the paper, with the sign of
// conventions.md (F is the force the wall exerts on the end-effector).

#include <array>

#include "visforce/core/enum_names.hpp"
#include "visforce/core/types.hpp"

namespace visforce {

enum class ContactModel {
  bilateral,   ///< the paper's assumption: contact is never lost, the spring also pulls
  unilateral,  ///< F = 0 once the end-effector leaves the wall (x0 − x < 0)
};

/// `wall.contact`.
inline constexpr std::array<EnumName<ContactModel>, 2> kContactModelNames{{
    {ContactModel::bilateral, "bilateral"}, {ContactModel::unilateral, "unilateral"}}};
constexpr const auto& enum_names(ContactModel) { return kContactModelNames; }

/// Wall parameters: stiffness K_e = diag(k_ex, k_ey) [N/m] and the rest point p_wc0 [m], whose x
/// is the undeformed surface x0. The wall occupies the half-space x < x0.
struct WallParameters {
  Vec2 stiffness{200.0, 0.0};
  Vec2 rest_point{0.3, 0.0};
  ContactModel contact = ContactModel::bilateral;
};

class Wall {
 public:
  /// Throws std::invalid_argument when k_ex is not positive, k_ey negative, or a value not finite.
  explicit Wall(const WallParameters& parameters);

  const WallParameters& parameters() const { return p_; }

  /// Contact force (8) as the physics requires it: F = K_e (p_wc0 − p_wc) [N]; zero for the
  /// unilateral wall when out of contact. F_x > 0 while the arm pushes into the wall.
  Vec2 force(const Vec2& p_wc) const;
  /// Penetration x0 − x [m]; negative when the end-effector is in front of the surface.
  double penetration(const Vec2& p_wc) const { return p_.rest_point[0] - p_wc[0]; }
  /// Whether the wall touches the end-effector (always, for the bilateral wall).
  bool in_contact(const Vec2& p_wc) const;

 private:
  WallParameters p_;
};

}  // namespace visforce
