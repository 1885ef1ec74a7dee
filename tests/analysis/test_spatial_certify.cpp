// The three-dimensional certificate (analysis/spatial_certify.hpp) on the shipped Panda scenario,
// shortened: its figures against the same quantities computed apart from the run's samples, the
// verdict's direction on either side of γ_min, the box around the runs, and its determinism.
#include "visforce/analysis/spatial_certify.hpp"

#include <gtest/gtest.h>

#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/core/l2_gain.hpp"
#include "visforce/io/spatial_scenario_file.hpp"
#include "visforce/spatial/spatial_dissipation.hpp"
#endif

namespace visforce {
namespace {

#if VISFORCE_HAS_URDF

SpatialScenario panda(const std::vector<std::string>& sets = {}) {
  std::vector<std::string> all{"simulation.duration=2", "analysis.region.starts=6"};
  all.insert(all.end(), sets.begin(), sets.end());
  return load_spatial_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/panda_wall.yaml", all);
}

const SpatialCertificate& at_20() {
  static const SpatialCertificate c = certify_spatial(panda());
  return c;
}

TEST(SpatialCertify, AlongTheRunItsFiguresAreTheSamplesOwn) {
  const SpatialScenario sc = panda();
  const SpatialCertificate& c = at_20();
  const SpatialLoopCertificate& k = c.loops[0];
  ASSERT_EQ(k.loop, TargetVelocity::known);
  ASSERT_EQ(k.run_status, RunStatus::ok);
  // The run again, and γ_min and λ_min(P(20)) at each of its samples from the dissipation model.
  const SpatialClosedLoop loop = make_spatial_loop(sc);
  const SpatialSimulationResult r = simulate(sc, loop);
  ASSERT_EQ(r.samples.size(), k.samples);
  const SpatialDissipationModel m = SpatialDissipationModel::from(loop.controller(), sc.weights);
  const WallTask& task = loop.controller().task();
  WallTaskData d = task.make_data();
  RobotData robot = task.model().make_data();
  double worst_gamma = 0, worst_eig = 1e300, worst_uv = -1e300;
  for (const SpatialSample& s : r.samples) {
    task.evaluate(s.q, s.dq, s.p_o, d);
    const Eigen::MatrixXd M = task.model().mass_matrix(s.q, robot);
    worst_gamma = std::max(worst_gamma, spatial_gamma_min(m, d.J_y, d.J_tool.topRows<3>(), M).value());
    worst_eig = std::min(worst_eig, smallest_eigenvalue(spatial_theorem2_P(m, d.J_y, d.J_tool.topRows<3>(), M, 20.0)));
    worst_uv = std::max(worst_uv, s.uv);
  }
  ASSERT_TRUE(k.gamma_min);
  EXPECT_EQ(*k.gamma_min, worst_gamma);
  EXPECT_EQ(k.P_min_eig, worst_eig);
  EXPECT_EQ(k.max_uv, worst_uv);
  EXPECT_LT(k.max_uv, 0) << "Lemma 1's supply is dissipated: u^T nu = -x^T Q x";
  // dopri5 at rtol 1e-9: Lemma 1's equality to that order of V(0) = 12.
  EXPECT_LT(k.lemma1_residual, 1e-8 * k.V_initial);
  ASSERT_TRUE(k.l2_bound_holds);
  EXPECT_TRUE(*k.l2_bound_holds);
  EXPECT_LE(k.z_energy, 400.0 * k.w_energy + 2.0 * (k.V_initial - k.V_final));
}

TEST(SpatialCertify, TheVerdictFollowsGammaAcrossTheRunsGammaMin) {
  const SpatialCertificate& c = at_20();
  ASSERT_TRUE(c.loops[0].gamma_min);
  const double g = *c.loops[0].gamma_min;
  EXPECT_TRUE(c.holds()) << "gamma 20 against the run's " << g;
  // Below the run's γ_min, P(γ) fails at a sample of the run itself, whatever the search finds.
  const SpatialCertificate below = certify_spatial(panda({"analysis.gamma=" + std::to_string(0.9 * g)}));
  EXPECT_LT(below.loops[0].P_min_eig, 0);
  EXPECT_FALSE(below.holds());
  // A γ_min is the boundary: P(γ) ⪰ 0 at every sample exactly for γ >= it (to rounding of λ_min).
  EXPECT_GE(c.loops[0].P_min_eig, 0);
}

TEST(SpatialCertify, TheFilesBoxIsTheOneSearched) {
  const SpatialCertificate& c = at_20();
  const SpatialScenario sc = panda();
  ASSERT_TRUE(sc.region_lower && sc.region_upper);
  EXPECT_EQ(c.region_lower, *sc.region_lower);
  EXPECT_EQ(c.region_upper, *sc.region_upper);
}

TEST(SpatialCertify, TheDefaultBoxHoldsBothRunsWithinTheLimitsAndTheSearchStaysInIt) {
  // Without analysis.region.joints: the runs' ranges, widened.
  SpatialScenario sc = panda();
  sc.region_lower.reset();
  sc.region_upper.reset();
  const SpatialCertificate c = certify_spatial(sc);
  const RobotModel arm = RobotModel::from_urdf(sc.robot);
  for (int i = 0; i < 7; ++i) {
    const JointLimits& l = arm.limits()[static_cast<std::size_t>(i)];
    EXPECT_GE(c.region_lower[i], l.lower) << i;
    EXPECT_LE(c.region_upper[i], l.upper) << i;
    EXPECT_LE(c.region_lower[i], sc.q0[i] - kSpatialRegionMargin + 1e-12) << "q(0) of both runs, widened, joint " << i;
    for (const SpatialLoopCertificate& l : c.loops) {
      ASSERT_EQ(l.region.worst_q.size(), 7);
      EXPECT_GE(l.region.worst_q[i], c.region_lower[i]);
      EXPECT_LE(l.region.worst_q[i], c.region_upper[i]);
    }
  }
  EXPECT_EQ(c.search.starts, 6u);
}

TEST(SpatialCertify, TheSameScenarioGivesTheSameCertificate) {
  EXPECT_EQ(spatial_certificate_json(certify_spatial(panda())).dump(), spatial_certificate_json(at_20()).dump());
}

#endif

}  // namespace
}  // namespace visforce
