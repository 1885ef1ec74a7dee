// The MuJoCo plant of a URDF arm (mujoco/mujoco_chain_plant.hpp): on models/two_link.urdf it is the
// two-link MuJoCo plant; on the three-link scenario it agrees with the analytic chain as the two-link
// plant agrees with the analytic arm; what the model holds and what it refuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <unistd.h>

#include <mujoco/mujoco.h>

#include "visforce/config.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/run/run_scenario.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/mujoco/mujoco_chain_plant.hpp"
#endif

#if VISFORCE_HAS_URDF
namespace {

using namespace visforce;
namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const std::string kSource = VISFORCE_SOURCE_DIR;

// paper_stability on models/two_link.urdf: the same arm (the URDF's numbers are ArmParameters'
// defaults, and the scenario's gravity is their 0), as a URDF arm.
std::string stability_on_urdf(const std::string& urdf) {
  return replaced(read_text(kSource + "/scenarios/paper_stability.yaml"), "arm:\n  lengths: [0.3, 0.3]\n  masses: [1.0, 1.0]\n",
                  "arm:\n  urdf: " + urdf +
                      "\n  base: base_link\n  tip: link2\n  tool: tool\n  camera: camera_optical\n  gravity: 0\n");
}

TEST(UrdfMujocoModel, IsTheTwoLinkPlantsModelOnTheTwoLinkUrdf) {
  const Scenario two = load_scenario_file(kSource + "/scenarios/paper_stability.yaml", {"simulation.plant=mujoco"});
  const Scenario urdf = load_scenario_text(stability_on_urdf(kSource + "/models/two_link.urdf"), {"simulation.plant=mujoco"});
  const MujocoModel a(two);
  const MujocoChainModel b(urdf);
  EXPECT_TRUE(b.warnings().empty());
  ASSERT_EQ(b.dof(), 2);
  // The tip is on link2 (the body the tool is fixed to) at (l2, 0, 0): the same Â, hence the same S.
  EXPECT_EQ(mj_id2name(b.model(), mjOBJ_BODY, b.tip_body()), std::string("link2"));
  EXPECT_EQ(b.inverse_weight(), a.inverse_weight());
  EXPECT_EQ(b.solref_stiffness(), a.solref_stiffness());
  const mjModel* m = b.model();
  EXPECT_EQ(m->site_pos[3 * b.end_effector_site()], 0.3);
  for (int j = 0; j < m->njnt; ++j) {
    EXPECT_EQ(m->jnt_limited[j], 0) << "joint limits are not part of the chain's model";
    EXPECT_EQ(m->dof_damping[j], 0);
    EXPECT_EQ(m->dof_armature[j], 0);
    EXPECT_EQ(m->dof_frictionloss[j], 0);
  }
  // Only the tip and the wall collide.
  for (int g = 0; g < m->ngeom; ++g) {
    if (g == b.tip_geom() || g == b.wall_geom()) continue;
    EXPECT_EQ(m->geom_contype[g] | m->geom_conaffinity[g], 0) << mj_id2name(m, mjOBJ_GEOM, g);
  }
  EXPECT_EQ(m->opt.timestep, urdf.mujoco.timestep);
  EXPECT_EQ(m->opt.gravity[1], 0.0);
}

TEST(UrdfMujocoModel, TakesGravityFromTheDescriptionAndTheToolFromTheUrdf) {
  const Scenario sc = load_scenario_file(kSource + "/scenarios/three_link_planar.yaml", {"simulation.plant=mujoco"});
  const MujocoChainModel P(sc);
  const mjModel* m = P.model();
  EXPECT_EQ(m->opt.gravity[0], 0.0);
  EXPECT_EQ(m->opt.gravity[1], -9.81);
  EXPECT_EQ(m->opt.gravity[2], 0.0);
  EXPECT_EQ(mj_id2name(m, mjOBJ_BODY, P.tip_body()), std::string("link3"));
  EXPECT_EQ(m->site_pos[3 * P.end_effector_site()], 0.15);
  // link2's inertia, 0.8 · 0.25² / 12, to the last digit (MuJoCo's own saved MJCF keeps 6).
  const int link2 = mj_name2id(m, mjOBJ_BODY, "link2");
  EXPECT_EQ(m->body_inertia[3 * link2 + 2], 0.004166666666666667);
  ASSERT_EQ(m->nu, 3);
}

TEST(UrdfMujocoModel, ItsExportLoadsOnItsOwnAsTheSameArm) {
  const Scenario sc = load_scenario_file(kSource + "/scenarios/three_link_planar.yaml");
  const std::string xml = export_mjcf(sc);
  // A file of its own, with nothing of the URDF beside it: what MuJoCo's own tools would load.
  const fs::path file = fs::path(testing::TempDir()) / "three_link_export.xml";
  std::ofstream(file) << xml;
  char error[1000] = "";
  const std::unique_ptr<mjModel, void (*)(mjModel*)> loaded(mj_loadXML(file.c_str(), nullptr, error, sizeof error),
                                                            mj_deleteModel);
  ASSERT_TRUE(loaded) << error;
  const MujocoChainModel plant(sc);
  const mjModel* a = plant.model();
  const mjModel* b = loaded.get();
  ASSERT_EQ(b->nq, 3);
  ASSERT_EQ(b->nu, 3);
  // The same compiled numbers: the export is the plant's own model text.
  for (int i = 0; i < a->nbody; ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a->body_inertia[3 * i + k], b->body_inertia[3 * i + k]) << i;
    EXPECT_EQ(a->body_mass[i], b->body_mass[i]) << i;
  }
  EXPECT_EQ(a->geom_solref[2 * plant.tip_geom()], b->geom_solref[2 * plant.tip_geom()]);
  EXPECT_EQ(b->opt.gravity[1], -9.81);
}

