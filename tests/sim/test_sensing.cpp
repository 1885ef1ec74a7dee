// The rules of SensingOptions: every field out of range is named with its value and rule, all
// at once; the force sensor's latency must be a whole number of control periods to 1e-9 s; only the
// torque limits may be infinite.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "visforce/sim/sensing.hpp"

namespace {

using namespace visforce;

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::nan("");

std::vector<std::string> fields(const SensingOptions& o) {
  std::vector<std::string> out;
  for (const OptionProblem& p : sensing_problems(o)) out.push_back(p.field);
  return out;
}

TEST(SensingRules, DefaultsAreValid) {
  EXPECT_TRUE(sensing_problems(SensingOptions{}).empty());
  EXPECT_NO_THROW(check(SensingOptions{}));
}

struct FieldCase {
  const char* field;
  void (*set)(SensingOptions&, double);
  std::vector<double> bad;
  std::vector<double> good;
};

// Each field with the values just outside its rule (and NaN, ±∞ where not allowed), and values
// at its edge that are inside.
const std::vector<FieldCase>& field_cases() {
  static const std::vector<FieldCase> cases = {
      {"control_rate", [](SensingOptions& o, double v) { o.control_rate = v; }, {0, -1, kNaN, kInf}, {1e-3, 1e6}},
      {"camera.rate", [](SensingOptions& o, double v) { o.camera.rate = v; }, {0, -30, kNaN, kInf}, {0.5, 240}},
      {"camera.latency", [](SensingOptions& o, double v) { o.camera.latency = v; }, {-1e-3, kNaN, kInf}, {0, 0.1}},
      {"camera.noise", [](SensingOptions& o, double v) { o.camera.noise = v; }, {-0.1, kNaN, kInf}, {0, 3}},
      {"camera.quantization", [](SensingOptions& o, double v) { o.camera.quantization = v; }, {-1, kNaN, kInf}, {0, 1}},
      {"camera.dropout", [](SensingOptions& o, double v) { o.camera.dropout = v; }, {-0.01, 1, 1.5, kNaN}, {0, 0.999}},
      {"force_sensor.latency", [](SensingOptions& o, double v) { o.force_sensor.latency = v; }, {-1e-3, kNaN, kInf}, {0, 0.005}},
      {"force_sensor.noise", [](SensingOptions& o, double v) { o.force_sensor.noise = v; }, {-1, kNaN, kInf}, {0, 0.5}},
      {"force_sensor.cutoff", [](SensingOptions& o, double v) { o.force_sensor.cutoff = v; }, {-5, kNaN, kInf}, {0, 50}},
      {"torque_limit[0]", [](SensingOptions& o, double v) { o.torque_limit[0] = v; }, {0, -2, kNaN, -kInf}, {1e-3, kInf}},
      {"torque_limit[1]", [](SensingOptions& o, double v) { o.torque_limit[1] = v; }, {0, -2, kNaN, -kInf}, {1e-3, kInf}},
      {"divergence_rate", [](SensingOptions& o, double v) { o.divergence_rate = v; }, {0, -1, kNaN, kInf}, {1, 1e4}},
  };
  return cases;
}

TEST(SensingRules, EachFieldOutOfRangeIsNamedWithItsValue) {
  for (const FieldCase& c : field_cases()) {
    for (double v : c.bad) {
      SensingOptions o;
      c.set(o, v);
      const auto problems = sensing_problems(o);
      ASSERT_EQ(problems.size(), 1u) << c.field << " = " << v;
      EXPECT_EQ(std::string(problems[0].field), c.field);
      EXPECT_TRUE(std::isnan(v) ? std::isnan(problems[0].value) : problems[0].value == v) << c.field;
      EXPECT_FALSE(std::string(problems[0].rule).empty());
      try {
        check(o);
        ADD_FAILURE() << c.field << " = " << v << " was accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(std::string("sensing.") + c.field + " = "), std::string::npos) << e.what();
      }
    }
    for (double v : c.good) {
      SensingOptions o;
      c.set(o, v);
      EXPECT_TRUE(sensing_problems(o).empty()) << c.field << " = " << v;
    }
  }
}

TEST(SensingRules, MessageStatesKeyValueAndRule) {
  SensingOptions o;
  o.camera.dropout = 1;
  try {
    check(o);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "sensing.camera.dropout = 1: must be in [0, 1)");
  }
}

TEST(SensingRules, EveryProblemIsReportedAtOnce) {
  SensingOptions o;
  o.control_rate = 0;
  o.camera.noise = -1;
  o.torque_limit[1] = 0;
  EXPECT_EQ(fields(o), (std::vector<std::string>{"control_rate", "camera.noise", "torque_limit[1]"}));
  try {
    check(o);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    for (const char* key : {"sensing.control_rate = 0", "sensing.camera.noise = -1", "sensing.torque_limit[1] = 0"}) {
      EXPECT_NE(m.find(key), std::string::npos) << m;
    }
  }
}

// 1.5 ms at 1 kHz is 1.5 periods; 2 ms at 1 kHz and 3.5 ms at 2 kHz are whole (the latter 7.000…001
// in floating point: within the tolerance). 2 ms + 2e-9 s is 2e-6 periods off, beyond 1e-9 s.
TEST(SensingRules, ForceLatencyMustBeAWholeNumberOfPeriods) {
  const auto problems_for = [](double rate, double latency) {
    SensingOptions o;
    o.control_rate = rate;
    o.force_sensor.latency = latency;
    return sensing_problems(o);
  };
  for (const auto& [rate, latency] : std::vector<std::pair<double, double>>{{1000, 0.0015}, {1000, 0.002 + 2e-9}, {30, 0.01}}) {
    const auto p = problems_for(rate, latency);
    ASSERT_EQ(p.size(), 1u) << rate << " Hz, " << latency << " s";
    EXPECT_EQ(std::string(p[0].field), "force_sensor.latency");
    EXPECT_NE(std::string(p[0].rule).find("whole number of control periods"), std::string::npos) << p[0].rule;
  }
  for (const auto& [rate, latency] : std::vector<std::pair<double, double>>{{1000, 0.002}, {2000, 0.0035}, {30, 0.1}, {1000, 0.002 + 1e-10}}) {
    EXPECT_TRUE(problems_for(rate, latency).empty()) << rate << " Hz, " << latency << " s";
  }
}

}  // namespace
