// `visforce certify` and `visforce tune` on the paper's L2-gain experiments: what is certified, what
// is measured, and that the measurements never exceed the certificates.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "visforce/analysis/certify.hpp"
#include "visforce/analysis/tune.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce {
namespace {

namespace fs = std::filesystem;

Scenario paper(const std::string& name, const std::vector<std::string>& sets = {}) {
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/" + name + ".yaml", sets);
}

// One certificate per paper scenario, with the default worst-case family, shared by the tests.
const Certificate& certificate(const std::string& name) {
  static std::map<std::string, Certificate> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, certify(paper(name))).first;
  return it->second;
}

class CertifyPaper : public ::testing::TestWithParam<std::string> {};

TEST_P(CertifyPaper, TheRunStaysInsideTheCertifiedRegion) {
  const Scenario sc = paper(GetParam());
  const SimulationResult r = simulate(make_closed_loop(sc), initial_state(sc), sc.simulation);
  for (const LoopSample& s : r.samples) {
    ASSERT_TRUE(s.q[0] >= sc.region.q1[0] && s.q[0] <= sc.region.q1[1] && s.q[1] >= sc.region.q2[0] &&
                s.q[1] <= sc.region.q2[1])
        << "t = " << s.t << ": the region's certificate would not cover the run";
  }
}

TEST_P(CertifyPaper, MeasuredGainsStayBelowEachLoopsCertifiedGamma) {
  const Certificate& c = certificate(GetParam());
  for (const LoopCertificate* l : {&c.known, &c.unknown}) {
    const char* loop = l->loop == TargetVelocity::known ? "known" : "unknown";
    ASSERT_TRUE(l->region.gamma_min().has_value()) << loop;
    ASSERT_TRUE(l->trajectory.gamma_min().has_value()) << loop;
    ASSERT_TRUE(l->empirical_l2_gain.has_value()) << loop;
    const double certified = *l->region.gamma_min();
    // Theorem 2 holds pointwise along the run, so the run's own γ_min bounds its measured gain.
    EXPECT_LE(*l->empirical_l2_gain, *l->trajectory.gamma_min()) << loop;
    EXPECT_LE(*l->trajectory.gamma_min(), certified) << loop;
    // A lower bound on the true L2 gain above an upper bound is a bug in one of them.
    EXPECT_LE(l->worst_case.lower_bound, certified)
        << loop << ": the worst-case search found a gain above the certified gamma: a bug";
    EXPECT_GT(l->worst_case.lower_bound, 0.0) << loop;
    EXPECT_EQ(l->worst_case.probes.size(), 3u * 40u) << loop;  // the default family: 40 frequencies
  }
}

TEST_P(CertifyPaper, TheKnownLoopsCertificateDoesNotBoundTheImplementableLoop) {
  // The gap of docs/implementable-loop.md, recorded so that it cannot go unnoticed: the implementable
  // controller's measured gain exceeds what the paper's analysis certifies for the loop it studies.
  const Certificate& c = certificate(GetParam());
  ASSERT_TRUE(c.known.region.gamma_min().has_value());
  ASSERT_TRUE(c.unknown.empirical_l2_gain.has_value());
  EXPECT_GT(*c.unknown.empirical_l2_gain, *c.known.region.gamma_min());
  EXPECT_GT(c.unknown.worst_case.lower_bound, *c.known.region.gamma_min());
  std::printf("%s: known certified %.4g, unknown measured %.4g (worst case %.4g), unknown certified %.4g\n",
              GetParam().c_str(), *c.known.region.gamma_min(), *c.unknown.empirical_l2_gain,
              c.unknown.worst_case.lower_bound, *c.unknown.region.gamma_min());
}

