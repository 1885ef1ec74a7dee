// `visforce tune` on the sampled loop: the delay margin objective, the bound ρ <= analysis.rho_max
// on both objectives, and tradeoff.csv. Evaluation counts are small: these check what the search guarantees
// (constraints, never worse than the start), not how far it gets.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "visforce/analysis/certificate.hpp"
#include "visforce/analysis/margins.hpp"
#include "visforce/analysis/tune.hpp"
#include "visforce/io/scenario_file.hpp"
#include "tune_options.hpp"

namespace visforce {
namespace {

namespace fs = std::filesystem;

Scenario scenario(const std::string& name, const std::vector<std::string>& sets = {}) {
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/" + name + ".yaml", sets);
}

TuneOptions small(TuneObjective objective, TargetVelocity loop) { return test::small_tune(objective, loop, 80, 40); }

// The region's certified γ of a scenario's gains, computed here from the certificate alone.
std::optional<double> region_gamma(const Scenario& sc) {
  return scan_region(DissipationModel::from(sc.controller, sc.weights, sc.controller.target_velocity),
                     TwoLinkArm(sc.controller.arm), sc.region, std::nullopt)
      .gamma_min();
}

double exact_margin(const Scenario& sc) {
  const Margin m = camera_delay_margin(linearise_sampled_loop(sc), *sc.sensing, 0.5);
  return m.value.value_or(m.reason.rfind("unstable", 0) == 0 ? 0.0 : 0.5);
}

// camera_30hz's known loop (Gain A, 1 kHz, 30 Hz, 33 ms), tuned for its delay margin; shared.
const TuneResult& delay_tuned() {
  static const TuneResult r = tune(scenario("camera_30hz"), small(TuneObjective::delay_margin, TargetVelocity::known));
  return r;
}

TEST(TuneDelayMargin, TheExactMarginIsNoShorterThanTheStartAndTheGammaBoundHolds) {
  const Scenario start = scenario("camera_30hz");
  const TuneResult& r = delay_tuned();
  ASSERT_TRUE(r.feasible);
  // Margins are crossing points of the schedule, computed exactly: compared without tolerance.
  EXPECT_GE(exact_margin(r.tuned), exact_margin(start));
  // The constraint, recomputed from the tuned scenario as written (not from the search's record);
  // the written γ is the certified one rounded up, so both are bounded by analysis.gamma.
  const auto gamma = region_gamma(r.tuned);
  ASSERT_TRUE(gamma.has_value());
  EXPECT_LE(*gamma, *start.gamma);
  ASSERT_TRUE(r.tuned.gamma.has_value());
  EXPECT_LE(*r.tuned.gamma, *start.gamma);
  // Within the margin where the scenario runs, by the margins layer's own monodromy.
  EXPECT_LE(monodromy(r.tuned).rho, kDefaultRhoMax);
}

TEST(TuneDelayMargin, TradeoffCsvIsWellFormedAndItsFrontierTradesGammaForMargin) {
  const TuneResult& r = delay_tuned();
  std::istringstream in(tradeoff_csv(r));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "K_xi1,K_xi2,K_p1,K_p2,K_Fc1,K_Fc2,gamma,rho,delay_margin,frontier");
  std::vector<std::pair<double, double>> frontier;  // (γ, margin)
  double last_gamma = -1;
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
    ASSERT_EQ(cells.size(), 10u) << line;
    const double gamma = std::stod(cells[6]);
    EXPECT_GE(gamma, last_gamma) << "rows by increasing gamma";
    EXPECT_LE(gamma, 5.54) << "only points within analysis.gamma";
    last_gamma = gamma;
    ASSERT_TRUE(cells[9] == "0" || cells[9] == "1") << line;
    if (cells[9] == "1" && !cells[8].empty()) frontier.emplace_back(gamma, std::stod(cells[8]));
  }
  EXPECT_GE(rows, 2);  // at least the given and the tuned gains
  ASSERT_FALSE(frontier.empty());
  // Along the frontier a longer margin costs a higher γ: margins strictly increase with γ.
  for (std::size_t i = 1; i < frontier.size(); ++i) EXPECT_GT(frontier[i].second, frontier[i - 1].second);
}

