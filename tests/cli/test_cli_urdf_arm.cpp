// A URDF arm through the real binary (arm.urdf, docs/planar-chain.md): the shipped three-link
// scenario runs with its files complete; the paper's scenario on models/two_link.urdf writes the
// closed form's trajectory; tune, certify, margins, plot and report take one.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "cli_fixture.hpp"
#include "visforce/config.hpp"

namespace {

using namespace visforce::cli_test;

// trajectory.csv as a header and rows of numbers.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
};

Table read_table(const fs::path& path) {
  Table t;
  const std::string csv = read_text(path);
  const auto lines = split(csv.substr(0, csv.size() - 1), '\n');
  t.header = split(lines.at(0), ',');
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::vector<double> row;
    for (const auto& c : split(lines[k], ',')) row.push_back(std::stod(c));
    t.rows.push_back(row);
  }
  return t;
}

class CliUrdfArm : public CliTest {
 protected:
  void SetUp() override {
    if (!VISFORCE_HAS_URDF) GTEST_SKIP() << "a URDF arm needs the robot layer (VISFORCE_WITH_URDF)";
    CliTest::SetUp();
  }
};

TEST_F(CliUrdfArm, TheThreeLinkScenarioRunsAndWritesItsFiles) {
  ASSERT_EQ(shipped_scenarios(true), (std::vector<std::string>{"three_link_l2_gain", "three_link_planar"}));
  const CliResult r = run({"run", scenario_path("three_link_planar"), "--out", "three"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Table t = read_table(work() / "three" / "trajectory.csv");
  EXPECT_EQ(t.header.size(), 34u) << "t, 3 q, 3 dq, 13 of the task, 3 xi, 3 ud, 3 tau, V, uv, z, xc, yc";
  EXPECT_EQ(t.header[3], "q3");
  EXPECT_EQ(t.header[28], "tau3");
  ASSERT_EQ(t.rows.size(), 10001u);
  for (const auto& row : t.rows) ASSERT_EQ(row.size(), t.header.size());
  const Json s = Json::parse(read_text(work() / "three" / "summary.json"));
  EXPECT_EQ(s.value("status", ""), "ok");
  EXPECT_EQ(s["arm"].value("dof", 0), 3);
  EXPECT_EQ(s["final"]["q"].size(), 3u);
  // Lemma 1 along the run, as summary.json measures it: dopri5 at rtol 1e-9 keeps the residual
  // within ~1e-9 of V(0) (it measures 6e-11); a law without one of (19)'s terms is off by O(1).
  const double V0 = s["V_initial"].get<double>();
  EXPECT_LT(std::abs(s["passivity_residual"].get<double>()), 1e-9 * V0);
  // Theorem 1: V only falls, and the errors vanish (s1 in N, s2 in px).
  EXPECT_LE(s["V_max_increase"].get<double>(), 1e-12 * V0);
  EXPECT_LT(std::abs(s["final"]["s"][0].get<double>()), 1e-6);
  EXPECT_LT(std::abs(s["final"]["s"][1].get<double>()), 1e-6);
}

TEST_F(CliUrdfArm, TheThreeLinkScenarioRunsOnMujocoAndWritesItsFiles) {
  if (!VISFORCE_HAS_MUJOCO) GTEST_SKIP() << "the MuJoCo plant needs the mujoco layer (VISFORCE_WITH_MUJOCO)";
  const CliResult r = run({"run", scenario_path("three_link_planar"), "--set", "simulation.plant=mujoco", "--out", "mj"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Table t = read_table(work() / "mj" / "trajectory.csv");
  EXPECT_EQ(t.header.size(), 34u);
  ASSERT_EQ(t.rows.size(), 10001u);
  for (const auto& row : t.rows) ASSERT_EQ(row.size(), t.header.size());
  const Json s = Json::parse(read_text(work() / "mj" / "summary.json"));
  EXPECT_EQ(s.value("status", ""), "ok");
  EXPECT_EQ(s.value("plant", ""), "mujoco");
  EXPECT_EQ(s["resolved_scenario"]["simulation"].value("plant", ""), "mujoco");
  EXPECT_EQ(s["arm"].value("dof", 0), 3);
  EXPECT_EQ(s["final"]["q"].size(), 3u);
  EXPECT_EQ(s["mujoco"].value("state_reset", true), false);
  EXPECT_EQ(s["comparison_with_analytic"].value("analytic_status", ""), "ok");
  EXPECT_EQ(s["comparison_with_analytic"].value("samples_compared", 0), 10001);
  // The run ends at the equilibrium: s = 0 (s1 in N, s2 in px; 1e-10 measured).
  EXPECT_LT(std::abs(s["final"]["s"][0].get<double>()), 1e-6);
  EXPECT_LT(std::abs(s["final"]["s"][1].get<double>()), 1e-6);
}

TEST_F(CliUrdfArm, TheThreeLinkArmRunsTheSampledLoopWithinItsEffortLimits) {
  const CliResult r = run({"run", scenario_path("three_link_planar"), "--set", "sensing.camera.rate=30", "--set",
                           "sensing.camera.latency=0.033", "--set", "sensing.torque_limit=urdf", "--out", "sampled"});
  // Clipping is an assumption of (19) broken (docs/sampled-loop.md): exit status 3, the run complete.
  ASSERT_EQ(r.status, 3) << r.err;
  const Table t = read_table(work() / "sampled" / "trajectory.csv");
  ASSERT_EQ(t.header.size(), 37u) << "the continuous loop's 34, then s1_used, s2_used, frame_age";
  EXPECT_EQ(t.header[34], "s1_used");
  EXPECT_EQ(t.header[36], "frame_age");
  ASSERT_EQ(t.rows.size(), 10001u);
  const std::array<double, 3> effort{30.0, 15.0, 5.0};  // models/three_link_planar.urdf
  for (const auto& row : t.rows) {
    for (std::size_t i = 0; i < 3; ++i) ASSERT_LE(std::abs(row[26 + i]), effort[i]) << "tau" << i + 1 << " at t = " << row[0];
    // A frame is in use from its arrival, 33 ms after capture, until the next one's, a period later.
    ASSERT_LE(row[36], 0.033 + 1.0 / 30 + 1e-9);
  }
  const Json s = Json::parse(read_text(work() / "sampled" / "summary.json"));
  EXPECT_EQ(s.value("status", ""), "assumption_violated");
  EXPECT_EQ(s["sensing"].value("ticks", 0), 10001);
  EXPECT_EQ(s["sensing"].value("frames_captured", 0), 301);
  EXPECT_GT(s["sensing"].value("saturated_ticks", 0), 0);
  EXPECT_EQ(s["events"][0].value("kind", ""), "torque_saturated");
  EXPECT_EQ(s["resolved_scenario"]["sensing"]["torque_limit"], Json::parse("[30.0, 15.0, 5.0]"));
  // The clipped start still converges: s1 in N, s2 in px.
  EXPECT_LT(std::abs(s["final"]["s"][0].get<double>()), 1e-6);
  EXPECT_LT(std::abs(s["final"]["s"][1].get<double>()), 1e-4);
}

TEST_F(CliUrdfArm, ExportMjcfWritesTheArmsMujocoModel) {
  if (!VISFORCE_HAS_MUJOCO) GTEST_SKIP() << "export-mjcf needs the mujoco layer (VISFORCE_WITH_MUJOCO)";
  const CliResult r = run({"export-mjcf", scenario_path("three_link_planar"), "--out", "model"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string xml = read_text(work() / "model" / "three_link_planar.xml");
  // One motor per joint, and the scene: the wall and the target's mocap body.
  for (const char* part : {"<motor name=\"tau1\"", "<motor name=\"tau3\"", "name=\"wall\"", "mocap=\"true\""}) {
    EXPECT_NE(xml.find(part), std::string::npos) << part;
  }
}

TEST_F(CliUrdfArm, ThePapersScenarioOnTheTwoLinkUrdfWritesTheClosedFormsTrajectory) {
  // paper_stability with its arm named by the URDF of the same arm (its lengths and masses are the file's).
  std::string text = read_text(scenario_path("paper_stability"));
  const std::string arm = "arm:\n  lengths: [0.3, 0.3]\n  masses: [1.0, 1.0]\n";
  ASSERT_NE(text.find(arm), std::string::npos);
  text.replace(text.find(arm), arm.size(),
               "arm:\n  urdf: " + std::string(VISFORCE_SOURCE_DIR) + "/models/two_link.urdf\n  base: base_link\n  tip: link2\n"
               "  tool: tool\n  camera: camera_optical\n");
  std::ofstream(work() / "urdf.yaml") << text;
  ASSERT_EQ(run({"run", scenario_path("paper_stability"), "--out", "closed"}).status, 0);
  const CliResult r = run({"run", "urdf.yaml", "--out", "urdf"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Table a = read_table(work() / "closed" / "trajectory.csv"), b = read_table(work() / "urdf" / "trajectory.csv");
  ASSERT_EQ(a.rows.size(), b.rows.size());
  // The closed form's 27 columns come first, then the camera's xc, yc (the tool's x, y here).
  ASSERT_EQ(std::vector<std::string>(b.header.begin(), b.header.begin() + 27), a.header);
  for (std::size_t j = 0; j < a.header.size(); ++j) {
    double worst = 0, scale = 0;
    for (std::size_t k = 0; k < a.rows.size(); ++k) {
      worst = std::max(worst, std::abs(a.rows[k][j] - b.rows[k][j]));
      scale = std::max(scale, std::abs(a.rows[k][j]));
    }
    // The two loops' trajectories agree to rounding propagated along the run (tests/chain measures
    // 8e-12 N m); 1e-9 of each column's largest value, the issue's bound.
    EXPECT_LE(worst, 1e-9 * std::max(1.0, scale)) << a.header[j];
  }
  for (std::size_t k = 0; k < b.rows.size(); ++k) EXPECT_EQ(b.rows[k][27], b.rows[k][5]) << "xc = x at row " << k;
}

// margins on the three-link arm: the self-motion's eigenvalue at 1 left out and said so; without a
// sensing section, or with an equilibrium out of reach, exit 2 naming why.
TEST_F(CliUrdfArm, MarginsLeaveOutTheSelfMotion) {
  const std::string three = scenario_path("three_link_planar");
  const std::vector<std::string> camera{"--set", "sensing.control_rate=1000", "--set", "sensing.camera.rate=30",
                                        "--set", "sensing.camera.latency=0.033"};
  std::vector<std::string> args{"margins", three, "--out", "m"};
  args.insert(args.end(), camera.begin(), camera.end());
  const CliResult r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("self-motion: 1 eigenvalue at 1 left out"), std::string::npos) << r.out;
  const Json j = Json::parse(read_text(work() / "m" / "margins.json"));
  EXPECT_EQ(j["equilibrium"]["q"].size(), 3u);
  EXPECT_EQ(j["equilibrium"]["tau"].size(), 3u);
  EXPECT_EQ(j["self_motion"]["dimension"], 1);
  EXPECT_EQ(j["self_motion"]["basis"][0].size(), 3u);
  EXPECT_EQ(j["self_motion"]["transversal_dimension"].get<int>(), j["state_dimension"].get<int>() - 1);
  EXPECT_EQ(j["eigenvalues"].size(), j["self_motion"]["transversal_dimension"].get<std::size_t>());
  EXPECT_LT(j["rho"].get<double>(), 1.0);
  EXPECT_TRUE(fs::exists(work() / "m" / "margins_map.csv"));

  const CliResult none = run({"margins", three, "--out", "none"});
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("sensing: missing"), std::string::npos) << none.err;
  args = {"margins", three, "--out", "far", "--set", "target.position=[0.534, 2.0]"};
  args.insert(args.end(), camera.begin(), camera.end());
  const CliResult far = run(args);
  EXPECT_EQ(far.status, 2);
  EXPECT_NE(far.err.find("is not reached from arm.q0"), std::string::npos) << far.err;
  EXPECT_FALSE(fs::exists(work() / "far"));
}

TEST_F(CliUrdfArm, ReportOfAThreeLinkRunHoldsEachJointsFinalQ) {
  const std::string three = scenario_path("three_link_planar");
  ASSERT_EQ(run({"run", three, "--out", "runs/three", "--set", "simulation.duration=0.1"}).status, 0);
  // report takes a URDF arm's run: its table holds the final q of each of the three joints, each
  // printed as the report prints a joint angle (printf %.4g) of summary.json's value.
  const CliResult report = run({"report", "runs"});
  ASSERT_EQ(report.status, 0) << report.err;
  const std::string md = read_text(work() / "runs" / "report.md");
  const Json q = Json::parse(read_text(work() / "runs" / "three" / "summary.json"))["final"]["q"];
  ASSERT_EQ(q.size(), 3u);
  std::string cell = "(";
  for (std::size_t i = 0; i < q.size(); ++i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", q[i].get<double>());
    cell += (i ? ", " : "") + std::string(buf);
  }
  cell += ")";
  EXPECT_NE(md.find("| final q [rad], one per joint | `three` | — | " + cell + " | `summary.json` final.q |"),
            std::string::npos)
      << cell << "\n" << md;
  EXPECT_NE(md.find("| `three` | `three_link_planar` | the URDF arm `three_link_planar.urdf`, 3 joints |"),
            std::string::npos);
}

// A URDF arm's summary.json without a value per joint is bad input for report: exit 2 naming the
// file, the key, its value and the rule, and no report written.
TEST_F(CliUrdfArm, ReportRefusesAUrdfSummaryWithoutEachJoint) {
  ASSERT_EQ(run({"run", scenario_path("three_link_planar"), "--out", "runs/three", "--set", "simulation.duration=0.1"})
                .status,
            0);
  const fs::path summary = work() / "runs" / "three" / "summary.json";
  Json s = Json::parse(read_text(summary));
  s["final"]["xi"] = {0.0, 0.0};
  std::ofstream(summary) << s.dump();
  const CliResult report = run({"report", "runs"});
  EXPECT_EQ(report.status, 2);
  EXPECT_NE(report.err.find("three/summary.json: final.xi is [0.0,0.0]: it must be a list of arm.dof = 3 numbers"),
            std::string::npos)
      << report.err;
  EXPECT_FALSE(fs::exists(work() / "runs" / "report.md"));
}

TEST_F(CliUrdfArm, CertifyGatesOnTheKnownLoopsCertificate) {
  // The L2 scenario's holds (exit 0); the stability scenario's weights leave Q − ½εᵀε indefinite
  // (K_xi = 0.1 < ½ eps_xi² = 0.5), as on the two-link arm: no γ, exit 4, the file written all the same.
  // The worst-case search over a small family (the default's 120 probes a loop take minutes on a
  // chain): probes of 2 s at 0.5 and 5 Hz on each channel.
  const CliResult ok = run({"certify", scenario_path("three_link_l2_gain"), "--out", "l2", "--set",
                            "analysis.worst_case={frequency_range: [0.5, 5], frequencies: 2, min_duration: 2, cycles: 1}"});
  ASSERT_EQ(ok.status, 0) << ok.err;
  EXPECT_NE(ok.out.find("certificate holds"), std::string::npos) << ok.out;
  const Json c = Json::parse(read_text(work() / "l2" / "certificate.json"));
  const Json& known = c["loops"]["known"];
  EXPECT_EQ(known.value("holds_region", false), true);
  EXPECT_EQ(known["gamma_worst_q_region"].size(), 3u);
  EXPECT_EQ(c["region"].value("samples", 0), 4096);
  EXPECT_LE(known["empirical_l2_gain"].get<double>(), c["gamma"].get<double>());
  EXPECT_TRUE(known["inequality_32"].value("holds", false));
  // The search's lower bound, below the certified γ (Theorem 2), with its probes.
  EXPECT_EQ(known["worst_case_probes"].size(), 6u);
  EXPECT_GT(known["worst_case_lower_bound"].get<double>(), 0.0);
  EXPECT_LE(known["worst_case_lower_bound"].get<double>(), known["gamma_min_region"].get<double>());
  EXPECT_EQ(c["not_covered"].dump().find("worst-case"), std::string::npos) << c["not_covered"].dump();
  const CliResult no = run({"certify", scenario_path("three_link_planar"), "--out", "planar", "--no-worst-case"});
  EXPECT_EQ(no.status, 4) << no.err;
  EXPECT_TRUE(fs::exists(work() / "planar" / "certificate.json"));
  const Json p = Json::parse(read_text(work() / "planar" / "certificate.json"));
  EXPECT_TRUE(p["loops"]["known"]["worst_case_lower_bound"].is_null());
  EXPECT_NE(p["not_covered"].dump().find("the worst-case search"), std::string::npos);
}

TEST_F(CliUrdfArm, TuneWritesEachJointsGainsAndTheTunedScenarioCertifies) {
  // 256 configurations of the region: the search's 700 evaluations each scan them.
  const std::string l2 = scenario_path("three_link_l2_gain");
  const CliResult r = run({"tune", l2, "--out", "t", "--set", "analysis.region.samples=256"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("K_xi = ["), std::string::npos) << r.out;
  const Json j = Json::parse(read_text(work() / "t" / "tune.json"));
  EXPECT_EQ(j["region"]["joints"].size(), 3u);
  EXPECT_EQ(j["region"].value("samples", 0), 256);
  ASSERT_EQ(j["after"]["K_xi"].size(), 3u);
  ASSERT_EQ(j["after"]["K_p"].size(), 3u);
  const double before = j["before"]["gamma_region"].get<double>(), after = j["after"]["gamma_region"].get<double>();
  EXPECT_LT(after, before);
  // certify of the written scenario finds the unknown loop's γ_min over the same sample equal to tune's.
  const fs::path tuned = work() / "t" / "three_link_l2_gain_tuned.yaml";
  ASSERT_TRUE(fs::exists(tuned));
  const CliResult c = run({"certify", tuned.string(), "--out", "c", "--no-worst-case", "--set", "simulation.duration=1"});
  ASSERT_EQ(c.status, 0) << c.err << c.out;
  const Json cert = Json::parse(read_text(work() / "c" / "certificate.json"));
  EXPECT_EQ(cert["loops"]["unknown"]["gamma_min_region"].get<double>(), after);
  EXPECT_EQ(cert["region"].value("samples", 0), 256);
  // With sensing, the report's section on tuning lists each joint's gains of tune.json.
  ASSERT_EQ(run({"tune", l2, "--out", "R/tune/t3", "--set", "analysis.region.samples=64", "--set",
                 "sensing.camera.rate=30", "--set", "sensing.camera.latency=0.033"})
                .status,
            0);
  ASSERT_EQ(run({"run", l2, "--out", "R/three", "--set", "simulation.duration=0.1"}).status, 0);
  ASSERT_EQ(run({"report", "R"}).status, 0);
  const Json t3 = Json::parse(read_text(work() / "R" / "tune" / "t3" / "tune.json"));
  ASSERT_EQ(t3["after"]["K_p"].size(), 3u);
  const std::string md = read_text(work() / "R" / "report.md");
  EXPECT_NE(md.find("| K_ξ | (5, 5, 5) |"), std::string::npos) << md.substr(0, 3000);
  EXPECT_NE(md.find("| K_p | (80, 40, 20) |"), std::string::npos);
  // Bad input names the bound, its value and the rule; nothing is written.
  const CliResult bad = run({"tune", l2, "--out", "bad", "--bounds", "K_p=[0,1]"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("K_p"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("0 < lo <= hi"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(work() / "bad"));
}

TEST_F(CliUrdfArm, PlotDrawsEveryLinkAndEveryJoint) {
  ASSERT_EQ(run({"run", scenario_path("three_link_planar"), "--out", "three", "--set", "simulation.duration=0.1"}).status, 0);
  const CliResult r = run({"plot", "three", "--out", "fig"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"arm.gif", "arm_strobe.png", "fig4_xi.png", "torques.png", "fig5_s.png", "passivity.png"}) {
    EXPECT_TRUE(fs::exists(work() / "fig" / f)) << f;
  }
  // Each strobe pose is the base, the two inner joints and the tool: 4 points, each link its length.
  const auto blocks = read_text(work() / "fig" / "gnuplot" / "arm_strobe__poses.dat");
  const auto lines = split(blocks, '\n');
  std::vector<std::array<double, 2>> pose;
  for (std::size_t k = 1; k < lines.size() && pose.size() < 4; ++k) {
    if (lines[k].empty()) break;
    const auto cells = split(lines[k], ' ');
    pose.push_back({std::stod(cells[0]), std::stod(cells[1])});
  }
  ASSERT_EQ(pose.size(), 4u) << blocks.substr(0, 400);
  const double lengths[] = {0.3, 0.25, 0.15};  // models/three_link_planar.urdf
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::hypot(pose[i + 1][0] - pose[i][0], pose[i + 1][1] - pose[i][1]), lengths[i], 1e-12) << i;
  }
  // A panel per joint: ξ_3 and τ_3.
  EXPECT_NE(read_text(work() / "fig" / "gnuplot" / "torques.gp").find("τ_3"), std::string::npos);
  EXPECT_NE(read_text(work() / "fig" / "gnuplot" / "fig4_xi.gp").find("ξ_3"), std::string::npos);
}

}  // namespace