TEST(UrdfMujocoModel, RefusesDampingAndFrictionInTheUrdf) {
  const fs::path dir = fs::temp_directory_path() / ("visforce_urdf_plant_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string urdf = read_text(kSource + "/models/three_link_planar.urdf");
  const std::string yaml = read_text(kSource + "/scenarios/three_link_planar.yaml");
  for (const auto& [dynamics, word] : {std::pair{"<dynamics damping=\"0.3\"/>", "damping"},
                                       std::pair{"<dynamics friction=\"0.2\"/>", "friction"}}) {
    SCOPED_TRACE(word);
    std::ofstream(dir / "arm.urdf") << replaced(urdf, "<limit lower=\"-2.6180\" upper=\"2.6180\" velocity=\"3.0\" effort=\"15.0\"/>",
                                                std::string("<limit lower=\"-2.6180\" upper=\"2.6180\" velocity=\"3.0\" effort=\"15.0\"/>") +
                                                    dynamics);
    const Scenario sc = load_scenario_text(replaced(yaml, "../models/three_link_planar.urdf", (dir / "arm.urdf").string()),
                                           {"simulation.plant=mujoco"});
    try {
      MujocoChainModel P(sc);
      ADD_FAILURE() << "accepted " << dynamics;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("joint 'q2' has " + std::string(word)), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

// The same model, the same schedule, the same law: the URDF plant's run of paper_stability is the
// two-link MuJoCo plant's. What differs is how the controller computes the law (ChainController on
// KDL against PassivityController's closed form) and how the two loops form V and uᵀν, all at
// rounding level, ~1e-15 per step; the closed loop is stable, so those do not grow beyond ~1e-12
// over the 1e5 steps (measured: docs/mujoco-plant.md). The bounds are 1e-9: a thousand times the
// rounding and far below any modelling difference (the contact's softness alone moves q by 0.07 rad).
TEST(UrdfMujocoPlant, TwoLinkUrdfRunsTheTwoLinkPlantsSampledRun) {
  // paper_stability sampled as camera_30hz samples Gain A: 1 kHz ticks, a 30 Hz camera 33 ms late,
  // and torque limits that clip its violent start, on both MuJoCo plants.
  const std::vector<std::string> sampled = {"simulation.plant=mujoco", "simulation.duration=3",
                                            "sensing={camera: {rate: 30, latency: 0.033}}"};
  std::vector<std::string> limited = sampled;
  limited.push_back("sensing.torque_limit=[60, 30]");
  const Scenario two = load_scenario_file(kSource + "/scenarios/paper_stability.yaml", limited);
  const Scenario urdf = load_scenario_text(stability_on_urdf(kSource + "/models/two_link.urdf"), limited);
  ASSERT_EQ(urdf.urdf_arm->torque_limit, Eigen::Vector2d(60, 30));
  const SimulationResult a = simulate_mujoco(two);
  const RunResult b = run_scenario(urdf);
  ASSERT_TRUE(b.chain && a.sensing && b.chain->sensing);
  const ChainSimulationResult& r = *b.chain;
  ASSERT_EQ(a.samples.size(), r.samples.size());
  EXPECT_EQ(a.steps, r.steps);
  EXPECT_EQ(a.sensing->ticks, r.sensing->ticks);
  EXPECT_EQ(a.sensing->saturated_ticks, r.sensing->saturated_ticks);
  EXPECT_GT(r.sensing->saturated_ticks, 0u);
  ASSERT_EQ(r.events.size(), a.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) EXPECT_EQ(a.events[i].kind, r.events[i].kind);
  double dq = 0, dtau = 0, ds = 0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const LoopSample& x = a.samples[k];
    const ChainSample& y = r.samples[k];
    dq = std::max(dq, (x.q - Vec2(y.q[0], y.q[1])).cwiseAbs().maxCoeff());
    dtau = std::max(dtau, (x.tau - Vec2(y.tau[0], y.tau[1])).cwiseAbs().maxCoeff());
    ds = std::max(ds, (x.s_used - y.s_used).cwiseAbs().maxCoeff());
  }
  std::printf("two-link URDF vs two-link MuJoCo, sampled: |dq| %.3g |dtau| %.3g |d s_used| %.3g\n", dq, dtau, ds);
  // The same MuJoCo steps and ticks on the same model (the MJCF of the same arm, to the last digit):
  // the runs differ by the laws' rounding (1e-13 relative), carried along.
  EXPECT_LT(dq, 1e-9);
  EXPECT_LT(dtau, 1e-9 * 60);
  EXPECT_LT(ds, 1e-9 * 300);
  // The summary compares the MuJoCo run with the analytic chain's sampled run.
  EXPECT_EQ(b.summary["comparison_with_analytic"].value("analytic_status", ""), "assumption_violated");
  EXPECT_EQ(b.summary["sensing"].value("frame_capture", ""), "first MuJoCo step at or after t_j");
}

// The estimated loop on both MuJoCo plants, continuous (frames at observer.rate, image: frame) and
// sampled (behind camera_30hz's camera, image: predicted, the start clipped as above): the same
// steps and observer updates, and the runs and the estimates the same to the laws' rounding carried
// along (bounds as above).
TEST(UrdfMujocoPlant, TwoLinkUrdfRunsTheTwoLinkPlantsEstimatedLoops) {
  const std::vector<std::string> continuous = {"simulation.plant=mujoco", "simulation.duration=2",
                                               "controller.target_velocity=estimated"};
  std::vector<std::string> sampled = continuous;
  sampled.insert(sampled.end(), {"controller.image=predicted", "sensing={camera: {rate: 30, latency: 0.033}}",
                                 "sensing.torque_limit=[60, 30]"});
  for (const std::vector<std::string>& sets : {continuous, sampled}) {
    const bool is_sampled = sets.size() > continuous.size();
    SCOPED_TRACE(is_sampled ? "sampled" : "continuous");
    const Scenario two = load_scenario_file(kSource + "/scenarios/paper_stability.yaml", sets);
    const Scenario urdf = load_scenario_text(stability_on_urdf(kSource + "/models/two_link.urdf"), sets);
    const SimulationResult a = simulate_mujoco(two);
    const RunResult b = run_scenario(urdf);
    ASSERT_TRUE(b.chain && a.observer && b.chain->observer);
    const ChainSimulationResult& r = *b.chain;
    ASSERT_EQ(a.samples.size(), r.samples.size());
    EXPECT_EQ(a.steps, r.steps);
    EXPECT_EQ(a.observer->updates, r.observer->updates);
    EXPECT_GT(r.observer->updates, 10u);
    EXPECT_EQ(r.sensing.has_value(), is_sampled);
    double dq = 0, dtau = 0, dp = 0, dv = 0;
    for (std::size_t k = 0; k < a.samples.size(); ++k) {
      const LoopSample& x = a.samples[k];
      const ChainSample& y = r.samples[k];
      dq = std::max(dq, (x.q - Vec2(y.q[0], y.q[1])).cwiseAbs().maxCoeff());
      dtau = std::max(dtau, (x.tau - Vec2(y.tau[0], y.tau[1])).cwiseAbs().maxCoeff());
      dp = std::max(dp, (x.p_wo_hat - y.p_wo_hat).cwiseAbs().maxCoeff());
      dv = std::max(dv, (x.dp_wo_hat - y.dp_wo_hat).cwiseAbs().maxCoeff());
    }
    std::printf("two-link URDF vs two-link MuJoCo, estimated %s: |dq| %.3g |dtau| %.3g |dp_hat| %.3g |dv_hat| %.3g\n",
                is_sampled ? "sampled" : "continuous", dq, dtau, dp, dv);
    EXPECT_LT(dq, 1e-9);
    EXPECT_LT(dtau, 1e-9 * 60);
    EXPECT_LT(dp, 1e-9);
    EXPECT_LT(dv, 1e-9);
    EXPECT_NEAR(a.observer->max_position_error, r.observer->max_position_error, 1e-9);
    EXPECT_NEAR(a.observer->velocity_error_energy, r.observer->velocity_error_energy, 1e-9 * std::max(1.0, a.observer->velocity_error_energy));
    EXPECT_TRUE(b.summary.contains("observer"));
    // The comparison with the analytic chain's estimated run has the two-link summary's fields.
    const auto& cmp = b.summary["comparison_with_analytic"];
    EXPECT_TRUE(cmp.contains("max_dp_wo_hat") && cmp.contains("max_ddp_wo_hat") && cmp.contains("analytic_observer"))
        << cmp.dump();
  }
}

// The three-link arm's estimated loop on MuJoCo behind a 30 Hz camera 33 ms late, the target moving
// along Y_w at 0.05 m/s for 2 s: every frame that arrived updates the observer, whose velocity is the
// target's while it moves from 1 s on (the cv model is the line's; MuJoCo's own arm moves the camera,
// which the measurement undoes through the encoders). To 2e-4 m/s, not the analytic plant's 1e-6: a
// frame is taken at the first 1 ms step at or after its t_j, so the target it sees is up to
// 0.05 m/s x 1 ms = 5e-5 m from where it was at t_j, a pattern over the frames that the filter turns
// into a velocity error of a fraction of 5e-5 m / (1/30 s) = 1.5e-3 m/s (measured: 9.4e-5).
TEST(UrdfMujocoPlant, ThreeLinkEstimatedLoopFollowsAMovingTarget) {
  const Scenario sc = load_scenario_file(
      kSource + "/scenarios/three_link_planar.yaml",
      {"simulation.plant=mujoco", "simulation.duration=3", "controller.target_velocity=estimated",
       "target={motion: line, position: [0.534, 0.328], velocity: [0, 0.05], interval: [0, 2]}",
       "sensing={control_rate: 1000, camera: {rate: 30, latency: 0.033}}"});
  const RunResult b = run_scenario(sc);
  ASSERT_TRUE(b.chain && b.chain->observer);
  const ChainSimulationResult& r = *b.chain;
  EXPECT_NE(r.status, RunStatus::failed);
  EXPECT_EQ(r.observer->updates, 90u);  // frames 0..89 arrive by 3 s: j / 30 + 0.033 <= 3
  double worst = 0;
  for (const ChainSample& s : r.samples) {
    if (s.t >= 1.0 && s.t <= 2.0) worst = std::max(worst, std::abs(s.dp_wo_hat[1] - 0.05));
  }
  std::printf("three-link MuJoCo, estimated: |v_hat - v| %.3g m/s over [1, 2] s\n", worst);
  EXPECT_LT(worst, 2e-4);
  EXPECT_NEAR(r.samples.back().p_wo_hat[1], r.samples.back().p_wo[1], 1e-5);
  EXPECT_TRUE(b.summary.contains("observer"));
}

TEST(UrdfMujocoPlant, TwoLinkUrdfRunsTheTwoLinkPlantsRun) {
  const Scenario two = load_scenario_file(kSource + "/scenarios/paper_stability.yaml", {"simulation.plant=mujoco"});
  const Scenario urdf = load_scenario_text(stability_on_urdf(kSource + "/models/two_link.urdf"), {"simulation.plant=mujoco"});
  const SimulationResult a = simulate_mujoco(two);
  const RunResult b = run_scenario(urdf);
  ASSERT_TRUE(b.chain);
  const ChainSimulationResult& r = *b.chain;
  ASSERT_EQ(r.status, RunStatus::ok);
  ASSERT_EQ(a.samples.size(), r.samples.size());
  EXPECT_EQ(a.steps, r.steps);
  EXPECT_EQ(r.events.size(), a.events.size());
  double dq = 0, ddq = 0, dF = 0, ds1 = 0, ds2 = 0, dtau = 0, dV = 0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const LoopSample& x = a.samples[k];
    const ChainSample& y = r.samples[k];
    dq = std::max(dq, (x.q - Vec2(y.q[0], y.q[1])).cwiseAbs().maxCoeff());
    ddq = std::max(ddq, (x.dq - Vec2(y.dq[0], y.dq[1])).cwiseAbs().maxCoeff());
    dF = std::max(dF, (x.F - y.F).cwiseAbs().maxCoeff());
    ds1 = std::max(ds1, std::abs(x.s[0] - y.s[0]));
    ds2 = std::max(ds2, std::abs(x.s[1] - y.s[1]));
    dtau = std::max(dtau, (x.tau - Vec2(y.tau[0], y.tau[1])).cwiseAbs().maxCoeff());
    dV = std::max(dV, std::abs(x.V - y.V));
  }
  RecordProperty("max_abs_dq", std::to_string(dq));
  std::printf("two-link URDF vs two-link MuJoCo: |dq| %.3g |ddq| %.3g |dF| %.3g |ds| (%.3g, %.3g) |dtau| %.3g |dV| %.3g\n",
              dq, ddq, dF, ds1, ds2, dtau, dV);
  EXPECT_LT(dq, 1e-9);
  EXPECT_LT(ddq, 1e-9);
  EXPECT_LT(dF, 1e-9);
  EXPECT_LT(ds1, 1e-9);
  EXPECT_LT(ds2, 1e-9);
  EXPECT_LT(std::abs(a.final_state[kSupplyIntegral] - r.final_state[4]), 1e-9);
  EXPECT_LT(std::abs(a.final_state[kZEnergy] - r.final_state[5]), 1e-9 * a.final_state[kZEnergy]);
}

// The three-link scenario on both plants. MuJoCo's contact is a soft constraint (its force is the
// spring k_ex · pen only at rest) and the controller is held over each 1e-4 s step, the two causes
// docs/mujoco-plant.md measures for the two-link plant (max |Δq| 0.069 rad, |Δs| (1.6 N, 33 px) on
// paper_stability). This scenario's transient is as violent (|q̇| up to 83 rad/s), and this version
// measures max |Δq| = 0.050 rad, |Δs| = (0.77 N, 22 px), ‖Δp_tool‖ = 0.011 m; the bounds are about
// twice that. Both converge: s → 0 (to 1e-10 measured, bound 1e-6) and F_x → F_d = 18 N. The final
// q differ (0.013 rad measured): the arm is redundant and ξ → 0 stops its self-motion wherever the
// transient left it, so the final q is bounded like any other sample, not at the equilibrium's
// precision.
TEST(UrdfMujocoPlant, ThreeLinkAgreesWithTheAnalyticChainAndConverges) {
  const Scenario sc = load_scenario_file(kSource + "/scenarios/three_link_planar.yaml", {"simulation.plant=mujoco"});
  const RunResult run = run_scenario(sc);
  ASSERT_TRUE(run.chain);
  ASSERT_TRUE(run.analytic_chain);
  const ChainSimulationResult& r = *run.chain;
  EXPECT_EQ(r.status, RunStatus::ok);
  EXPECT_TRUE(r.events.empty());
  ASSERT_EQ(r.samples.size(), 10001u);
  const PlantDifference d = compare_runs(r, *run.analytic_chain);
  std::printf("three-link MuJoCo vs analytic: |dq| %.3g |ds| (%.3g, %.3g) |dp_tool| %.3g final |dq| %.3g\n", d.max_abs_dq,
              d.max_abs_ds[0], d.max_abs_ds[1], d.max_abs_dp_wc, d.final_abs_dq);
  EXPECT_LT(d.max_abs_dq, 0.1);
  EXPECT_LT(d.max_abs_ds[0], 1.6);
  EXPECT_LT(d.max_abs_ds[1], 45.0);
  EXPECT_LT(d.max_abs_dp_wc, 0.025);
  EXPECT_LT(d.final_abs_dq, 0.03);
  const ChainSample& f = r.samples.back();
  EXPECT_LT(f.s.cwiseAbs().maxCoeff(), 1e-6);
  // F_x = F_d to the precision of s1 = F_x − F_d + ... at rest: the steady contact force is k_ex · pen.
  EXPECT_NEAR(f.F[0], sc.controller.desired_force, 1e-6);
  EXPECT_LT(f.xi.cwiseAbs().maxCoeff(), 1e-6);
  // summary.json: the comparison and MuJoCo's final values.
  const auto& s = run.summary;
  EXPECT_EQ(s.at("plant"), "mujoco");
  EXPECT_EQ(s.at("comparison_with_analytic").at("samples_compared"), 10001);
  EXPECT_EQ(s.at("comparison_with_analytic").at("max_abs_dq").get<double>(), d.max_abs_dq);
  EXPECT_EQ(s.at("final").at("q").size(), 3u);
  EXPECT_EQ(s.at("final").at("q").at(2).get<double>(), f.q[2]);
  EXPECT_EQ(s.at("mujoco").at("state_reset"), false);
}

}  // namespace
#endif