TEST_P(CertifyPaper, JsonHasEveryField) {
  const nlohmann::ordered_json j = certificate_json(certificate(GetParam()));
  EXPECT_EQ(j["scenario"], GetParam());
  EXPECT_TRUE(j["gamma"].is_number());
  for (const char* loop : {"known", "unknown"}) {
    for (const char* key : {"gamma_min_trajectory", "gamma_min_region", "worst_q_region", "P_min_eig_trajectory",
                            "P_min_eig_region", "holds_trajectory", "holds_region", "empirical_l2_gain",
                            "worst_case_lower_bound", "worst_case_frequency", "min_abs_det_J_trajectory",
                            "min_abs_det_J_region", "region_points_used", "region_points_excluded"}) {
      EXPECT_TRUE(j["loops"][loop].contains(key)) << loop << "." << key;
      EXPECT_FALSE(j["loops"][loop][key].is_null()) << loop << "." << key;
    }
  }
}

TEST_P(CertifyPaper, TheEstimatedLoopsBoundHoldsOnItsRun) {
  // ∫‖z‖² ≤ 2(V(0) − V(T)) + γ_w² ∫‖w‖² + γ_e² ∫e_v,y² along the continuous estimated run, at γ_w =
  // 1.01 × the known loop's γ over the region and the region's γ_e; the run must stay in the region.
  const Certificate& c = certificate(GetParam());
  ASSERT_TRUE(c.estimated.has_value());
  const EstimatedLoopCertificate& e = *c.estimated;
  ASSERT_TRUE(e.gamma_w.has_value());
  EXPECT_FALSE(e.gamma_w_given);
  EXPECT_EQ(*e.gamma_w, 1.01 * *c.known.region.gamma_min());
  ASSERT_TRUE(e.region.gamma_e().has_value());
  ASSERT_TRUE(e.trajectory.gamma_e().has_value());
  EXPECT_LE(*e.trajectory.gamma_e(), *e.region.gamma_e());
  EXPECT_EQ(e.run_status, RunStatus::ok);
  EXPECT_GT(e.e_energy, 0.0);
  EXPECT_LE(e.e_energy, e.velocity_error_energy);
  const double ge = *e.region.gamma_e(), gw = *e.gamma_w;
  const double rhs = 2 * (e.V_initial - e.V_final) + gw * gw * e.w_energy + ge * ge * e.e_energy;
  EXPECT_LE(e.z_energy, rhs);
  // The estimate buys something: the run's ∫‖z‖² lies below the unknown loop's.
  EXPECT_LT(e.z_energy, c.unknown.z_energy);
  std::printf("%s: estimated loop gamma_w %.4g, gamma_e %.4g (run %.4g); int|z|^2 %.4g <= %.4g "
              "(2(V0-VT) %.3g, w %.3g, e %.3g; int e_vy^2 %.4g); unknown int|z|^2 %.4g\n",
              GetParam().c_str(), gw, ge, *e.trajectory.gamma_e(), e.z_energy, rhs, 2 * (e.V_initial - e.V_final),
              gw * gw * e.w_energy, ge * ge * e.e_energy, e.e_energy, c.unknown.z_energy);
  const nlohmann::ordered_json j = certificate_json(c);
  for (const char* key : {"gamma_w", "gamma_e_region", "gamma_e_trajectory", "worst_q_region", "e_energy",
                          "velocity_error_energy", "z_energy", "w_energy", "V_initial", "V_final", "bound"}) {
    EXPECT_TRUE(j["estimated"].contains(key)) << key;
    EXPECT_FALSE(j["estimated"][key].is_null()) << key;
  }
  EXPECT_TRUE(j["estimated"]["bound"]["holds"].get<bool>());
  EXPECT_TRUE(j["estimated"]["not_covered"].empty());
}

INSTANTIATE_TEST_SUITE_P(Paper, CertifyPaper, ::testing::Values("paper_l2_gain_a", "paper_l2_gain_b"));

TEST(Certify, Inequality32HoldsForARunThatStartsAwayFromTheEquilibrium) {
  // x(0) ≠ 0 through q̇(0): ∫‖z‖² ≤ γ² ∫‖w‖² + 2V(x(0)) at the known loop's certified γ.
  const Certificate c = certify(paper("paper_l2_gain_a", {"initial.dq=[0.3, -0.2]", "analysis.gamma=1.0"}), false);
  ASSERT_TRUE(c.known.region.holds());  // γ = 1 ≥ 0.91, Gain A's known-loop γ over the region
  EXPECT_GT(c.known.V_initial, 0.0);
  const double gamma = 1.0;
  EXPECT_LE(c.known.z_energy, gamma * gamma * c.known.w_energy + 2.0 * c.known.V_initial);
}

