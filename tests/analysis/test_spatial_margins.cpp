// The margins of the three-dimensional sampled loop (analysis/spatial_margins.hpp): its equilibrium
// against the task, the monodromy against the sampled simulation's own map over one period, and the
// margins of the Panda's loop (docs/three-d.md, "Margins").
#include "visforce/analysis/spatial_margins.hpp"

#include <gtest/gtest.h>

#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF

#include <cmath>
#include <string>
#include <vector>

#include "visforce/io/spatial_scenario_file.hpp"
#include "visforce/spatial/spatial_sampled_simulation.hpp"

namespace visforce {
namespace {

SpatialScenario panda_sampled(const std::string& sensing) {
  return load_spatial_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/panda_wall.yaml", {"sensing=" + sensing});
}

// Gauss–Newton reaches s = 0 with the target at rest where the run ends; J_y's null space is the
// self-motion (one dimension on 7 joints), and the torque there holds the arm against gravity and the
// wall's F_d n alone: g(q*) − J_t,vᵀ(F_d n), evaluated apart (1e-9 N m: the same model's terms).
TEST(SpatialMargins, TheEquilibriumIsWhereTheTaskErrorVanishes) {
  const SpatialScenario sc = panda_sampled("{control_rate: 1000}");
  const SpatialEquilibrium e = spatial_equilibrium(sc);
  EXPECT_LE(e.residual, 1e-9);
  ASSERT_EQ(e.self_motion.rows(), 7);
  ASSERT_EQ(e.self_motion.cols(), 1);
  const RobotModel arm = RobotModel::from_urdf(sc.robot);
  const WallTask task(arm, sc.task);
  WallTaskData d = task.make_data();
  const Eigen::Vector3d p_o =
      target_position(sc.task, sc.plant.target, sc.simulation.duration);  // the line's end, where it rests
  task.evaluate(e.q, Eigen::VectorXd::Zero(7), p_o, d);
  EXPECT_LT(d.s.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((d.J_y * e.self_motion).cwiseAbs().maxCoeff(), 1e-12);
  RobotData r = arm.make_data();
  const Eigen::VectorXd g = arm.gravity(e.q, r);
  const Eigen::VectorXd held = g - d.J_tool.topRows<3>().transpose() * (sc.task.desired_force * sc.task.wall.normal);
  EXPECT_LT((e.tau - held).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((e.p_o - p_o).norm(), 1e-15);
}

// Φ over one period against the nonlinear sampled loop's own map: at 1 kHz with the camera at
// 1 kHz and no latency the period is one tick and Φ acts on (δq, δq̇) alone. Its columns are central
// differences (h = 1e-6) of simulate_sampled over 1 ms with RK4 at fixed steps of 10 µs, so that
// the map differentiated is smooth: truncation h² and rounding 1e-16/h leave about 1e-9 of |Φ|.
TEST(SpatialMargins, TheMonodromyIsTheSampledLoopsMapOverOnePeriod) {
  const SpatialScenario sc = panda_sampled("{control_rate: 1000, camera: {rate: 1000}}");
  const SpatialSampledLinearisation L = linearise_spatial_sampled_loop(sc);
  const Monodromy m = monodromy(L, *sc.sensing);
  ASSERT_EQ(m.Phi.rows(), 14);
  SpatialScenario rest = sc;
  rest.plant.target.kind = TargetMotionKind::static_target;
  rest.plant.target.position = sc.plant.target.position_at(sc.simulation.duration);
  const SpatialClosedLoop loop = make_spatial_loop(rest);
  SimulationOptions o;
  o.duration = 1e-3;
  o.output_rate = 1000;
  o.integrator = Integrator::rk4;
  o.step = 1e-5;
  const Eigen::VectorXd limit = Eigen::VectorXd::Constant(7, INFINITY);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(14);
  x0.head(7) = L.x_star.q;
  Eigen::MatrixXd Phi(14, 14);
  for (int i = 0; i < 14; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x0[i]));
    Eigen::VectorXd xp = x0, xm = x0;
    xp[i] += h;
    xm[i] -= h;
    const SpatialSimulationResult a = simulate_sampled(loop, loop.initial_state(xp.head(7), xp.tail(7)), o, *sc.sensing, limit);
    const SpatialSimulationResult b = simulate_sampled(loop, loop.initial_state(xm.head(7), xm.tail(7)), o, *sc.sensing, limit);
    ASSERT_EQ(a.status, RunStatus::ok);
    for (int r = 0; r < 14; ++r) {
      Phi(r, i) = (a.final_state[static_cast<std::size_t>(r)] - b.final_state[static_cast<std::size_t>(r)]) / (2 * h);
    }
  }
  EXPECT_LT((Phi - m.Phi).cwiseAbs().maxCoeff(), 1e-6 * m.Phi.cwiseAbs().maxCoeff());
  // The self-motion is an invariant direction with eigenvalue 1; the rest contracts.
  EXPECT_EQ(m.self_motion, 1);
  EXPECT_LT(m.self_motion_residual, 1e-6);
  EXPECT_LT(m.rho, 1.0);
}

// The Panda's loop at 1 kHz with a 30 Hz camera and 33 ms of latency: stable, its slowest mode the
// continuous loop's (the force and orientation's, decay rate 0.213 1/s: the sampled loop's ln ρ / T
// within 1 % of the continuous eigenvalue), and unstable at 250 Hz, where the simulation loses the
// wall (docs/three-d.md, "The sampled loop").
TEST(SpatialMargins, ThePandasLoopAt30HzIsStableAndAt250HzNot) {
  const SpatialScenario sc = panda_sampled("{control_rate: 1000, camera: {rate: 30, latency: 0.033}}");
  const SpatialSampledLinearisation L = linearise_spatial_sampled_loop(sc);
  const Monodromy m = monodromy(L, *sc.sensing);
  EXPECT_LT(m.rho, 1.0);
  const std::vector<std::complex<double>> c = spatial_continuous_eigenvalues(sc);
  ASSERT_EQ(c.size(), 13u);  // 14 less the self-motion
  EXPECT_LT(c.front().real(), 0.0);
  EXPECT_NEAR(m.decay_rate, -c.front().real(), 0.01 * std::abs(c.front().real()));
  SensingOptions slow = *sc.sensing;
  slow.control_rate = 250;
  EXPECT_GT(monodromy(L, slow).rho, 1.0);
}

TEST(SpatialMargins, RefusesAScenarioWithoutSensing) {
  const SpatialScenario sc = load_spatial_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/panda_wall.yaml", {});
  EXPECT_THROW((void)spatial_margins(sc), std::invalid_argument);
}

}  // namespace
}  // namespace visforce
#endif
