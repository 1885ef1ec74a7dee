// A three-dimensional scenario through the real binary (docs/three-d.md): run writes its two files and
// gates on the run's status; certify on its verdict; validate names it; the commands that do not take
// one yet refuse it with exit 2, writing nothing.
#include <gtest/gtest.h>

#include "cli_fixture.hpp"
#include "visforce/config.hpp"

namespace {

using namespace visforce::cli_test;

class CliSpatial : public CliTest {
 protected:
  void SetUp() override {
    if (!VISFORCE_HAS_URDF) GTEST_SKIP() << "a three-dimensional scenario needs the robot layer (VISFORCE_WITH_URDF)";
    CliTest::SetUp();
  }
};

TEST_F(CliSpatial, ThePandaScenarioIsShippedAndRuns) {
  ASSERT_EQ(shipped_scenarios(false, true), (std::vector<std::string>{"panda_wall", "wam_wall"}));
  const CliResult r = run({"run", scenario_path("panda_wall"), "--set", "simulation.duration=1", "--out", "pw"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json s = Json::parse(read_text(work() / "pw" / "summary.json"));
  EXPECT_EQ(s.value("status", ""), "ok");
  EXPECT_EQ(s["final"]["s"].size(), 6u);
  EXPECT_EQ(s["arm"].value("dof", 0), 7);
  const std::string csv = read_text(work() / "pw" / "trajectory.csv");
  // 1 s at 200 Hz: 201 rows and the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 202);
  expect_no_temporary_files(work() / "pw");
}

TEST_F(CliSpatial, TheWamScenarioRunsWithItsToolAndCameraOffsets) {
  const CliResult r = run({"run", scenario_path("wam_wall"), "--set", "simulation.duration=1", "--out", "wam"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json s = Json::parse(read_text(work() / "wam" / "summary.json"));
  EXPECT_EQ(s["arm"].value("dof", 0), 7);
  EXPECT_EQ(s["resolved_scenario"]["arm"]["camera_offset"]["xyz"], Json::parse("[0.06, 0.0, 0.04]"));
  // dopri5 at rtol 1e-9: Lemma 1's equality to that order of V(0).
  EXPECT_LT(std::abs(s.value("passivity_residual", 1.0)), 1e-8 * std::max(1.0, s.value("V_initial", 0.0)));
}

TEST_F(CliSpatial, ALostContactIsExitThreeWithItsEvent) {
  // Pulled off the wall by a disturbance larger than the force: the unilateral contact opens.
  const CliResult r = run({"run", scenario_path("panda_wall"), "--set", "simulation.duration=1", "--set",
                           "disturbance={force: [-60, 0, 0], interval: [0.2, 0.6]}", "--out", "pw"});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("contact_lost: penetration n^T(p_w - p_t) = "), std::string::npos) << r.err;
  const Json s = Json::parse(read_text(work() / "pw" / "summary.json"));
  EXPECT_EQ(s.value("status", ""), "assumption_violated");
}

TEST_F(CliSpatial, ValidateNamesItAndTheOtherCommandsRefuseIt) {
  const CliResult v = run({"validate", scenario_path("panda_wall")});
  EXPECT_EQ(v.status, 0) << v.err;
  EXPECT_NE(v.out.find("valid (panda_wall, three-dimensional)"), std::string::npos) << v.out;
  const CliResult bad = run({"validate", scenario_path("panda_wall"), "--set", "task.wall.stiffness=-5"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("task.wall.stiffness = -5: must be > 0"), std::string::npos) << bad.err;
  for (const char* command : {"tune"}) {
    const CliResult r = run({command, scenario_path("panda_wall"), "--out", "x"});
    EXPECT_EQ(r.status, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find("task: a three-dimensional scenario"), std::string::npos) << command << ": " << r.err;
  }
  EXPECT_TRUE(listing().empty());
}

// simulation.plant: mujoco runs the loop on MuJoCo's model of the URDF and compares it with the
// analytic plant's run in summary.json (tests/mujoco/test_spatial_plant.cpp checks the numbers);
// export-mjcf writes that model, which MuJoCo compiled before it was written.
TEST_F(CliSpatial, RunsOnMujocoAndExportsItsModel) {
  const CliResult r = run({"run", scenario_path("panda_wall"), "--set", "simulation.duration=0.2", "--set",
                           "simulation.plant=mujoco", "--out", "pm"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Json s = Json::parse(read_text(work() / "pm" / "summary.json"));
  EXPECT_EQ(s.value("plant", ""), "mujoco");
  EXPECT_EQ(s["comparison_with_analytic"].value("samples_compared", 0), 41);
  EXPECT_LT(s["comparison_with_analytic"].value("max_abs_dq", 1.0), 1e-4);
  EXPECT_EQ(s["mujoco"].value("contact", ""), "unilateral");
  const CliResult x = run({"export-mjcf", scenario_path("panda_wall"), "--out", "-"});
  ASSERT_EQ(x.status, 0) << x.err;
  EXPECT_NE(x.out.find("<geom name=\"wall\" type=\"plane\""), std::string::npos);
  EXPECT_NE(x.out.find("<site name=\"camera_frame\""), std::string::npos);
  const CliResult bad = run({"export-mjcf", scenario_path("panda_wall"), "--set", "task.wall.stiffness=-5", "--out", "-"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(bad.out.empty());
}

// With `sensing` the run is the sampled loop: trajectory.csv adds the s each tick used and the
// frame's age, summary.json the sensors' counts.
TEST_F(CliSpatial, RunsTheSampledLoopWithSensing) {
  const CliResult r = run({"run", scenario_path("panda_wall"), "--set", "simulation.duration=0.5", "--set",
                           "sensing={control_rate: 1000, camera: {rate: 30, latency: 0.033}, torque_limit: urdf}",
                           "--out", "ps"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = read_text(work() / "ps" / "trajectory.csv");
  EXPECT_NE(csv.substr(0, csv.find('\n')).find(",manipulability,sF_used,scx_used,scy_used,eRx_used,eRy_used,eRz_used,frame_age"),
            std::string::npos);
  const Json s = Json::parse(read_text(work() / "ps" / "summary.json"));
  EXPECT_EQ(s["sensing"].value("ticks", 0), 501);
  EXPECT_EQ(s["sensing"].value("frames_captured", 0), 16);
  EXPECT_EQ(s["resolved_scenario"]["sensing"]["torque_limit"][4], 12.0);
}

// margins of the sampled loop: exit 0 when rho < 1, 4 when not, margins.json with the self-motion
// (tests/analysis/test_spatial_margins.cpp checks the numbers); without sensing, exit 2.
TEST_F(CliSpatial, MarginsGateOnTheMonodromy) {
  const std::vector<std::string> small{"--set", "analysis.margins={n_rates: 2, n_latencies: 2, max_latency: 0.05, control_rates: [1000]}"};
  const auto margins = [&](const std::string& rate, const std::string& out) {
    std::vector<std::string> args{"margins", scenario_path("panda_wall"), "--set",
                                  "sensing={control_rate: " + rate + ", camera: {rate: 30, latency: 0.033}}", "--out", out};
    args.insert(args.end(), small.begin(), small.end());
    return run(args);
  };
  const CliResult ok = margins("1000", "m1");
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("self-motion: 1 eigenvalue at 1 left out"), std::string::npos) << ok.out;
  const Json j = Json::parse(read_text(work() / "m1" / "margins.json"));
  EXPECT_EQ(j["self_motion"].value("dimension", 0), 1);
  EXPECT_EQ(j["equilibrium"]["q"].size(), 7u);
  EXPECT_LT(j.value("rho", 2.0), 1.0);
  EXPECT_EQ(margins("250", "m2").status, 4);
  const CliResult none = run({"margins", scenario_path("panda_wall"), "--out", "m3"});
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("sensing: missing"), std::string::npos) << none.err;
}

TEST_F(CliSpatial, CertifyGatesOnItsVerdictAndWritesTheCertificate) {
  const std::vector<std::string> shorter{"--set", "simulation.duration=1", "--set", "analysis.region.starts=4"};
  const auto certify = [&](const std::string& gamma, const std::string& out) {
    std::vector<std::string> args{"certify", scenario_path("panda_wall"), "--set", "analysis.gamma=" + gamma, "--out", out};
    args.insert(args.end(), shorter.begin(), shorter.end());
    return run(args);
  };
  const CliResult ok = certify("20", "c20");
  EXPECT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("certificate holds"), std::string::npos) << ok.out;
  const Json c = Json::parse(read_text(work() / "c20" / "certificate.json"));
  EXPECT_EQ(c.value("holds", false), true);
  EXPECT_EQ(c["loops"]["known"]["region_worst_q"].size(), 7u);
  // γ = 1 is below the run's γ_min (3.6): the verdict fails, the certificate is still written.
  const CliResult no = certify("1", "c1");
  EXPECT_EQ(no.status, 4) << no.err;
  EXPECT_NE(no.out.find("certificate does NOT hold"), std::string::npos) << no.out;
  EXPECT_TRUE(fs::exists(work() / "c1" / "certificate.json"));
  const CliResult w = run({"certify", scenario_path("panda_wall"), "--gamma-w", "2", "--out", "cw"});
  EXPECT_EQ(w.status, 2) << w.err;
  EXPECT_NE(w.err.find("--gamma-w: a three-dimensional scenario has no estimated loop"), std::string::npos) << w.err;
  EXPECT_FALSE(fs::exists(work() / "cw"));
}

}  // namespace