TEST(TuneGamma, TheBoundRhoMaxCutsTheContinuousOptimumThatDivergesAt1kHz) {
  // paper_l2_gain_a's implementable loop through a 1 kHz controller and a 30 Hz camera without
  // latency. The reference check: the continuous optimum K_ξ = [100, 100],
  // K_p = [4.63, 24.2] diverges within 12 ms at 1 kHz (K_ξ T / M₂₂ ≈ 3.3 > 2).
  const Scenario sc = scenario("paper_l2_gain_a", {"sensing.control_rate=1000", "sensing.camera.rate=30",
                                                   "controller.target_velocity=unknown"});
  Scenario reference = sc;
  reference.controller.K_xi = Vec2(100, 100);
  reference.controller.K_p = Vec2(4.63, 24.2);
  ASSERT_GT(monodromy(reference).rho, 1.0) << "the precondition: that optimum is unstable at 1 kHz";

  TuneOptions o = small(TuneObjective::gamma, TargetVelocity::unknown);
  o.global_evaluations = 400;  // the continuous optimum must be found to be cut: the default count
  o.local_evaluations = 100;
  const TuneResult r = tune(sc, o);
  EXPECT_TRUE(r.continuous_optimum_cut);
  Scenario continuous = sc;
  continuous.controller.K_xi = r.K_xi_continuous;
  continuous.controller.K_p = r.K_p_continuous;
  EXPECT_GE(monodromy(continuous).rho, 1.0);
  EXPECT_LE(monodromy(r.tuned).rho, kDefaultRhoMax);
  ASSERT_TRUE(region_gamma(r.tuned).has_value());
}

// camera_30hz's implementable loop (γ objective) at two bounds; shared by the tests below.
const TuneResult& gamma_tuned(double rho_max) {
  auto make = [](double bound) {
    return tune(scenario("camera_30hz", {"analysis.rho_max=" + std::to_string(bound)}),
                small(TuneObjective::gamma, TargetVelocity::unknown));
  };
  static const TuneResult loose = make(0.9), tight = make(0.5);
  return rho_max == 0.9 ? loose : tight;
}

TEST(TuneRhoMax, TheReturnedLoopHasRhoAtMostRhoMaxByTheMarginsMonodromy) {
  for (const double bound : {0.9, 0.5}) {
    SCOPED_TRACE(bound);
    const TuneResult& r = gamma_tuned(bound);
    ASSERT_TRUE(r.feasible);
    EXPECT_EQ(r.rho_max, bound);
    // Recomputed from the tuned scenario as written, not the search's own ρ.
    EXPECT_LE(monodromy(r.tuned).rho, bound);
    // The continuous optimum of this loop diverges at 1 kHz (above): the bound cut it, and what that
    // cost is γ's rise from the continuous optimum, each recomputed from the certificate alone.
    ASSERT_TRUE(r.continuous_optimum_cut);
    Scenario continuous = scenario("camera_30hz");
    continuous.controller.K_xi = r.K_xi_continuous;
    continuous.controller.K_p = r.K_p_continuous;
    continuous.controller.target_velocity = TargetVelocity::unknown;
    EXPECT_GT(monodromy(continuous).rho, bound);
    ASSERT_TRUE(r.objective_unconstrained && r.objective_after);
    // The same scan of the same gains: equal to rounding of the gains' exponentials (1e-12).
    EXPECT_NEAR(*r.objective_unconstrained, *region_gamma(continuous), 1e-12 * *r.objective_unconstrained);
    EXPECT_NEAR(*r.objective_after, *region_gamma(r.tuned), 1e-12 * *r.objective_after);
    EXPECT_GE(*r.objective_after, *r.objective_unconstrained);
  }
}

