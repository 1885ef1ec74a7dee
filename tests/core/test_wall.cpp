// Compliant wall, eq. (8) with the sign of conventions.md: F = K_e (p_wc0 − p_wc).
#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "visforce/core/wall.hpp"

namespace visforce {
namespace {

WallParameters wall_parameters(ContactModel contact, Vec2 stiffness = Vec2(200.0, 0.0)) {
  WallParameters p;
  p.stiffness = stiffness;
  p.rest_point = Vec2(0.3, 0.1);
  p.contact = contact;
  return p;
}

void expect_invalid_wall(const WallParameters& p, const std::string& name) {
  try {
    Wall wall(p);
    ADD_FAILURE() << "no exception for " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

// Differences of O(0.1) m times O(100) N/m: a few ulps, so 1e-12 N is exact up to rounding.
constexpr double kForceTolerance = 1e-12;

TEST(WallForce, PushingIntoTheWallGivesPositiveNormalForce) {
  for (ContactModel contact : {ContactModel::bilateral, ContactModel::unilateral}) {
    const Wall wall(wall_parameters(contact));
    const Vec2 p_wc(0.3 - 0.09, 0.2);  // 9 cm into the wall (x < x0)
    EXPECT_GT(wall.force(p_wc)[0], 0.0);
    EXPECT_NEAR(wall.force(p_wc)[0], 18.0, kForceTolerance);  // Sec. IV-B: 200 N/m · 0.09 m
    EXPECT_NEAR(wall.penetration(p_wc), 0.09, 1e-15);
    EXPECT_TRUE(wall.in_contact(p_wc));
  }
}

TEST(WallForce, ForceIsStiffnessTimesRestPointMinusPosition) {
  const Wall wall(wall_parameters(ContactModel::bilateral, Vec2(250.0, 40.0)));
  std::mt19937 gen(51);
  std::uniform_real_distribution<double> pos(-0.5, 0.5);
  for (int i = 0; i < 100; ++i) {
    const Vec2 p_wc(0.3 + pos(gen), 0.1 + pos(gen));
    const Vec2 expected(250.0 * (0.3 - p_wc[0]), 40.0 * (0.1 - p_wc[1]));
    EXPECT_LT((wall.force(p_wc) - expected).cwiseAbs().maxCoeff(), kForceTolerance);
  }
}

TEST(WallForce, UnilateralWallGivesNoForceOutOfContact) {
  const Wall wall(wall_parameters(ContactModel::unilateral, Vec2(200.0, 30.0)));
  const Vec2 in_front(0.31, 0.5);  // 1 cm in front of the surface
  EXPECT_FALSE(wall.in_contact(in_front));
  EXPECT_EQ(wall.force(in_front), Vec2::Zero());  // also no tangential spring force
  EXPECT_LT(wall.penetration(in_front), 0.0);
  // On the surface the contact still holds, with zero normal force.
  const Vec2 on_surface(0.3, 0.5);
  EXPECT_TRUE(wall.in_contact(on_surface));
  EXPECT_EQ(wall.force(on_surface)[0], 0.0);
}

TEST(WallForce, BilateralWallKeepsPullingOutOfContact) {
  const Wall wall(wall_parameters(ContactModel::bilateral));
  const Vec2 in_front(0.31, 0.1);
  EXPECT_TRUE(wall.in_contact(in_front));
  EXPECT_LT(wall.force(in_front)[0], 0.0);
  EXPECT_NEAR(wall.force(in_front)[0], -2.0, kForceTolerance);  // 200 N/m · (−0.01 m)
}

TEST(WallValidation, ConstructorRejectsBadStiffnessAndRestPoint) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double k : {0.0, -1.0, nan, inf}) {
    expect_invalid_wall(wall_parameters(ContactModel::bilateral, Vec2(k, 0.0)), "wall.stiffness[0]");
  }
  for (double k : {-1e-9, -5.0, nan, inf}) {
    expect_invalid_wall(wall_parameters(ContactModel::bilateral, Vec2(200.0, k)), "wall.stiffness[1]");
  }
  WallParameters p = wall_parameters(ContactModel::bilateral);
  p.rest_point[0] = nan;
  expect_invalid_wall(p, "wall.rest_point[0]");
  p = wall_parameters(ContactModel::bilateral);
  p.rest_point[1] = inf;
  expect_invalid_wall(p, "wall.rest_point[1]");
  // k_ey = 0 (no tangential stiffness, the paper's frictionless plane) is allowed.
  EXPECT_NO_THROW(Wall(wall_parameters(ContactModel::bilateral, Vec2(200.0, 0.0))));
}

}  // namespace
}  // namespace visforce
