// The worst-case search's probes run in parallel (oneTBB): the same probes, bit for bit and in the
// same order, on one thread and on two, for the continuous loop and the estimated one. Small
// families, so that the test also runs under ThreadSanitizer (make test-tsan).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>

#include <tbb/global_control.h>

#include "visforce/analysis/worst_case.hpp"
#include "visforce/io/scenario_file.hpp"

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

}  // namespace
