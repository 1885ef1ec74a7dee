// The margins of the sampled loop on a URDF arm (analysis/chain_margins.hpp): on models/two_link.urdf
// they are the closed form's; on the three-link arm the self-motion is an eigenvalue of Φ at 1, the
// others are those of the quotient, and they predict the simulated nonlinear run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "visforce/analysis/chain_margins.hpp"
#include "visforce/config.hpp"
#include "visforce/io/scenario_file.hpp"

#if VISFORCE_HAS_URDF
#include "visforce/chain/chain_scenario.hpp"
#include "margin_runs.hpp"
#include "urdf_scenarios.hpp"

namespace {

using namespace visforce;
using visforce::test::gain_a_on_two_link_urdf;
using visforce::test::max_abs;

// camera_30hz's sensing section.
const std::string kCamera30Hz = "sensing:\n  control_rate: 1000\n  camera:\n    rate: 30\n    latency: 0.033\n";

// three_link_planar behind camera_30hz's camera, `latency` late.
Scenario three_link(double latency) {
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/three_link_planar.yaml",
                            {"sensing.control_rate=1000", "sensing.camera.rate=30",
                             "sensing.camera.latency=" + std::to_string(latency)});
}

TEST(ChainMargins, OnTheTwoLinkUrdfTheyAreTheClosedForms) {
  for (const std::string velocity : {"known", "estimated"}) {
    const Scenario closed = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/camera_30hz.yaml",
                                               {"controller.target_velocity=" + velocity});
    Scenario urdf = gain_a_on_two_link_urdf(kCamera30Hz);
    urdf.controller.target_velocity = closed.controller.target_velocity;
    ASSERT_TRUE(urdf.urdf_arm);
    const MarginsReport a = margins(closed);
    const ChainMarginsReport b = chain_margins(urdf);
    // The equilibrium: the closed form's inverse kinematics against Gauss–Newton, both to rounding.
    EXPECT_LT((a.linearisation.x_star.q - b.linearisation.x_star.q).cwiseAbs().maxCoeff(), 1e-12) << velocity;
    EXPECT_LT((a.linearisation.x_star.tau - b.linearisation.x_star.tau).cwiseAbs().maxCoeff(), 1e-9) << velocity;
    EXPECT_EQ(b.linearisation.x_star.self_motion.cols(), 0);
    // Central differences of two models that agree to 1e-12 (tests/chain): their errors, about 1e-10
    // relative (at_rest.hpp's step), dominate, so Φ agrees to 1e-8 of its scale and ρ with it.
    const Monodromy& ma = a.at_operating_point;
    const Monodromy& mb = b.at_operating_point;
    ASSERT_EQ(ma.Phi.rows(), mb.Phi.rows()) << velocity;
    EXPECT_LT(max_abs(ma.Phi - mb.Phi), 1e-8 * std::max(1.0, max_abs(ma.Phi))) << velocity;
    EXPECT_NEAR(ma.rho, mb.rho, 1e-8) << velocity;
    EXPECT_EQ(mb.self_motion, 0);
    ASSERT_EQ(a.continuous.size(), b.continuous.size());
    for (std::size_t i = 0; i < a.continuous.size(); ++i) {
      EXPECT_LT(std::abs(a.continuous[i] - b.continuous[i]), 1e-6 * std::abs(a.continuous[i])) << velocity << " " << i;
    }
    // The margins sit on the crossings of ticks and frames, ρ there being far from 1 but at the
    // margin itself: the same crossing.
    EXPECT_EQ(a.camera.value, b.camera.value) << velocity;
    EXPECT_EQ(a.force_sensor.value, b.force_sensor.value) << velocity;
    EXPECT_EQ(a.control_rate.value, b.control_rate.value) << velocity;
    ASSERT_EQ(a.map.rho.size(), b.map.rho.size());
    for (std::size_t i = 0; i < a.map.rho.size(); ++i) {
      EXPECT_NEAR(a.map.rho[i], b.map.rho[i], 1e-8 * std::max(1.0, a.map.rho[i])) << i;
    }
    EXPECT_EQ(b.linearisation.observer.has_value(), velocity == "estimated");
  }
}

