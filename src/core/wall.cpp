#include "visforce/core/wall.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"

namespace visforce {

Wall::Wall(const WallParameters& p) : p_(p) {
  auto fail = [](const char* name, double value, const char* rule) {
    throw std::invalid_argument(std::string("wall.") + name + " = " + format_shortest(value) + ": " + rule);
  };
  if (!(std::isfinite(p.stiffness[0]) && p.stiffness[0] > 0)) fail("stiffness[0]", p.stiffness[0], "must be > 0");
  if (!(std::isfinite(p.stiffness[1]) && p.stiffness[1] >= 0)) fail("stiffness[1]", p.stiffness[1], "must be >= 0");
  if (!std::isfinite(p.rest_point[0])) fail("rest_point[0]", p.rest_point[0], "must be finite");
  if (!std::isfinite(p.rest_point[1])) fail("rest_point[1]", p.rest_point[1], "must be finite");
}

bool Wall::in_contact(const Vec2& p_wc) const {
  return p_.contact == ContactModel::bilateral || penetration(p_wc) >= 0.0;
}

Vec2 Wall::force(const Vec2& p_wc) const {
  if (!in_contact(p_wc)) return Vec2::Zero();
  return p_.stiffness.cwiseProduct(p_.rest_point - p_wc);
}

}  // namespace visforce
