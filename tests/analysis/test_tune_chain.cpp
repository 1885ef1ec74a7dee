// `visforce tune` on a URDF arm (analysis/tune.hpp): one K_ξ and K_p entry per joint, the region
// certify's seeded sample, the sampled loop the chain's linearisation. What tune reports is checked
// against certify_chain and chain_margins of the scenario it writes, and the search against seeded
// random gains. Small region samples and evaluation counts: these check what tune promises, not how
// far a long search gets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "visforce/analysis/tune.hpp"
#include "visforce/config.hpp"
#include "visforce/io/scenario_file.hpp"
#include "tune_options.hpp"

#if VISFORCE_HAS_URDF
#include "visforce/analysis/chain_margins.hpp"
#include "visforce/chain/chain_certify.hpp"
#include "visforce/chain/chain_scenario.hpp"

namespace visforce {
namespace {

// three_link_l2_gain (γ = 0.75 stated) on 512 configurations of its region.
Scenario three_link(const std::vector<std::string>& sets = {}) {
  // A second of run: certify's region scan does not depend on it, and its run is the slow part.
  std::vector<std::string> all{"analysis.region.samples=512", "simulation.duration=1"};
  all.insert(all.end(), sets.begin(), sets.end());
  return load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/three_link_l2_gain.yaml", all);
}

TuneOptions small(TuneObjective objective, TargetVelocity loop) { return test::small_tune(objective, loop, 160, 80); }

// The region's γ_min of the scenario's own gains for `loop`, as visforce certify computes it.
std::optional<double> certified_gamma(const Scenario& sc, TargetVelocity loop) {
  ChainCertifyOptions o;
  o.estimated = false;
  const ChainCertificate c = certify_chain(sc, o);
  return (loop == TargetVelocity::known ? c.known : c.unknown).region.gamma_min();
}

const TuneResult& gamma_tuned() {
  static const TuneResult r = tune(three_link(), small(TuneObjective::gamma, TargetVelocity::unknown));
  return r;
}

TEST(TuneChain, SearchesEachJointsGainsWithinTheBounds) {
  const TuneResult& r = gamma_tuned();
  const TuneOptions o = small(TuneObjective::gamma, TargetVelocity::unknown);
  ASSERT_EQ(r.K_xi.size(), 3);
  ASSERT_EQ(r.K_p.size(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(r.K_xi[i], o.K_xi_bounds[0]);
    EXPECT_LE(r.K_xi[i], o.K_xi_bounds[1]);
    EXPECT_GE(r.K_p[i], o.K_p_bounds[0]);
    EXPECT_LE(r.K_p[i], o.K_p_bounds[1]);
  }
  // The scenario's gains, untouched by a search that did not tune K_Fc.
  EXPECT_EQ(r.K_xi_before, three_link().urdf_arm->K_xi);
  EXPECT_EQ(r.K_Fc, three_link().controller.K_Fc);
}

TEST(TuneChain, ItsGammasAreCertifysOverTheSameSample) {
  // The same configurations, terms and inequality: equal to the last bit.
  const TuneResult& r = gamma_tuned();
  ASSERT_TRUE(r.gamma_before && r.gamma_after);
  EXPECT_EQ(*r.gamma_before, *certified_gamma(three_link(), TargetVelocity::unknown));
  EXPECT_EQ(*r.gamma_after, *certified_gamma(r.tuned, TargetVelocity::unknown));
  EXPECT_LT(*r.gamma_after, 0.1 * *r.gamma_before);  // measured: 513 -> 6.74 on this sample
}

TEST(TuneChain, TheWrittenScenarioReadsBackWithEachJointsGainsAndCertifies) {
  const TuneResult& r = gamma_tuned();
  const Scenario back = load_scenario_text(scenario_to_yaml(r.tuned));
  ASSERT_TRUE(back.urdf_arm);
  // The YAML's 17 significant digits give back each double.
  EXPECT_EQ(back.urdf_arm->K_xi, r.K_xi);
  EXPECT_EQ(back.urdf_arm->K_p, r.K_p);
  EXPECT_EQ(back.controller.target_velocity, TargetVelocity::unknown);
  ASSERT_TRUE(back.gamma);
  ChainCertifyOptions o;
  o.estimated = false;
  const ChainCertificate c = certify_chain(back, o);
  EXPECT_TRUE(c.unknown.region.holds());  // at the stated γ, rounded up from γ_after
}

TEST(TuneChain, NoSeededRandomGainsInTheBoxCertifyALowerGamma) {
  // An independent search of the same box: 200 log-uniform draws (measured best 66.3, tuned 6.74). The
  // tuned γ must be no higher than the best of them (1e-9 relative: both are evaluations of one scan).
  const TuneResult& r = gamma_tuned();
  const Scenario sc = three_link();
  std::mt19937_64 rng(27);
  const auto unit = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  double best = INFINITY;
  for (int k = 0; k < 200; ++k) {
    Scenario s = sc;
    for (int i = 0; i < 3; ++i) {
      s.urdf_arm->K_xi[i] = std::pow(10.0, -1.0 + 3.0 * unit());
      s.urdf_arm->K_p[i] = std::pow(10.0, -1.0 + 3.0 * unit());
    }
    const ChainScan scan = scan_chain_configurations(
        chain_dissipation_model(s, TargetVelocity::unknown), PlanarChain(RobotModel::from_urdf(s.urdf_arm->robot)),
        box_samples(s.urdf_arm->region_lower, s.urdf_arm->region_upper, s.urdf_arm->region_samples, kChainRegionSeed),
        s.region.min_det, std::nullopt);
    if (const auto g = scan.gamma_min()) best = std::min(best, *g);
  }
  ASSERT_TRUE(std::isfinite(best));
  EXPECT_LE(*r.gamma_after, best * (1 + 1e-9)) << "random search found " << best;
}

TEST(TuneChain, TheDelayMarginIsChainMarginsOfTheTunedScenarioAndKeepsItsBounds) {
  // Behind camera_30hz's camera the scenario's own gains are unstable at 1 kHz (ρ ≈ 1.6e47): tune must
  // find stable ones with γ <= analysis.gamma = 0.75 and ρ <= rho_max (measured: ρ 0.44, 184 ms).
  const Scenario sc =
      three_link({"sensing.control_rate=1000", "sensing.camera.rate=30", "sensing.camera.latency=0.033"});
  const TuneResult r = tune(sc, small(TuneObjective::delay_margin, TargetVelocity::known));
  ASSERT_TRUE(r.feasible);
  ASSERT_TRUE(r.rho_before && r.rho_after && r.margin_after && r.gamma_after);
  EXPECT_GT(*r.rho_before, 1.0);
  EXPECT_LE(*r.rho_after, r.rho_max);
  EXPECT_LE(*r.gamma_after, *sc.gamma);
  EXPECT_EQ(*r.gamma_after, *certified_gamma(r.tuned, TargetVelocity::known));
  // The margin tune reports is visforce margins' of the written scenario, to the last bit.
  const ChainMarginsReport m = chain_margins(r.tuned);
  EXPECT_EQ(m.at_operating_point.rho, *r.rho_after);
  ASSERT_TRUE(r.margin_after->value && m.camera.value);
  EXPECT_EQ(*m.camera.value, *r.margin_after->value);
  EXPECT_GT(*r.margin_after->value, sc.sensing->camera.latency);
  // The trade-off's rows hold three K_xi and three K_p.
  const std::string csv = tradeoff_csv(r);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "K_xi1,K_xi2,K_xi3,K_p1,K_p2,K_p3,K_Fc1,K_Fc2,gamma,rho,delay_margin,frontier");
}

}  // namespace
}  // namespace visforce
#endif
