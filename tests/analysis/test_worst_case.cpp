// The worst-case search's probes run in parallel (oneTBB): the same probes, bit for bit and in the
// same order, on one thread and on two, for the continuous loop and the estimated one. Small
// families, so that the test also runs under ThreadSanitizer (make test-tsan). On a URDF arm: on
// models/two_link.urdf the probes are the closed form's, and on the three-link arm the lower bound
// stays below the γ Theorem 2 certifies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <string>

#include <tbb/global_control.h>

#include "visforce/analysis/worst_case.hpp"
#include "visforce/config.hpp"
#include "visforce/io/scenario_file.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/chain/chain_certify.hpp"
#include "urdf_scenarios.hpp"
#endif

namespace {

using namespace visforce;

WorstCaseOptions small_family() {
  WorstCaseOptions o;
  o.frequency_range = {2.0, 20.0};
  o.frequencies = 3;
  o.cycles = 2.0;
  o.min_duration = 0.5;
  return o;
}

WorstCaseResult search_on(std::size_t threads, TargetVelocity loop) {
  const Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml");
  const tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
  return worst_case_search(sc, loop, small_family());
}

class WorstCaseThreads : public ::testing::TestWithParam<TargetVelocity> {};

TEST_P(WorstCaseThreads, ProbesAreTheSameOnOneAndTwoThreads) {
  const WorstCaseResult one = search_on(1, GetParam());
  const WorstCaseResult two = search_on(2, GetParam());
  ASSERT_EQ(one.probes.size(), 9u);  // 3 frequencies x 3 channels
  ASSERT_EQ(two.probes.size(), one.probes.size());
  const char* channels[] = {"target_y", "force_x", "force_y"};
  for (std::size_t i = 0; i < one.probes.size(); ++i) {
    const WorstCaseProbe &a = one.probes[i], &b = two.probes[i];
    EXPECT_EQ(a.channel, channels[i % 3]) << i;
    EXPECT_EQ(a.frequency, worst_case_frequencies(small_family())[i / 3]) << i;
    EXPECT_EQ(a.status, RunStatus::ok) << i;
    EXPECT_GT(a.gain, 0.0) << i;
    // Each probe is its own simulation: the thread that ran it changes nothing, to the bit.
    EXPECT_EQ(a.channel, b.channel) << i;
    EXPECT_EQ(a.frequency, b.frequency) << i;
    EXPECT_EQ(a.status, b.status) << i;
    EXPECT_EQ(a.gain, b.gain) << i;
  }
  const auto largest = std::max_element(one.probes.begin(), one.probes.end(),
                                        [](const WorstCaseProbe& x, const WorstCaseProbe& y) { return x.gain < y.gain; });
  EXPECT_EQ(one.lower_bound, largest->gain);
  EXPECT_EQ(one.channel, largest->channel);
  EXPECT_EQ(two.lower_bound, one.lower_bound);
  EXPECT_EQ(two.frequency, one.frequency);
  EXPECT_EQ(two.channel, one.channel);
}

INSTANTIATE_TEST_SUITE_P(Loops, WorstCaseThreads,
                         ::testing::Values(TargetVelocity::known, TargetVelocity::unknown, TargetVelocity::estimated),
                         [](const auto& info) { return std::string(to_string(info.param)); });

#if VISFORCE_HAS_URDF

using visforce::test::gain_a_on_two_link_urdf;

TEST(WorstCaseChain, OnTheTwoLinkUrdfTheProbesAreTheClosedForms) {
  const Scenario closed = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml");
  const Scenario urdf = gain_a_on_two_link_urdf();
  ASSERT_TRUE(urdf.urdf_arm);
  for (const TargetVelocity loop : {TargetVelocity::known, TargetVelocity::unknown}) {
    const WorstCaseResult a = worst_case_search(closed, loop, small_family());
    const WorstCaseResult b = worst_case_search(urdf, loop, small_family());
    ASSERT_EQ(a.probes.size(), b.probes.size());
    for (std::size_t i = 0; i < a.probes.size(); ++i) {
      EXPECT_EQ(a.probes[i].channel, b.probes[i].channel);
      EXPECT_EQ(a.probes[i].status, b.probes[i].status);
      // Both runs integrate the same ODE, whose right-hand sides differ by rounding (1e-13 relative,
      // tests/chain): the integrals and their ratio differ by that, carried along the probe.
      EXPECT_NEAR(a.probes[i].gain, b.probes[i].gain, 1e-9 * a.probes[i].gain) << i;
    }
    EXPECT_EQ(a.channel, b.channel);
    EXPECT_EQ(a.frequency, b.frequency);
  }
}

TEST(WorstCaseChain, OnTheThreeLinkArmTheLowerBoundStaysBelowTheCertifiedGamma) {
  const Scenario sc = load_scenario_file(VISFORCE_SOURCE_DIR "/scenarios/three_link_l2_gain.yaml");
  const ChainCertificate c = certify_chain(sc);
  // Probes of 2 to 10 s over the band where the gain peaks (the full family's peak is at 0.04 Hz).
  WorstCaseOptions o;
  o.frequency_range = {0.03, 3.0};
  o.frequencies = 3;
  o.cycles = 0.3;
  o.min_duration = 2.0;
  for (const ChainLoopCertificate* l : {&c.known, &c.unknown}) {
    const WorstCaseResult w = worst_case_search(sc, l->loop, o);
    ASSERT_EQ(w.probes.size(), 9u);
    for (const WorstCaseProbe& p : w.probes) EXPECT_NE(p.status, RunStatus::failed) << p.frequency << " " << p.channel;
    ASSERT_TRUE(l->region.gamma_min()) << to_string(l->loop);
    // Theorem 2: the L2 gain from w to z is at most the γ certified over the configurations the probes
    // stay in (they start at equilibrium and move millimetres); a measured ratio above it would refute
    // the certificate. The bound is positive: the probes do excite z.
    EXPECT_GT(w.lower_bound, 0.0);
    EXPECT_LE(w.lower_bound, *l->region.gamma_min()) << to_string(l->loop);
  }
}

#endif

}  // namespace