// The equilibrium manifold's tangent: J_y (the task's Jacobian) annihilates it, Φ leaves it fixed,
// and Φ's eigenvalues are those of the quotient with one more at 1.
TEST(ChainMargins, TheSelfMotionIsAnEigenvalueAtOneAndTheRestAreTheQuotients) {
  const Scenario sc = three_link(0.033);
  const ChainSampledLinearisation lin = linearise_chain_sampled_loop(sc);
  const ChainEquilibrium& e = lin.x_star;
  ASSERT_EQ(e.q.size(), 3);
  ASSERT_EQ(e.self_motion.cols(), 1);
  EXPECT_LE(e.residual, 1e-12);
  EXPECT_NEAR(e.p_tool[0], 0.54 - 18.0 / 200.0, 1e-12);
  // The tool is the camera on this arm: c_y = 0 puts it at the target's y.
  EXPECT_NEAR(e.p_cam[1], 0.328, 1e-12);
  // The tangent, by the chain's own Jacobian: null J_y to rounding.
  const ChainClosedLoop loop = make_chain_loop(sc);
  PlanarChainData d = loop.plant_arm().make_data();
  loop.plant_arm().kinematics(e.q, d);
  EXPECT_LT((d.J_y * e.self_motion).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_NEAR(e.self_motion.col(0).norm(), 1.0, 1e-14);

  const Monodromy m = monodromy(lin, *sc.sensing);
  EXPECT_EQ(m.self_motion, 1);
  // Φ V = V up to the central differences' error (1e-10 relative of entries up to about 1e2).
  EXPECT_LT(m.self_motion_residual, 1e-7);
  const Eigen::EigenSolver<Eigen::MatrixXd> full(m.Phi, false);
  std::vector<std::complex<double>> all(full.eigenvalues().begin(), full.eigenvalues().end());
  ASSERT_EQ(all.size(), m.eigenvalues.size() + 1);
  // Match each quotient eigenvalue to its nearest in Φ's; the one left over is the self-motion's.
  for (const std::complex<double>& z : m.eigenvalues) {
    const auto nearest = std::min_element(all.begin(), all.end(), [&](auto a, auto b) { return std::abs(a - z) < std::abs(b - z); });
    EXPECT_LT(std::abs(*nearest - z), 1e-6) << z;
    all.erase(nearest);
  }
  ASSERT_EQ(all.size(), 1u);
  EXPECT_LT(std::abs(all.front() - 1.0), 1e-6) << all.front();
  EXPECT_LT(m.rho, 1.0);

  // The continuous loop: its Jacobian's zero on the tangent is left out, the rest in the left half-plane.
  const std::vector<std::complex<double>> lambda = chain_continuous_eigenvalues(sc);
  EXPECT_EQ(lambda.size(), 5u);
  EXPECT_LT(lambda.front().real(), 0.0);
}

// |λ| of the dominant complex pair from the task error at the periods' starts t = kP, k in [k1, k2]:
// in the linear regime, once the faster modes have died out, each of the tool's x error and the
// camera's y error (both zero all along the manifold) follows e_{k+1} = a_1 e_k + a_2 e_{k−1} with
// a_2 = −|λ|²; a_1, a_2 fitted to both by least squares.
double measured_rho(const ChainSimulationResult& r, const ChainEquilibrium& e, double period, int k1, int k2) {
  const auto error_at = [&](int k, int axis) {
    const double t = k * period;
    const auto it = std::min_element(r.samples.begin(), r.samples.end(),
                                     [&](const ChainSample& a, const ChainSample& b) { return std::abs(a.t - t) < std::abs(b.t - t); });
    return axis == 0 ? it->p_tool[0] - e.p_tool[0] : it->p_cam[1] - e.p_cam[1];
  };
  const int rows = 2 * (k2 - k1);
  Eigen::MatrixXd A(rows, 2);
  Eigen::VectorXd b(rows);
  for (int k = k1; k < k2; ++k) {
    for (int axis = 0; axis < 2; ++axis) {
      const int i = 2 * (k - k1) + axis;
      A(i, 0) = error_at(k, axis);
      A(i, 1) = error_at(k - 1, axis);
      b(i) = error_at(k + 1, axis);
    }
  }
  const Eigen::Vector2d a = A.colPivHouseholderQr().solve(b);
  return std::sqrt(-a[1]);
}

// The nonlinear sampled loop of the three-link arm started 1e-8 rad off q*, across the manifold,
// with a latency just inside the last stable interval and just inside the first unstable one: the
// simulated modulus of the dominant pair is the quotient's ρ to 1e-5, on ρ's side of 1. The start is
// that close because the transient moves the posture along the manifold by about 50 times the
// perturbation (u_d = K_p J_yᵀ K_Fc s has a part in null J_y that nothing pulls back), and ρ changes
// along it by about 0.9 per rad there (docs/margins.md): 1e-8 rad keeps that under 1e-6, and the
// rounding of errors of 5e-9 m (1e-16 m / 5e-9 m relative) is smaller still.
TEST(ChainMargins, PredictTheSimulatedGrowthAtTheDelayMargin) {
  const Scenario base = three_link(0.033);
  const ChainSampledLinearisation lin = linearise_chain_sampled_loop(base);
  const Margin margin = camera_delay_margin(lin, *base.sensing, 0.5);
  ASSERT_TRUE(margin.value) << margin.reason;
  const ChainEquilibrium& e = lin.x_star;
  // Joint 1 moved, less its part along the self-motion.
  Eigen::VectorXd dq = Eigen::VectorXd::Unit(3, 0);
  dq -= e.self_motion * (e.self_motion.transpose() * dq);
  dq *= 1e-8 / dq.norm();
  for (const double latency : {*margin.value - 1e-4, *margin.value + 1e-4}) {
    SensingOptions s = *base.sensing;
    s.camera.latency = latency;
    const Monodromy m = monodromy(lin, s);
    Scenario sc = base;
    sc.sensing->camera.latency = latency;
    sc.urdf_arm->q0 = e.q + dq;
    sc.simulation.duration = 12.0;
    const ChainClosedLoop loop = make_chain_loop(sc);
    const ChainSimulationResult r = simulate(sc, loop);
    ASSERT_EQ(r.status, RunStatus::ok) << latency;
    // From 4 s on the next mode (|λ| = 0.73 per period) is below 1e-13 of its start.
    const double rho = measured_rho(r, e, m.period.period, 40, 119);
    EXPECT_EQ(latency < *margin.value, m.rho < 1.0);
    EXPECT_EQ(rho < 1.0, m.rho < 1.0) << "latency " << latency;
    EXPECT_NEAR(rho, m.rho, 1e-5) << "latency " << latency;
  }
}

TEST(ChainMargins, AnEquilibriumOutOfReachIsRefused) {
  Scenario sc = three_link(0.033);
  sc.plant.target.position = Vec2(0.534, 2.0);  // the camera's y would be 2 m: the links reach 0.7 m
  try {
    (void)chain_margins(sc);
    FAIL() << "no equilibrium, yet margins";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is not reached from arm.q0"), std::string::npos) << e.what();
  }
  Scenario no_sensing = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/three_link_planar.yaml");
  EXPECT_THROW((void)chain_margins(no_sensing), std::invalid_argument);
}

}  // namespace

#endif
