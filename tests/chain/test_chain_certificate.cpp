// Theorem 2 on a planar chain (chain_dissipation.hpp, chain_certify.hpp): on models/two_link.urdf the
// closed form's Q, B, P and γ_min; on the three-link arm V̇ = −xᵀQx + xᵀBw along the loop, by finite
// differences; and the L2 scenario's certificate, the estimated loop's with it, against its measured gain.
#include "visforce/chain/chain_certify.hpp"

#include <cmath>
#include <fstream>
#include <string>
#include <random>

#include <gtest/gtest.h>

#include "chain_fixtures.hpp"
#include "robot/robot_fixtures.hpp"
#include "analysis/urdf_scenarios.hpp"
#include "visforce/analysis/certify.hpp"
#include "visforce/analysis/dissipation.hpp"
#include "visforce/chain/chain_loop.hpp"
#include "visforce/chain/chain_scenario.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce {
namespace {

Scenario shipped(const std::string& name) {
  return load_scenario_file(std::string(VISFORCE_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
}

ChainDissipationModel chain_model(const DissipationModel& m) {
  return {Eigen::VectorXd(m.K_xi), Eigen::VectorXd(m.K_p), m.K_Fc, Eigen::VectorXd(m.eps_xi), m.eps_s,
          m.k_ex, m.camera_scale, m.loop};
}

TEST(ChainDissipation, TwoLinkUrdfIsTheClosedFormsInequality) {
  const Scenario sc = shipped("paper_l2_gain_a");
  const TwoLinkArm arm(sc.plant.arm);
  const PlanarChain chain(test::two_link_urdf());
  PlanarChainData d = chain.make_data();
  std::mt19937_64 rng(264);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (const TargetVelocity loop : {TargetVelocity::known, TargetVelocity::unknown}) {
    const DissipationModel m = DissipationModel::from(sc.controller, sc.weights, loop);
    const ChainDissipationModel c = chain_model(m);
    for (int k = 0; k < 1000; ++k) {
      const Vec2 q(angle(rng), angle(rng));
      ArmData a;
      arm.compute(q, Vec2::Zero(), a);
      chain.controller_terms(q, Vec2::Zero(), d);
      // Both form the same products of O(1)-O(1e3) entries (K_xy holds λ/z = 2000): rounding of
      // ~1e-16 of the largest, 1e-12 of it leaves a factor of ~1e4.
      const double scale = 1.0 + dissipation_B(m, a.J_p, a.M).cwiseAbs().maxCoeff();
      EXPECT_LT((chain_dissipation_Q(c, d.J_y) - dissipation_Q(m, a.J_p)).cwiseAbs().maxCoeff(), 1e-12 * scale);
      EXPECT_LT((chain_dissipation_B(c, d.J_y, d.J_tool, d.M) - dissipation_B(m, a.J_p, a.M)).cwiseAbs().maxCoeff(),
                1e-12 * scale);
      const auto g2 = gamma_min(m, a.J_p, a.M);
      const auto gn = chain_gamma_min(c, d.J_y, d.J_tool, d.M);
      ASSERT_EQ(g2.has_value(), gn.has_value()) << "q = " << q.transpose();
      // Two eigen-solvers (fixed 4 × 4 and dynamic) on the same matrix: relative 1e-9 of γ, far
      // below any difference of the matrices' terms, which the lines above bound at 1e-12.
      if (g2) {
        EXPECT_NEAR(*gn, *g2, 1e-9 * *g2) << "q = " << q.transpose();
      }
    }
  }
}

// The three-link arm with its camera 5 cm back along link 3 and 2 cm to its side of the tool, so that
// J_y (the tool's x, the camera's y) is neither J_tool nor J_cam.
PlanarChain offset_camera_arm() {
  std::ifstream in(test::model_path("three_link_planar.urdf"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string at_tool = "<child link=\"camera_optical\"/>\n    <origin xyz=\"0 0 0\"";
  EXPECT_NE(text.find(at_tool), std::string::npos);
  text.replace(text.find(at_tool), at_tool.size(), "<child link=\"camera_optical\"/>\n    <origin xyz=\"-0.05 0.02 0\"");
  const auto file = test::write_urdf("three_link_offset_camera", text);
  return PlanarChain(RobotModel::from_urdf({file, "base_link", "link3", "tool", "camera_optical",
                                            Eigen::Vector3d(0, -test::kGravity, 0)}));
}

// V̇ along the known loop's right-hand side against −xᵀQx + xᵀBw with x = [ξ; s], w = [d; ṗ_wo]:
// the dissipation equality of (27)-(29) for n joints, with J_y in Q and J_tool in B. The target moves
// along Y_w, where B's K_Fc block is the physics' K_o block (chain_dissipation.hpp), and d is constant.
TEST(ChainDissipation, ThreeLinkStorageRateIsTheInequalitysEquality) {
  const Scenario sc = shipped("three_link_l2_gain");
  const PlanarChain arm = offset_camera_arm();
  ChainPlantParameters pp{sc.plant.camera, sc.plant.wall, sc.plant.target, sc.plant.disturbance};
  pp.disturbance.force = Vec2(1.5, -0.7);
  pp.disturbance.interval = {0.0, 10.0};
  pp.disturbance.frequency = 0.0;
  const ChainClosedLoop reference = make_chain_loop(sc, arm, TargetVelocity::known);
  const ChainClosedLoop loop(arm, pp, reference.controller(), ChainOutputWeights{sc.urdf_arm->eps_xi, sc.weights.eps_s});
  ChainLoopWorkspace w = loop.make_workspace();
  const UrdfArm& u = *sc.urdf_arm;
  const ChainDissipationModel m{u.K_xi, u.K_p, sc.controller.K_Fc, u.eps_xi, sc.weights.eps_s, sc.controller.k_ex,
                                Camera(sc.controller.camera).scale(), TargetVelocity::known};
  std::mt19937_64 rng(265);
  for (int k = 0; k < 50; ++k) {
    const double t = 0.1 + 0.03 * k;  // inside the target's interval [0, 2] s: ṗ_wo = (0, 0.05) m/s
    const ChainState x = test::random_state_near(loop, u.q0, rng);
    ChainState dx(x.size());
    loop.rhs(x, dx, t, w);
    const double Vdot =
        test::storage_rate(x, dx, t, 6, [&](double at, const ChainState& y, ChainSample& s) { loop.evaluate(at, y, w, s); });
    ChainSample s;
    loop.evaluate(t, x, w, s);
    PlanarChainData d = arm.make_data();
    arm.controller_terms(s.q, s.dq, d);
    ASSERT_GT((d.J_y - d.J_tool).cwiseAbs().maxCoeff(), 0.01) << "J_y must differ from J_tool here";
    Eigen::VectorXd xs(5), ws(4);
    xs << s.xi, s.s;
    ws << s.d, s.dp_wo;
    const double model = -xs.dot(chain_dissipation_Q(m, d.J_y) * xs) + xs.dot(chain_dissipation_B(m, d.J_y, d.J_tool, d.M) * ws);
    // V ~ 1-100 and its rate by central differences with h = 1e-6 (finite_difference.hpp): ~1e-8
    // of V's scale; 1e-6 relative leaves a margin, and a wrong Jacobian in B is off by O(1).
    EXPECT_NEAR(Vdot, model, 1e-6 * (1.0 + std::abs(model))) << "state " << k;
  }
}

TEST(ChainCertify, TheL2ScenariosCertificateHoldsAndBoundsItsRun) {
  const Scenario sc = shipped("three_link_l2_gain");
  const ChainCertificate c = certify_chain(sc);
  ASSERT_TRUE(chain_certificate_holds(c));
  const ChainLoopCertificate& k = c.known;
  ASSERT_TRUE(k.region.gamma_min() && k.trajectory.gamma_min() && k.empirical_l2_gain);
  std::printf("[ measured ] three_link_l2_gain: gamma_min run %.4g, sample %.4g; measured gain %.4g; "
              "P_min_eig at gamma %.3g: run %.3g, sample %.3g\n",
              *k.trajectory.gamma_min(), *k.region.gamma_min(), *k.empirical_l2_gain, *sc.gamma,
              *k.trajectory.P_min_eig, *k.region.P_min_eig);
  // Theorem 2 with x(0) = 0: ∫‖z‖² ≤ γ² ∫‖w‖², so the measured gain is below every certified γ.
  EXPECT_LE(*k.empirical_l2_gain, *k.trajectory.gamma_min());
  EXPECT_LE(*k.empirical_l2_gain, *sc.gamma);
  EXPECT_LT(k.V_initial, 1e-20);
  EXPECT_EQ(k.region.used, 4096u);
  // Deterministic: the same sample, the same figures.
  ChainCertifyOptions no_estimated;
  no_estimated.estimated = false;
  const ChainCertificate again = certify_chain(sc, no_estimated);
  EXPECT_EQ(*again.known.region.gamma_min(), *k.region.gamma_min());
  EXPECT_EQ(again.known.region.gamma_worst_q, k.region.gamma_worst_q);
  EXPECT_FALSE(again.estimated);

  // The estimated loop's two-channel certificate at γ_w = 1.01 × the known loop's γ over the sample:
  // γ_e over the sample and along its run, and the bound ∫‖z‖² ≤ 2(V(0) − V(T)) + γ_w² ∫‖w‖² +
  // γ_e² ∫e_v,y² holds on the run it certifies.
  ASSERT_TRUE(c.estimated);
  const ChainEstimatedCertificate& e = *c.estimated;
  ASSERT_TRUE(e.gamma_w && e.region.gamma_e() && e.trajectory.gamma_e());
  EXPECT_EQ(*e.gamma_w, 1.01 * *k.region.gamma_min());
  EXPECT_FALSE(e.gamma_w_given);
  EXPECT_EQ(e.run_status, RunStatus::ok);
  EXPECT_EQ(e.region.used, 4096u);
  EXPECT_GT(e.e_energy, 0.0) << "the observer's error must enter the bound";
  const double ge = *e.region.gamma_e();
  const double rhs = 2.0 * (e.V_initial - e.V_final) + (*e.gamma_w) * (*e.gamma_w) * e.w_energy + ge * ge * e.e_energy;
  std::printf("[ measured ] three_link_l2_gain estimated: gamma_w %.4g, gamma_e sample %.4g, run %.4g; "
              "int |z|^2 %.4g <= %.4g\n", *e.gamma_w, ge, *e.trajectory.gamma_e(), e.z_energy, rhs);
  EXPECT_LE(*e.trajectory.gamma_e(), ge) << "the run stays where the sample's gamma_e holds";
  EXPECT_LE(e.z_energy, rhs);
}

// On models/two_link.urdf at one γ_w the estimated loop's run and its γ_e along it are the closed
// form's (analysis/certify.hpp): the two runs integrate the same ODE, whose right-hand sides differ
// by rounding, so their energies agree to 1e-6 relative (the rounding carried along an adaptive run
// whose steps may part), and γ_e over the run's samples likewise.
TEST(ChainCertify, TwoLinkUrdfEstimatedLoopIsTheClosedForms) {
  const Scenario closed = shipped("paper_l2_gain_a");
  const Scenario urdf = test::gain_a_on_two_link_urdf();
  CertifyOptions co;
  co.worst_case = false;
  co.gamma_w = 8.0;
  const Certificate a = certify(closed, co);
  ChainCertifyOptions cc;
  cc.gamma_w = 8.0;
  const ChainCertificate b = certify_chain(urdf, cc);
  ASSERT_TRUE(a.estimated && b.estimated);
  const EstimatedLoopCertificate& x = *a.estimated;
  const ChainEstimatedCertificate& y = *b.estimated;
  EXPECT_TRUE(y.gamma_w_given);
  EXPECT_NEAR(y.z_energy, x.z_energy, 1e-6 * x.z_energy);
  EXPECT_NEAR(y.w_energy, x.w_energy, 1e-6 * x.w_energy);
  EXPECT_NEAR(y.e_energy, x.e_energy, 1e-6 * x.e_energy);
  EXPECT_NEAR(y.V_final, x.V_final, 1e-6 * (1.0 + x.V_final));
  ASSERT_TRUE(x.trajectory.gamma_e() && y.trajectory.gamma_e());
  EXPECT_NEAR(*y.trajectory.gamma_e(), *x.trajectory.gamma_e(), 1e-6 * *x.trajectory.gamma_e());
  EXPECT_EQ(y.trajectory.used, x.trajectory.used);
}

TEST(ChainCertify, BoxSamplesAreSeededAndInsideTheBox) {
  const Eigen::Vector3d lo(-1, 0, 2), hi(1, 0.5, 2);
  const auto a = box_samples(lo, hi, 1000, 7), b = box_samples(lo, hi, 1000, 7), c = box_samples(lo, hi, 1000, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  for (const Eigen::VectorXd& q : a) {
    EXPECT_TRUE((q.array() >= lo.array()).all() && (q.array() <= hi.array()).all()) << q.transpose();
  }
}

}  // namespace
}  // namespace visforce