Scenario sine_target(Scenario sc) {
  sc.plant.target = TargetMotion{};
  sc.plant.target.kind = TargetMotionKind::sine;
  sc.plant.target.position = Vec2(0.3, 0.3);
  sc.plant.target.amplitude = Vec2(0.0, 0.02);
  sc.plant.target.frequency = 0.5;
  sc.controller.target = sc.plant.target;
  return sc;
}

TEST(Certify, TheEstimatedLoopsBoundHoldsForASineTargetAwayFromTheEquilibrium) {
  // The estimation error never dies out, a force pushes, and x(0) ≠ 0: every term of the bound counts.
  for (const char* name : {"paper_l2_gain_a", "paper_l2_gain_b"}) {
    const Scenario sc = sine_target(paper(name, {"initial.dq=[0.2, -0.1]", "disturbance.force=[0.4, -0.3]",
                                                 "disturbance.interval=[0.5, 1.5]"}));
    const Certificate c = certify(sc, false);
    ASSERT_TRUE(c.estimated.has_value());
  const EstimatedLoopCertificate& e = *c.estimated;
    ASSERT_TRUE(e.gamma_w && e.region.gamma_e()) << name;
    EXPECT_EQ(e.trajectory.excluded, 0u) << name;
    // P(γ_w, γ_e) ⪰ 0 along the run at the region's γ_e (P grows with γ_e): the bound applies.
    ASSERT_TRUE(e.trajectory.gamma_e().has_value());
    EXPECT_LE(*e.trajectory.gamma_e(), *e.region.gamma_e()) << name;
    EXPECT_GT(e.V_initial, 0.0) << name;
    const double ge = *e.region.gamma_e(), gw = *e.gamma_w;
    EXPECT_LE(e.z_energy, 2 * (e.V_initial - e.V_final) + gw * gw * e.w_energy + ge * ge * e.e_energy) << name;
    // The same at the run's own γ_e, which Theorem 2's argument also allows.
    const double gt = *e.trajectory.gamma_e();
    EXPECT_LE(e.z_energy, 2 * (e.V_initial - e.V_final) + gw * gw * e.w_energy + gt * gt * e.e_energy) << name;
  }
}

TEST(Certify, AGammaWBelowTheKnownLoopsLeavesNoGammaEAndSaysWhere) {
  const Scenario sc = paper("paper_l2_gain_a");
  CertifyOptions o;
  o.worst_case = false;
  o.gamma_w = 0.5;  // below Gain A's known-loop γ over the region, 0.91
  const Certificate c = certify(sc, o);
  ASSERT_TRUE(c.estimated.has_value());
  EXPECT_TRUE(c.estimated->gamma_w_given);
  EXPECT_GT(c.estimated->region.not_certifiable, 0u);
  const nlohmann::ordered_json j = certificate_json(c);
  EXPECT_TRUE(j["estimated"]["gamma_e_region"].is_null());
  EXPECT_TRUE(j["estimated"]["bound"].is_null());
  EXPECT_FALSE(j["estimated"]["worst_q_region"].is_null());
  EXPECT_EQ(j["estimated"]["gamma_w_source"], "given");
  EXPECT_EQ(j.dump().find("inf"), std::string::npos);
  o.gamma_w = -1.0;
  EXPECT_THROW(certify(sc, o), std::invalid_argument);
}

TEST(Certify, AScenarioWithThePredictedImageIsCertifiedWithTheFrameAndSaysSo) {
  const Certificate c = certify(paper("paper_l2_gain_a", {"controller.target_velocity=estimated",
                                                          "controller.image=predicted"}), false);
  ASSERT_TRUE(c.estimated.has_value());
  ASSERT_EQ(c.estimated->not_covered.size(), 1u);
  EXPECT_NE(c.estimated->not_covered[0].find("controller.image = predicted"), std::string::npos);
  // known and unknown are certified as ever: the image source needs the observer, which they lack.
  EXPECT_TRUE(c.known.region.gamma_min().has_value());
}

