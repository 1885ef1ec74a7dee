// Theorem 2 in three dimensions (spatial_dissipation.hpp, docs/three-d.md) along Panda runs: V̇ is
// −xᵀQx + xᵀBw at every sample with Q and B built apart from the loop, and with P(γ) ⪰ 0 along a run
// ∫‖z‖² ≤ γ²∫‖w‖² + 2(V(0) − V(T)), for the known and the implementable loop.
#include "visforce/spatial/spatial_dissipation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "spatial/spatial_fixtures.hpp"
#include "visforce/core/l2_gain.hpp"

namespace visforce {
namespace {

using test::loop;
using test::options;
using test::plant;
using test::ready;
using test::table;

using test::moving;

class SpatialTheorem2 : public ::testing::TestWithParam<TargetVelocity> {};

TEST_P(SpatialTheorem2, VdotIsMinusXQxPlusXBwAtEverySample) {
  const SpatialClosedLoop l = loop(GetParam(), moving());
  const SpatialSimulationResult r = simulate(l, l.initial_state(ready(), Eigen::VectorXd::Zero(7)), options(2.5));
  ASSERT_EQ(r.status, RunStatus::ok);
  const SpatialDissipationModel m = SpatialDissipationModel::from(l.controller(), SpatialOutputWeights{
      Eigen::VectorXd::Constant(7, 0.5), Vector6d::Ones()});
  const RobotModel arm = test::panda_urdf();
  RobotData rd = arm.make_data();
  WallTaskData td = l.plant().make_data();
  for (const SpatialSample& s : r.samples) {
    l.plant().evaluate(s.q, s.dq, s.p_o, td);
    const Eigen::MatrixXd M = arm.mass_matrix(s.q, rd);
    Eigen::VectorXd x(13), w(5);
    x << s.xi, s.s;
    w << s.d, s.v_o;
    const double model = -x.dot(spatial_dissipation_Q(m, td.J_y) * x) +
                         x.dot(spatial_dissipation_B(m, td.J_y, td.J_tool.topRows<3>(), M) * w);
    // The loop's uᵀν + xᵀBw against Q and B from the task alone: the same terms summed apart, to
    // rounding of the largest (K_ξ ξ², ~1e-1 at the start).
    EXPECT_NEAR(s.uv + s.supply_w, model, 1e-10 * (1.0 + std::abs(model))) << s.t;
  }
}

TEST_P(SpatialTheorem2, WithPAtLeastZeroAlongTheRunTheL2BoundHolds) {
  const SpatialClosedLoop l = loop(GetParam(), moving());
  const SpatialSimulationResult r = simulate(l, l.initial_state(ready(), Eigen::VectorXd::Zero(7)), options(2.5));
  ASSERT_EQ(r.status, RunStatus::ok);
  Vector6d eps_s;
  eps_s << 1e-3, 1e-3, 1e-3, 0.1, 0.1, 0.1;
  const SpatialDissipationModel m = SpatialDissipationModel::from(l.controller(), {Eigen::VectorXd::Constant(7, 0.5), eps_s});
  const RobotModel arm = test::panda_urdf();
  RobotData rd = arm.make_data();
  WallTaskData td = l.plant().make_data();
  double gamma = 0;
  for (const SpatialSample& s : r.samples) {
    l.plant().evaluate(s.q, s.dq, s.p_o, td);
    const auto g = spatial_gamma_min(m, td.J_y, td.J_tool.topRows<3>(), arm.mass_matrix(s.q, rd));
    ASSERT_TRUE(g) << "Q − ½εᵀε is not positive definite at t = " << s.t;
    gamma = std::max(gamma, *g);
  }
  // At the run's worst γ_min, P ⪰ 0 at every sample, and 1 % below it not.
  double worst_at = INFINITY, worst_below = INFINITY;
  for (const SpatialSample& s : r.samples) {
    l.plant().evaluate(s.q, s.dq, s.p_o, td);
    const Eigen::MatrixXd M = arm.mass_matrix(s.q, rd);
    worst_at = std::min(worst_at, smallest_eigenvalue(spatial_theorem2_P(m, td.J_y, td.J_tool.topRows<3>(), M, gamma)));
    worst_below = std::min(worst_below, smallest_eigenvalue(spatial_theorem2_P(m, td.J_y, td.J_tool.topRows<3>(), M, 0.99 * gamma)));
  }
  EXPECT_GE(worst_at, -1e-12);  // rounding of P's O(1e-1) entries
  EXPECT_LT(worst_below, 0.0);
  // The bound of Theorem 2 for this run (its z with the fixture's weights, which m has: the loop's integrals).
  const SpatialSample& last = r.samples.back();
  const double bound = gamma * gamma * last.w_energy + 2.0 * (r.samples.front().V - last.V);
  EXPECT_LE(last.z_energy, bound);
  EXPECT_GT(last.w_energy, 0.0);
  RecordProperty("gamma", std::to_string(gamma));
}

INSTANTIATE_TEST_SUITE_P(Loops, SpatialTheorem2, ::testing::Values(TargetVelocity::known, TargetVelocity::unknown),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace visforce
