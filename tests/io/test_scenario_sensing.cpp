// The scenario's `sensing` section: absent it is the continuous loop; present, every key is read,
// its defaults are SensingOptions'; each key out of range, an unknown key, a force latency that is
// not a whole number of control periods and an infinity anywhere but torque_limit are rejected
// naming the key, the value and the rule; the dump reads back.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/scenario_texts.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using visforce::load_scenario_text;
using visforce::Scenario;
using visforce::ScenarioError;
using visforce::SensingOptions;
using namespace visforce::test;

// Every key set, each line unique (so a case can replace it), none at its default.
const std::string kSensing = R"(sensing:
  control_rate: 1000
  camera:
    rate: 30
    latency: 0.033
    noise: 0.5
    quantization: 0.25
    dropout: 0.1
  force_sensor:
    latency: 0.002
    noise: 0.1
    cutoff: 50
  torque_limit: [.inf, 40]
  seed: 7
  divergence_rate: 500
)";

const std::string kWithSensing = kFull + kSensing;

TEST(ScenarioSensing, AbsentIsTheContinuousLoop) {
  EXPECT_FALSE(load_scenario_text(kFull).sensing.has_value());
  EXPECT_FALSE(load_scenario_text(kMinimal).sensing.has_value());
}

TEST(ScenarioSensing, EveryKeyIsRead) {
  const Scenario sc = load_scenario_text(kWithSensing);
  ASSERT_TRUE(sc.sensing.has_value());
  const SensingOptions& s = *sc.sensing;
  EXPECT_EQ(s.control_rate, 1000);
  EXPECT_EQ(s.camera.rate, 30);
  EXPECT_EQ(s.camera.latency, 0.033);
  EXPECT_EQ(s.camera.noise, 0.5);
  EXPECT_EQ(s.camera.quantization, 0.25);
  EXPECT_EQ(s.camera.dropout, 0.1);
  EXPECT_EQ(s.force_sensor.latency, 0.002);
  EXPECT_EQ(s.force_sensor.noise, 0.1);
  EXPECT_EQ(s.force_sensor.cutoff, 50);
  EXPECT_TRUE(std::isinf(s.torque_limit[0]) && s.torque_limit[0] > 0);
  EXPECT_EQ(s.torque_limit[1], 40);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.divergence_rate, 500);
}

// An empty map is not the same as no section: a sampled loop with every default.
TEST(ScenarioSensing, OmittedKeysTakeTheDefaults) {
  const Scenario sc = load_scenario_text(kFull + "sensing:\n  control_rate: 500\n");
  ASSERT_TRUE(sc.sensing.has_value());
  const SensingOptions d;
  EXPECT_EQ(sc.sensing->control_rate, 500);
  EXPECT_EQ(sc.sensing->camera.rate, d.camera.rate);
  EXPECT_EQ(sc.sensing->camera.latency, d.camera.latency);
  EXPECT_EQ(sc.sensing->force_sensor.cutoff, d.force_sensor.cutoff);
  EXPECT_EQ(sc.sensing->torque_limit, d.torque_limit);
  EXPECT_EQ(sc.sensing->seed, d.seed);
  EXPECT_EQ(sc.sensing->divergence_rate, d.divergence_rate);
}

TEST(ScenarioSensing, OverridesCreateAndChangeTheSection) {
  const Scenario sc = load_scenario_text(kFull, {"sensing.control_rate=2000", "sensing.camera.latency=0.05",
                                                 "sensing.torque_limit=[3, .inf]"});
  ASSERT_TRUE(sc.sensing.has_value());
  EXPECT_EQ(sc.sensing->control_rate, 2000);
  EXPECT_EQ(sc.sensing->camera.latency, 0.05);
  EXPECT_EQ(sc.sensing->torque_limit[0], 3);
  EXPECT_TRUE(std::isinf(sc.sensing->torque_limit[1]));
}

// The dump writes the section only when present, and it reads back to the same values, .inf
// included; a second dump is the same text.
TEST(ScenarioSensing, DumpRoundTrips) {
  EXPECT_EQ(visforce::scenario_to_yaml(load_scenario_text(kFull)).find("sensing"), std::string::npos);
  const Scenario sc = load_scenario_text(kWithSensing);
  const std::string dump = visforce::scenario_to_yaml(sc);
  Scenario back;
  try {
    back = load_scenario_text(dump);
  } catch (const ScenarioError& e) {
    FAIL() << "the dump does not load:\n" << joined(e.problems()) << dump;
  }
  EXPECT_EQ(visforce::scenario_to_yaml(back), dump);
  ASSERT_TRUE(back.sensing.has_value());
  const SensingOptions &a = *back.sensing, &b = *sc.sensing;
  EXPECT_EQ(a.control_rate, b.control_rate);
  EXPECT_EQ(a.camera.rate, b.camera.rate);
  EXPECT_EQ(a.camera.latency, b.camera.latency);
  EXPECT_EQ(a.camera.noise, b.camera.noise);
  EXPECT_EQ(a.camera.quantization, b.camera.quantization);
  EXPECT_EQ(a.camera.dropout, b.camera.dropout);
  EXPECT_EQ(a.force_sensor.latency, b.force_sensor.latency);
  EXPECT_EQ(a.force_sensor.noise, b.force_sensor.noise);
  EXPECT_EQ(a.force_sensor.cutoff, b.force_sensor.cutoff);
  EXPECT_EQ(a.torque_limit, b.torque_limit);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.divergence_rate, b.divergence_rate);
}

