#pragma once
// The chain layer's tests' loops: a shipped scenario, its loop on models/two_link.urdf, and V̇ along a
// loop's right-hand side.
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "finite_difference.hpp"
#include "robot/robot_fixtures.hpp"
#include "visforce/chain/chain_scenario.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce::test {

inline Eigen::VectorXd vec(const Vec2& v) { return Eigen::VectorXd(v); }

inline Scenario paper(const std::string& name) {
  return load_scenario_file(std::string(VISFORCE_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

// The scenario's loop with models/two_link.urdf as both the plant's and the controller's arm. The
// scenario's arm must be the file's (ArmParameters' defaults) with its gravity along −Y_w.
inline ChainClosedLoop two_link_chain_loop(const Scenario& sc) {
  const ArmParameters defaults;
  EXPECT_EQ(sc.plant.arm.lengths, defaults.lengths);
  EXPECT_EQ(sc.plant.arm.masses, defaults.masses);
  EXPECT_EQ(sc.plant.arm.com, defaults.com);
  EXPECT_EQ(sc.plant.arm.inertia, defaults.inertia);
  const RobotDescription d{model_path("two_link.urdf"), "base_link", "link2", "tool", "camera_optical",
                           Eigen::Vector3d(0, -sc.plant.arm.gravity, 0)};
  return make_chain_loop(sc, PlanarChain(RobotModel::from_urdf(d)));
}

/// A state of a three-joint loop near q0: each joint moved by up to 0.05 rad, each rate up to
/// 0.3 rad/s, drawn from `rng`.
inline ChainState random_state_near(const ChainClosedLoop& loop, const Eigen::VectorXd& q0, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> dq(-0.3, 0.3), dqq(-0.05, 0.05);
  Eigen::VectorXd q = q0;
  for (int i = 0; i < 3; ++i) q[i] += dqq(rng);
  return loop.initial_state(q, Eigen::Vector3d(dq(rng), dq(rng), dq(rng)));
}

/// V̇ at (t, x) along the right-hand side dx, by central differences of V(t + h, x + h dx) over q and
/// q̇ (the first 2n entries); `evaluate(t, y, sample)` fills the sample of the loop at (t, y).
template <class Evaluate>
double storage_rate(const ChainState& x, const ChainState& dx, double t, std::size_t n2, const Evaluate& evaluate) {
  const auto V_at = [&](double h) {
    ChainState y = x;
    for (std::size_t i = 0; i < n2; ++i) y[i] += h * dx[i];
    ChainSample s;
    evaluate(t + h, y, s);
    return s.V;
  };
  return fd::derivative(V_at, 0.0);
}

}  // namespace visforce::test