TEST(Certify, PaperStabilityWithDefaultWeightsIsNotCertifiableAndSaysSo) {
  // K_ξ = 0.1 < ½ ε_ξ² = 0.5 with the default ε = 1: no γ anywhere; reported as null, never inf.
  const nlohmann::ordered_json j = certificate_json(certify(paper("paper_stability"), false));
  EXPECT_TRUE(j["loops"]["known"]["gamma_min_region"].is_null());
  EXPECT_GT(j["loops"]["known"]["region_points_not_certifiable"].get<int>(), 0);
  EXPECT_FALSE(j["loops"]["known"]["worst_q_region"].is_null());
  EXPECT_EQ(j.dump().find("inf"), std::string::npos);
}

TEST(Tune, LowersTheImplementableLoopsGammaAndCertifyConfirmsIt) {
  const Scenario sc = paper("paper_l2_gain_a");
  TuneOptions o;
  o.loop = TargetVelocity::unknown;
  const TuneResult r = tune(sc, o);
  ASSERT_TRUE(r.gamma_before && r.gamma_after);
  EXPECT_LT(*r.gamma_after, 0.5 * *r.gamma_before);  // measured: 336 -> 5.7
  for (int i = 0; i < 2; ++i) {
    EXPECT_GE(r.K_xi[i], o.K_xi_bounds[0]);
    EXPECT_LE(r.K_xi[i], o.K_xi_bounds[1]);
    EXPECT_GE(r.K_p[i], o.K_p_bounds[0]);
    EXPECT_LE(r.K_p[i], o.K_p_bounds[1]);
  }
  // The written scenario reads back, and certify finds P(γ) ⪰ 0 over the region at its γ.
  const Scenario tuned = load_scenario_text(scenario_to_yaml(r.tuned));
  ASSERT_TRUE(tuned.gamma.has_value());
  const Certificate c = certify(tuned, false);
  EXPECT_TRUE(c.unknown.region.holds());
  EXPECT_LE(*c.unknown.region.gamma_min(), *tuned.gamma);
  EXPECT_LT(*c.unknown.empirical_l2_gain, *c.unknown.region.gamma_min());
}

TEST(Tune, RejectsBoundsWithLoAboveHi) {
  TuneOptions o;
  o.K_p_bounds = {10.0, 1.0};
  EXPECT_THROW(tune(paper("paper_l2_gain_a"), o), std::invalid_argument);
}

// The command line: bad input gives exit 2 and a message naming the key.
struct CliResult {
  int status;
  std::string err;
};

CliResult cli(const std::string& args) {
  const fs::path err = fs::temp_directory_path() / ("visforce_certify_err_" + std::to_string(::getpid()));
  const std::string cmd = std::string(VISFORCE_CLI) + " " + args + " > /dev/null 2> " + err.string();
  const int raw = std::system(cmd.c_str());
  std::ifstream in(err);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(err);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text};
}

TEST(CertifyCli, BadInputExitsTwoNamingTheKey) {
  const std::string file = VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml";
  const fs::path out = fs::temp_directory_path() / ("visforce_certify_out_" + std::to_string(::getpid()));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"certify " + file + " --set 'analysis.region.q1=[1.0, 0.5]'", "analysis.region.q1"},
      {"certify " + file + " --set 'analysis.region.n=[0, 10]'", "analysis.region.n[0]"},
      {"certify " + file + " --set analysis.gamma=-1", "analysis.gamma"},
      {"certify " + file + " --set analysis.worst_case.frequencies=0", "analysis.worst_case.frequencies"},
      {"tune " + file + " --bounds 'K_p=[10,1]'", "K_p"},
      {"tune " + file + " --loop maybe", "--loop"},
      {"tune " + file + " --loop estimated", "--loop"},
      {"certify " + file + " --gamma-w -1", "--gamma-w"},
      {"certify " + file + " --gamma-w 0", "--gamma-w"},
  };
  for (const auto& [args, key] : cases) {
    const CliResult r = cli(args + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(key), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << args << ": wrote output on bad input";
  }
}

}  // namespace
}  // namespace visforce