TEST(TuneRhoMax, ATighterBoundNeverGivesALowerGamma) {
  // The feasible set of ρ <= 0.5 lies inside that of ρ <= 0.9. The search is deterministic but not
  // exact, so the bounds are far apart: the optimum sits on ρ = rho_max, where γ rises steeply.
  const TuneResult& loose = gamma_tuned(0.9);
  const TuneResult& tight = gamma_tuned(0.5);
  ASSERT_TRUE(loose.gamma_after && tight.gamma_after);
  EXPECT_GE(*tight.gamma_after, *loose.gamma_after);
  const nlohmann::ordered_json j = tune_json(scenario("camera_30hz"), small(TuneObjective::gamma, TargetVelocity::unknown), tight);
  EXPECT_EQ(j.at("rho_max"), 0.5);
  EXPECT_EQ(j.at("margin_cost").at("with_rho_max"), *tight.objective_after);
  EXPECT_GE(j.at("margin_cost").at("ratio").get<double>(), 1.0);
}

TEST(TuneRhoMax, ABoundOutsideZeroOneIsRefusedNamingTheKeyTheValueAndTheRule) {
  for (const char* value : {"0", "1", "-0.5", "1.5"}) {
    try {
      scenario("camera_30hz", {std::string("analysis.rho_max=") + value});
      ADD_FAILURE() << value << ": accepted";
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(std::string("analysis.rho_max = ") + value), std::string::npos) << what;
      EXPECT_NE(what.find("must be in (0, 1)"), std::string::npos) << what;
    }
  }
  // A Scenario built in code is checked by tune itself.
  Scenario sc = scenario("camera_30hz");
  sc.rho_max = 1.0;
  EXPECT_THROW(tune(sc, small(TuneObjective::gamma, TargetVelocity::unknown)), std::invalid_argument);
  // Only what the file sets is dumped: a scenario without the key dumps as before.
  EXPECT_EQ(scenario_to_yaml(scenario("camera_30hz")).find("rho_max"), std::string::npos);
  EXPECT_NE(scenario_to_yaml(scenario("camera_30hz", {"analysis.rho_max=0.8"})).find("rho_max: 0.8"), std::string::npos);
}

TEST(TuneDelayMargin, RefusesAScenarioWithoutSensingOrGammaNamingTheKey) {
  const TuneOptions o = small(TuneObjective::delay_margin, TargetVelocity::known);
  try {
    tune(scenario("paper_l2_gain_a"), o);
    ADD_FAILURE() << "no sensing: must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sensing"), std::string::npos) << e.what();
  }
  Scenario no_gamma = scenario("camera_30hz");
  no_gamma.gamma.reset();
  try {
    tune(no_gamma, o);
    ADD_FAILURE() << "no analysis.gamma: must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("analysis.gamma"), std::string::npos) << e.what();
  }
}

TEST(TuneCli, DelayMarginWithoutSensingExitsTwoNamingTheKey) {
  const fs::path out = fs::temp_directory_path() / ("visforce_tune_out_" + std::to_string(::getpid()));
  const fs::path err = fs::temp_directory_path() / ("visforce_tune_err_" + std::to_string(::getpid()));
  for (const auto& [args, key] : std::vector<std::pair<std::string, std::string>>{
           {"paper_l2_gain_a.yaml --objective delay_margin", "sensing"},
           {"camera_30hz.yaml --objective margin", "--objective"},
           {"camera_30hz.yaml --objective delay_margin --target-latency 0", "--target-latency"},
           {"camera_30hz.yaml --set analysis.rho_max=1", "analysis.rho_max = 1"}}) {
    const std::string cmd = std::string(VISFORCE_CLI) + " tune " VISFORCE_SOURCE_DIR "/scenarios/" + args +
                            " --out " + out.string() + " > /dev/null 2> " + err.string();
    const int raw = std::system(cmd.c_str());
    std::ifstream in(err);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, 2) << args << "\n" << text;
    EXPECT_NE(text.find(key), std::string::npos) << args << "\n" << text;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  fs::remove(err);
}

}  // namespace
}  // namespace visforce
