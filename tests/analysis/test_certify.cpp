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

INSTANTIATE_TEST_SUITE_P(Paper, CertifyPaper, ::testing::Values("paper_l2_gain_a", "paper_l2_gain_b"));

TEST(Certify, Inequality32HoldsForARunThatStartsAwayFromTheEquilibrium) {
  // x(0) ≠ 0 through q̇(0): ∫‖z‖² ≤ γ² ∫‖w‖² + 2V(x(0)) at the known loop's certified γ.
  const Certificate c = certify(paper("paper_l2_gain_a", {"initial.dq=[0.3, -0.2]", "analysis.gamma=1.0"}), false);
  ASSERT_TRUE(c.known.region.holds());  // γ = 1 ≥ 0.91, Gain A's known-loop γ over the region
  EXPECT_GT(c.known.V_initial, 0.0);
  const double gamma = 1.0;
  EXPECT_LE(c.known.z_energy, gamma * gamma * c.known.w_energy + 2.0 * c.known.V_initial);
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