// --- bad input ---------------------------------------------------------------------------------

struct BadSensing {
  const char* description;
  const char* find;     // a line of kSensing
  const char* replace;
  const char* key;      // the key path with its value, as the message must name it
  const char* rule;
};

void PrintTo(const BadSensing& c, std::ostream* os) { *os << c.description; }

class ScenarioSensingBadInput : public ::testing::TestWithParam<BadSensing> {};

TEST_P(ScenarioSensingBadInput, IsRejectedNamingTheKeyTheValueAndTheRule) {
  const BadSensing& c = GetParam();
  const auto problems = problems_of(mutate(kWithSensing, c.find, c.replace));
  EXPECT_TRUE(has_problem(problems, c.key, c.rule))
      << "no message names \"" << c.key << "\" with \"" << c.rule << "\"; got:\n" << joined(problems);
}

const BadSensing kBadSensing[] = {
    // out of range
    {"zero_control_rate", "  control_rate: 1000\n", "  control_rate: 0\n", "sensing.control_rate = 0", "must be finite and > 0"},
    {"negative_control_rate", "  control_rate: 1000\n", "  control_rate: -10\n", "sensing.control_rate = -10", "must be finite and > 0"},
    {"zero_camera_rate", "    rate: 30\n", "    rate: 0\n", "sensing.camera.rate = 0", "must be finite and > 0"},
    {"negative_camera_latency", "    latency: 0.033\n", "    latency: -0.01\n", "sensing.camera.latency = -0.01", "must be finite and >= 0"},
    {"negative_camera_noise", "    noise: 0.5\n", "    noise: -0.5\n", "sensing.camera.noise = -0.5", "must be finite and >= 0"},
    {"negative_quantization", "    quantization: 0.25\n", "    quantization: -1\n", "sensing.camera.quantization = -1", "must be finite and >= 0"},
    {"dropout_one", "    dropout: 0.1\n", "    dropout: 1\n", "sensing.camera.dropout = 1", "must be in [0, 1)"},
    {"negative_dropout", "    dropout: 0.1\n", "    dropout: -0.1\n", "sensing.camera.dropout = -0.1", "must be in [0, 1)"},
    {"negative_force_latency", "    latency: 0.002\n", "    latency: -0.001\n", "sensing.force_sensor.latency = -0.001", "must be finite and >= 0"},
    {"fractional_force_latency", "    latency: 0.002\n", "    latency: 0.0015\n", "sensing.force_sensor.latency = 0.0015",
     "must be a whole number of control periods"},
    {"force_latency_off_the_grid_of_a_new_rate", "  control_rate: 1000\n", "  control_rate: 300\n",
     "sensing.force_sensor.latency = 0.002", "must be a whole number of control periods"},
    {"negative_force_noise", "    noise: 0.1\n", "    noise: -0.1\n", "sensing.force_sensor.noise = -0.1", "must be finite and >= 0"},
    {"negative_cutoff", "    cutoff: 50\n", "    cutoff: -50\n", "sensing.force_sensor.cutoff = -50", "must be finite and >= 0"},
    {"zero_torque_limit", "  torque_limit: [.inf, 40]\n", "  torque_limit: [0, 40]\n", "sensing.torque_limit[0] = 0", "must be > 0"},
    {"negative_torque_limit", "  torque_limit: [.inf, 40]\n", "  torque_limit: [.inf, -40]\n", "sensing.torque_limit[1] = -40", "must be > 0"},
    {"minus_inf_torque_limit", "  torque_limit: [.inf, 40]\n", "  torque_limit: [-.inf, 40]\n", "sensing.torque_limit[0] = -.inf",
     "must be a number or .inf"},
    {"nan_torque_limit", "  torque_limit: [.inf, 40]\n", "  torque_limit: [.inf, .nan]\n", "sensing.torque_limit[1] = .nan",
     "must be a number or .inf"},
    {"scalar_torque_limit", "  torque_limit: [.inf, 40]\n", "  torque_limit: 40\n", "sensing.torque_limit = 40", "must be a list of 2 numbers"},
    {"fractional_seed", "  seed: 7\n", "  seed: 1.5\n", "sensing.seed = 1.5", "must be a whole number in [0, 2^53]"},
    {"negative_seed", "  seed: 7\n", "  seed: -1\n", "sensing.seed = -1", "must be a whole number in [0, 2^53]"},
    {"huge_seed", "  seed: 7\n", "  seed: 1e17\n", "sensing.seed = 1e+17", "must be a whole number in [0, 2^53]"},
    {"string_seed", "  seed: 7\n", "  seed: seven\n", "sensing.seed = seven", "must be a number"},
    {"zero_divergence_rate", "  divergence_rate: 500\n", "  divergence_rate: 0\n", "sensing.divergence_rate = 0", "must be finite and > 0"},
    {"too_many_frames", "    rate: 30\n", "    rate: 1e8\n", "sensing.camera.rate = 1e+08", "more than 1e8 frames"},
    {"too_many_ticks", "  control_rate: 1000\n", "  control_rate: 1e9\n", "sensing.control_rate = 1e+09", "more than 1e9 ticks"},
    // .inf is a value of torque_limit only
    {"inf_control_rate", "  control_rate: 1000\n", "  control_rate: .inf\n", "sensing.control_rate = .inf", "must be finite"},
    {"inf_camera_rate", "    rate: 30\n", "    rate: .inf\n", "sensing.camera.rate = .inf", "must be finite"},
    {"inf_camera_latency", "    latency: 0.033\n", "    latency: .inf\n", "sensing.camera.latency = .inf", "must be finite"},
    {"inf_camera_noise", "    noise: 0.5\n", "    noise: .inf\n", "sensing.camera.noise = .inf", "must be finite"},
    {"inf_quantization", "    quantization: 0.25\n", "    quantization: .inf\n", "sensing.camera.quantization = .inf", "must be finite"},
    {"inf_dropout", "    dropout: 0.1\n", "    dropout: .inf\n", "sensing.camera.dropout = .inf", "must be finite"},
    {"inf_force_latency", "    latency: 0.002\n", "    latency: .inf\n", "sensing.force_sensor.latency = .inf", "must be finite"},
    {"inf_force_noise", "    noise: 0.1\n", "    noise: .inf\n", "sensing.force_sensor.noise = .inf", "must be finite"},
    {"inf_cutoff", "    cutoff: 50\n", "    cutoff: .inf\n", "sensing.force_sensor.cutoff = .inf", "must be finite"},
    {"inf_seed", "  seed: 7\n", "  seed: .inf\n", "sensing.seed = .inf", "must be finite"},
    {"inf_divergence_rate", "  divergence_rate: 500\n", "  divergence_rate: .inf\n", "sensing.divergence_rate = .inf", "must be finite"},
    {"nan_camera_rate", "    rate: 30\n", "    rate: .nan\n", "sensing.camera.rate = .nan", "must be finite"},
    // unknown keys and shapes
    {"unknown_sensing_key", "  seed: 7\n", "  seed: 7\n  frame_rate: 30\n", "sensing.frame_rate", "unknown key"},
    {"unknown_camera_key", "    rate: 30\n", "    rate: 30\n    fps: 30\n", "sensing.camera.fps", "unknown key"},
    {"unknown_force_key", "    cutoff: 50\n", "    cutoff: 50\n    delay: 0.002\n", "sensing.force_sensor.delay", "unknown key"},
    {"duplicate_key", "  seed: 7\n", "  seed: 7\n  seed: 8\n", "sensing.seed", "more than once"},
    {"camera_not_a_map",
     "  camera:\n    rate: 30\n    latency: 0.033\n    noise: 0.5\n    quantization: 0.25\n    dropout: 0.1\n",
     "  camera: 30\n", "sensing.camera = 30", "must be a map"},
};

INSTANTIATE_TEST_SUITE_P(Table, ScenarioSensingBadInput,
                         ::testing::ValuesIn(kBadSensing),
                         [](const ::testing::TestParamInfo<BadSensing>& info) { return std::string(info.param.description); });

TEST(ScenarioSensing, SectionThatIsNotAMapIsRejected) {
  const auto problems = problems_of(kFull + "sensing: 1000\n");
  EXPECT_TRUE(has_problem(problems, "sensing = 1000", "must be a map")) << joined(problems);
}

// Every problem at once, one message each.
TEST(ScenarioSensing, EveryProblemIsReported) {
  std::string text = mutate(kWithSensing, "    rate: 30\n", "    rate: -30\n");
  text = mutate(text, "    cutoff: 50\n", "    cutoff: -1\n");
  text = mutate(text, "  seed: 7\n", "  seed: 0.5\n");
  const auto problems = problems_of(text);
  EXPECT_TRUE(has_problem(problems, "sensing.camera.rate = -30", "> 0")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "sensing.force_sensor.cutoff = -1", ">= 0")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "sensing.seed = 0.5", "whole number")) << joined(problems);
}

}  // namespace
