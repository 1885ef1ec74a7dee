// SimulationOptions' own rules, checked at the entry of simulate() and output_sample_count().
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "visforce/io/scenario_file.hpp"
#include "visforce/sim/simulation.hpp"

namespace {

using namespace visforce;

// The message of the std::invalid_argument `f` throws ("" and a failure when it throws none).
template <class F>
std::string invalid_argument_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return "";
}

TEST(SimulationOptionsCheck, DefaultsAreValid) {
  EXPECT_TRUE(option_problems(SimulationOptions{}).empty());
  EXPECT_NO_THROW(check(SimulationOptions{}));
}

TEST(SimulationOptionsCheck, EveryBrokenFieldIsNamedWithItsValueAndRule) {
  SimulationOptions o;
  o.duration = -1;
  o.output_rate = NAN;
  o.rtol = 0;
  o.atol = -1e-12;
  o.step = INFINITY;
  o.singular_det = 0;
  o.max_steps = 0;
  EXPECT_EQ(option_problems(o).size(), 7u);
  const std::string m = invalid_argument_of([&] { check(o); });
  for (const char* part : {"duration = -1: must be > 0", "output_rate = nan: must be finite", "rtol = 0: must be > 0",
                           "atol = -1e-12: must be > 0", "step = inf: must be finite", "singular_det = 0: must be > 0",
                           "max_steps = 0: must be > 0"}) {
    EXPECT_NE(m.find(part), std::string::npos) << "\"" << part << "\" not in: " << m;
  }
}

TEST(SimulationOptionsCheck, BadDurationNeverReachesTheSampleCount) {
  SimulationOptions o;
  o.duration = NAN;
  EXPECT_NE(invalid_argument_of([&] { output_sample_count(o); }).find("duration = nan"), std::string::npos);
  o.duration = -2;
  EXPECT_NE(invalid_argument_of([&] { output_sample_count(o); }).find("duration = -2"), std::string::npos);
}

TEST(SimulationOptionsCheck, SimulateChecksAtItsEntry) {
  const Scenario sc = load_scenario_file(std::string(VISFORCE_SOURCE_DIR "/scenarios/paper_stability.yaml"));
  SimulationOptions o = sc.simulation;
  o.output_rate = -5;
  const std::string m =
      invalid_argument_of([&] { simulate(make_closed_loop(sc), initial_state(sc), o); });
  EXPECT_NE(m.find("output_rate = -5: must be > 0"), std::string::npos) << m;
}

}  // namespace
