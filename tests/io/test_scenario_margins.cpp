// analysis.margins: read when given, dumped only then (so a scenario without it dumps as before),
// every key read back through the dump, and out-of-range values rejected naming the key.
#include <gtest/gtest.h>

#include <string>

#include "io/scenario_texts.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using namespace visforce;
using namespace visforce::test;

const std::string kMargins = R"(
  margins:
    rates: [20, 120]
    n_rates: 5
    latencies: [0.01, 0.09]
    n_latencies: 9
    max_latency: 0.3
    control_rates: [500, 1000, 2000]
)";

// kFull's analysis section, with the margins under it.
std::string with_margins() {
  std::string text = kFull;
  const auto at = text.find("analysis:\n");
  EXPECT_NE(at, std::string::npos);
  text.insert(at + std::string("analysis:").size(), kMargins.substr(0, kMargins.size() - 1));
  return text;
}

TEST(ScenarioMargins, AbsentIsNotDumped) {
  const Scenario sc = load_scenario_text(kFull);
  EXPECT_FALSE(sc.margins.has_value());
  EXPECT_FALSE(scenario_to_json(sc)["analysis"].contains("margins"));
}

TEST(ScenarioMargins, EveryKeyIsReadAndReadsBack) {
  const Scenario sc = load_scenario_text(with_margins());
  ASSERT_TRUE(sc.margins.has_value());
  const MarginsOptions& m = *sc.margins;
  EXPECT_EQ(m.rates, (std::array<double, 2>{20, 120}));
  EXPECT_EQ(m.n_rates, 5);
  EXPECT_EQ(m.latencies, (std::array<double, 2>{0.01, 0.09}));
  EXPECT_EQ(m.n_latencies, 9);
  EXPECT_EQ(m.max_latency, 0.3);
  EXPECT_EQ(m.control_rates, (std::vector<double>{500, 1000, 2000}));
  const Scenario back = load_scenario_text(scenario_to_yaml(sc));
  ASSERT_TRUE(back.margins.has_value());
  EXPECT_EQ(scenario_to_json(back), scenario_to_json(sc));
}

TEST(ScenarioMargins, OutOfRangeNamesTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"analysis.margins.n_rates=0", "analysis.margins.n_rates = 0"},
      {"analysis.margins.rates=[0,100]", "analysis.margins.rates[0] = 0: must be > 0"},
      {"analysis.margins.rates=[100,10]", "analysis.margins.rates = [100, 10]"},
      {"analysis.margins.max_latency=0", "analysis.margins.max_latency = 0"},
      {"analysis.margins.control_rates=[1000,-5]", "analysis.margins.control_rates[1] = -5"},
      {"analysis.margins.control_rates=[]", "analysis.margins.control_rates"},
      {"analysis.margins.bogus=1", "analysis.margins.bogus: unknown key"},
  };
  for (const auto& [set, message] : cases) {
    try {
      load_scenario_text(with_margins(), {set});
      ADD_FAILURE() << set << " was accepted";
    } catch (const ScenarioError& e) {
      std::string all;
      for (const auto& p : e.problems()) all += p + "\n";
      EXPECT_NE(all.find(message), std::string::npos) << set << ":\n" << all;
    }
  }
}

}  // namespace
