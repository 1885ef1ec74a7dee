// The controller's `image` and `observer` keys (target_velocity: estimated): every key is read and
// has the documented default; each bad value, observer or image: predicted without estimated,
// observer.rate beside `sensing` and initial_acceleration_std with the cv model are rejected naming
// the key, the value and the rule, once each and all at once; the dump of an estimated scenario
// loads back to the same dump.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/scenario_texts.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using visforce::ImageSource;
using visforce::load_scenario_text;
using visforce::MotionModel;
using visforce::ObserverParameters;
using visforce::Scenario;
using visforce::ScenarioError;
using visforce::scenario_to_yaml;
using visforce::TargetVelocity;
using namespace visforce::test;

const std::string kKnownLine = "  target_velocity: known\n";

// Every key of the estimated loop set, each line unique in the text, none at its default.
const std::string kObserver = R"(  target_velocity: estimated
  image: predicted
  observer:
    model: ca
    process_noise: 2.5
    measurement_noise: 0.0002
    depth: 0.45
    initial_velocity_std: 0.5
    initial_acceleration_std: 4
    rate: 60
)";

const std::string kEstimated = mutate(kFull, kKnownLine, kObserver);

// The same with a 1 kHz controller and a 30 Hz camera: observer.rate is then the camera's.
const std::string kObserverSensing = "sensing:\n  control_rate: 1000\n  camera:\n    rate: 30\n    latency: 0.033\n";

TEST(ScenarioObserver, EveryKeyIsRead) {
  const Scenario sc = load_scenario_text(kEstimated);
  EXPECT_EQ(sc.controller.target_velocity, TargetVelocity::estimated);
  EXPECT_EQ(sc.controller.image, ImageSource::predicted);
  const ObserverParameters& o = sc.controller.observer;
  EXPECT_EQ(o.model, MotionModel::ca);
  EXPECT_EQ(o.process_noise, 2.5);
  EXPECT_EQ(o.measurement_noise, 0.0002);
  EXPECT_EQ(o.depth, 0.45);
  EXPECT_EQ(o.initial_velocity_std, 0.5);
  EXPECT_EQ(o.initial_acceleration_std, 4);
  EXPECT_EQ(o.rate, 60);
}

// The defaults README.md states: cv, q = 1e-3 m²/s³ (ca: 1e-2 m²/s⁵), σ_m and ẑ_wo from the camera (absent), σ_v0 = 1 m/s,
// σ_a0 = 10 m/s², 30 Hz, image: frame. Written out here rather than taken from ObserverParameters,
// so that a changed default fails until the documentation says so.
TEST(ScenarioObserver, OmittedKeysTakeTheDocumentedDefaults) {
  for (const std::string& text : {mutate(kFull, kKnownLine, "  target_velocity: estimated\n"),
                                  mutate(kFull, kKnownLine, "  target_velocity: estimated\n  observer: {}\n")}) {
    const Scenario sc = load_scenario_text(text);
    EXPECT_EQ(sc.controller.image, ImageSource::frame);
    const ObserverParameters& o = sc.controller.observer;
    EXPECT_EQ(o.model, MotionModel::cv);
    EXPECT_FALSE(o.process_noise.has_value());
    EXPECT_EQ(process_noise_of(o), 1e-3);
    EXPECT_FALSE(o.measurement_noise.has_value());
    EXPECT_FALSE(o.depth.has_value());
    EXPECT_EQ(o.initial_velocity_std, 1.0);
    EXPECT_EQ(o.initial_acceleration_std, 10.0);
    EXPECT_EQ(o.rate, 30.0);
  }
  // ca without initial_acceleration_std takes its default too.
  const Scenario ca = load_scenario_text(mutate(kFull, kKnownLine, "  target_velocity: estimated\n  observer:\n    model: ca\n"));
  EXPECT_EQ(ca.controller.observer.initial_acceleration_std, 10.0);
  EXPECT_EQ(process_noise_of(ca.controller.observer), 1e-2);
}

TEST(ScenarioObserver, OverridesCreateAndChangeTheSection) {
  const Scenario sc = load_scenario_text(
      kFull, {"controller.target_velocity=estimated", "controller.image=predicted", "controller.observer.model=ca",
              "controller.observer.process_noise=0.25", "controller.observer.rate=120"});
  EXPECT_EQ(sc.controller.image, ImageSource::predicted);
  EXPECT_EQ(sc.controller.observer.model, MotionModel::ca);
  EXPECT_EQ(sc.controller.observer.process_noise, 0.25);
  EXPECT_EQ(sc.controller.observer.rate, 120);
}

// --- the dump ------------------------------------------------------------------------------------

// dump → load → dump gives the same text, and the values read back exactly.
void expect_observer_round_trip(const std::string& label, const Scenario& sc) {
  const std::string dump = scenario_to_yaml(sc);
  Scenario back;
  try {
    back = load_scenario_text(dump);
  } catch (const ScenarioError& e) {
    ADD_FAILURE() << label << ": the dump does not load:\n" << joined(e.problems()) << dump;
    return;
  }
  EXPECT_EQ(scenario_to_yaml(back), dump) << label;
  const ObserverParameters &a = back.controller.observer, &b = sc.controller.observer;
  EXPECT_EQ(back.controller.target_velocity, TargetVelocity::estimated) << label;
  EXPECT_EQ(back.controller.image, sc.controller.image) << label;
  EXPECT_EQ(a.model, b.model) << label;
  // The dump writes q resolved: a default comes back as the number it stood for.
  EXPECT_EQ(process_noise_of(a), process_noise_of(b)) << label;
  EXPECT_EQ(a.measurement_noise, b.measurement_noise) << label;
  EXPECT_EQ(a.depth, b.depth) << label;
  EXPECT_EQ(a.initial_velocity_std, b.initial_velocity_std) << label;
  // Written only where they act (DumpWritesOnlyWhatActs).
  if (b.model == MotionModel::ca) {
    EXPECT_EQ(a.initial_acceleration_std, b.initial_acceleration_std) << label;
  }
  if (!sc.sensing) {
    EXPECT_EQ(a.rate, b.rate) << label;
  }
}

// The sampled variant of kEstimated: without observer.rate, with kObserverSensing.
std::string sampled_text() { return mutate(mutate(kEstimated, "    rate: 60\n", ""), "  gamma: 5.54\n", "  gamma: 5.54\n" + kObserverSensing); }

TEST(ScenarioObserver, DumpRoundTrips) {
  expect_observer_round_trip("every key", load_scenario_text(kEstimated));
  expect_observer_round_trip("defaults", load_scenario_text(mutate(kFull, kKnownLine, "  target_velocity: estimated\n")));
  expect_observer_round_trip("sampled", load_scenario_text(sampled_text()));
  expect_observer_round_trip("cv", load_scenario_text(mutate(mutate(kEstimated, "    model: ca\n", "    model: cv\n"),
                                                    "    initial_acceleration_std: 4\n", "")));
  // Values without a short decimal form and extreme magnitudes.
  expect_observer_round_trip("awkward values",
                    load_scenario_text(kEstimated, {"controller.observer.process_noise=0.30000000000000004",
                                                    "controller.observer.measurement_noise=1e-300",
                                                    "controller.observer.depth=0.3333333333333333",
                                                    "controller.observer.rate=1e+20"}));
}

// The lines of the dump's controller.observer block.
std::string observer_block(const std::string& dump) {
  const std::string head = "  observer:\n";
  const auto start = dump.find(head);
  if (start == std::string::npos) return {};
  auto end = start + head.size();
  while (end < dump.size() && dump.compare(end, 4, "    ") == 0) end = dump.find('\n', end) + 1;
  return dump.substr(start + head.size(), end - start - head.size());
}

// The dump writes each key only where it acts: no observer or image for the other loops, no rate
// with sensing, no initial_acceleration_std for cv, no measurement_noise or depth when they come
// from the camera.
TEST(ScenarioObserver, DumpWritesOnlyWhatActs) {
  const std::string known = scenario_to_yaml(load_scenario_text(kFull));
  EXPECT_EQ(known.find("observer"), std::string::npos) << known;
  EXPECT_EQ(known.find("\n  image: "), std::string::npos) << known;
  const std::string every = observer_block(scenario_to_yaml(load_scenario_text(kEstimated)));
  for (const char* key : {"model", "process_noise", "measurement_noise", "depth", "initial_velocity_std",
                          "initial_acceleration_std", "rate"}) {
    EXPECT_NE(every.find(std::string("    ") + key + ": "), std::string::npos) << key << " in\n" << every;
  }
  const std::string sampled = observer_block(scenario_to_yaml(load_scenario_text(sampled_text())));
  EXPECT_NE(sampled.find("    model: ca\n"), std::string::npos) << sampled;
  EXPECT_EQ(sampled.find("rate"), std::string::npos) << sampled;
  const std::string dump = scenario_to_yaml(load_scenario_text(mutate(kFull, kKnownLine, "  target_velocity: estimated\n")));
  EXPECT_NE(dump.find("  image: frame\n"), std::string::npos) << dump;
  const std::string defaults = observer_block(dump);
  EXPECT_NE(defaults.find("    model: cv\n"), std::string::npos) << defaults;
  EXPECT_NE(defaults.find("    rate: 30\n"), std::string::npos) << defaults;
  for (const char* key : {"initial_acceleration_std", "measurement_noise", "depth"}) {
    EXPECT_EQ(defaults.find(key), std::string::npos) << key << " in\n" << defaults;
  }
}

// --- bad input -----------------------------------------------------------------------------------

struct BadObserver {
  const char* description;
  const char* find;  // a line of kEstimated
  const char* replace;
  const char* key;   // the key path with its value, as the message must name it
  const char* rule;
};

void PrintTo(const BadObserver& c, std::ostream* os) { *os << c.description; }

class ScenarioObserverBadInput : public ::testing::TestWithParam<BadObserver> {};

TEST_P(ScenarioObserverBadInput, IsRejectedNamingTheKeyTheValueAndTheRule) {
  const BadObserver& c = GetParam();
  const auto problems = problems_of(mutate(kEstimated, c.find, c.replace));
  EXPECT_TRUE(has_problem(problems, c.key, c.rule))
      << "no message names \"" << c.key << "\" with \"" << c.rule << "\"; got:\n" << joined(problems);
}

const BadObserver kBadObserver[] = {
    // names
    {"bad_model", "    model: ca\n", "    model: constant_velocity\n", "controller.observer.model = constant_velocity",
     "must be one of"},
    {"bad_image", "  image: predicted\n", "  image: estimate\n", "controller.image = estimate", "must be one of"},
    {"bad_target_velocity", "  target_velocity: estimated\n", "  target_velocity: observed\n",
     "controller.target_velocity = observed", "must be one of"},
    // keys
    {"unknown_key", "    rate: 60\n", "    rate: 60\n    frame_rate: 60\n", "controller.observer.frame_rate", "unknown key"},
    {"duplicate_key", "    rate: 60\n", "    rate: 60\n    rate: 30\n", "controller.observer.rate", "more than once"},
    {"not_a_map", "  observer:\n", "  observer: cv\n  unused:\n", "controller.observer = cv", "must be a map"},
    // non-positive
    {"zero_process_noise", "    process_noise: 2.5\n", "    process_noise: 0\n", "controller.observer.process_noise = 0", "must be > 0"},
    {"negative_process_noise", "    process_noise: 2.5\n", "    process_noise: -1\n", "controller.observer.process_noise = -1",
     "must be > 0"},
    {"zero_measurement_noise", "    measurement_noise: 0.0002\n", "    measurement_noise: 0\n",
     "controller.observer.measurement_noise = 0", "must be > 0"},
    {"negative_measurement_noise", "    measurement_noise: 0.0002\n", "    measurement_noise: -0.001\n",
     "controller.observer.measurement_noise = -0.001", "must be > 0"},
    {"zero_depth", "    depth: 0.45\n", "    depth: 0\n", "controller.observer.depth = 0", "must be > 0"},
    {"negative_depth", "    depth: 0.45\n", "    depth: -0.5\n", "controller.observer.depth = -0.5", "must be > 0"},
    {"zero_velocity_std", "    initial_velocity_std: 0.5\n", "    initial_velocity_std: 0\n",
     "controller.observer.initial_velocity_std = 0", "must be > 0"},
    {"negative_acceleration_std", "    initial_acceleration_std: 4\n", "    initial_acceleration_std: -4\n",
     "controller.observer.initial_acceleration_std = -4", "must be > 0"},
    {"zero_rate", "    rate: 60\n", "    rate: 0\n", "controller.observer.rate = 0", "must be > 0"},
    {"negative_rate", "    rate: 60\n", "    rate: -30\n", "controller.observer.rate = -30", "must be > 0"},
    // non-finite
    {"inf_process_noise", "    process_noise: 2.5\n", "    process_noise: .inf\n", "controller.observer.process_noise = .inf",
     "must be finite"},
    {"nan_measurement_noise", "    measurement_noise: 0.0002\n", "    measurement_noise: .nan\n",
     "controller.observer.measurement_noise = .nan", "must be finite"},
    {"inf_depth", "    depth: 0.45\n", "    depth: .inf\n", "controller.observer.depth = .inf", "must be finite"},
    {"nan_velocity_std", "    initial_velocity_std: 0.5\n", "    initial_velocity_std: .nan\n",
     "controller.observer.initial_velocity_std = .nan", "must be finite"},
    {"inf_acceleration_std", "    initial_acceleration_std: 4\n", "    initial_acceleration_std: .inf\n",
     "controller.observer.initial_acceleration_std = .inf", "must be finite"},
    {"inf_rate", "    rate: 60\n", "    rate: .inf\n", "controller.observer.rate = .inf", "must be finite"},
    {"huge_rate", "    rate: 60\n", "    rate: 1e400\n", "controller.observer.rate = 1e400", "out of range"},
    {"string_rate", "    rate: 60\n", "    rate: sixty\n", "controller.observer.rate = sixty", "must be a number"},
    {"quoted_depth", "    depth: 0.45\n", "    depth: \"0.45\"\n", "controller.observer.depth = \"0.45\"", "not a quoted string"},
    // keys out of place
    {"acceleration_std_with_cv", "    model: ca\n", "    model: cv\n", "controller.observer.initial_acceleration_std = 4",
     "applies to model ca only"},
    {"rate_with_sensing", "  gamma: 5.54\n",
     "  gamma: 5.54\nsensing:\n  control_rate: 1000\n  camera:\n    rate: 30\n    latency: 0.033\n",
     "controller.observer.rate = 60", "the camera's rate is sensing.camera.rate"},
    {"rate_with_empty_sensing", "  gamma: 5.54\n", "  gamma: 5.54\nsensing: {}\n", "controller.observer.rate = 60",
     "applies only without sensing"},
    {"predicted_with_unknown", "  target_velocity: estimated\n", "  target_velocity: unknown\n", "controller.image = predicted",
     "needs controller.target_velocity = estimated"},
};

INSTANTIATE_TEST_SUITE_P(Table, ScenarioObserverBadInput, ::testing::ValuesIn(kBadObserver),
                         [](const ::testing::TestParamInfo<BadObserver>& info) { return std::string(info.param.description); });

// How many messages mention `text`.
std::size_t count(const std::vector<std::string>& problems, const std::string& text) {
  return static_cast<std::size_t>(std::count_if(problems.begin(), problems.end(),
                                                [&](const std::string& p) { return p.find(text) != std::string::npos; }));
}

// image: predicted without estimated is both the reader's rule and the controller's constructor's:
// one message, not two.
TEST(ScenarioObserver, PredictedWithoutEstimatedIsReportedOnce) {
  for (const char* loop : {"known", "unknown"}) {
    const auto problems = problems_of(mutate(kFull, kKnownLine, std::string("  target_velocity: ") + loop + "\n  image: predicted\n"));
    EXPECT_EQ(problems.size(), 1u) << joined(problems);
    EXPECT_EQ(count(problems, "controller.image"), 1u) << joined(problems);
    EXPECT_TRUE(has_problem(problems, "controller.image = predicted", "needs controller.target_velocity = estimated"))
        << joined(problems);
  }
}

// The observer section may stand beside any loop (a sweep over target_velocity keeps one base); its
// keys are still checked, and only the estimated loop's dump writes it.
TEST(ScenarioObserver, ObserverSectionBesideAnotherLoopIsCheckedButNotUsed) {
  const Scenario sc = load_scenario_text(mutate(kFull, kKnownLine, "  target_velocity: known\n  observer:\n    model: ca\n"));
  EXPECT_EQ(sc.controller.observer.model, MotionModel::ca);
  EXPECT_FALSE(scenario_to_json(sc)["controller"].contains("observer"));
  const auto problems =
      problems_of(mutate(kFull, kKnownLine, "  target_velocity: unknown\n  observer:\n    process_noise: -1\n"));
  EXPECT_TRUE(has_problem(problems, "controller.observer.process_noise = -1", "must be > 0")) << joined(problems);
}

// A misspelt target_velocity is one problem: image and observer are not judged against the default
// it fell back to.
TEST(ScenarioObserver, MisspeltTargetVelocityIsItsOwnProblem) {
  const auto problems = problems_of(mutate(kEstimated, "  target_velocity: estimated\n", "  target_velocity: estimate\n"));
  EXPECT_EQ(problems.size(), 1u) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "controller.target_velocity = estimate", "must be one of")) << joined(problems);
}

// Every problem at once, one message each, and the controller's own check is not run on top.
TEST(ScenarioObserver, EveryProblemIsReported) {
  std::string text = mutate(kEstimated, "    process_noise: 2.5\n", "    process_noise: -2\n");
  text = mutate(text, "    depth: 0.45\n", "    depth: .nan\n");
  text = mutate(text, "    model: ca\n", "    model: jerk\n");
  text = mutate(text, "    rate: 60\n", "    rate: 0\n    typo: 1\n");
  text = mutate(text, "  gamma: 5.54\n", "  gamma: 5.54\n" + kObserverSensing);
  const auto problems = problems_of(text);
  // rate = 0 breaks two rules: two messages.
  EXPECT_TRUE(has_problem(problems, "controller.observer.process_noise = -2", "must be > 0")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "controller.observer.depth = .nan", "must be finite")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "controller.observer.model = jerk", "must be one of cv | ca")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "controller.observer.rate = 0", "must be > 0")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "controller.observer.rate = 0", "applies only without sensing")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "controller.observer.typo", "unknown key")) << joined(problems);
  EXPECT_EQ(problems.size(), 6u) << joined(problems);
}

// The command line: exit 2 with the messages on stderr.
TEST(ScenarioObserver, CommandLineExitsTwo) {
  const std::string path = ::testing::TempDir() + "observer_bad.yaml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    const std::string text = mutate(kEstimated, "    rate: 60\n", "    rate: -1\n");
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  const std::string err = ::testing::TempDir() + "observer_bad.err";
  const int rc = std::system((std::string(VISFORCE_CLI) + " validate " + path + " > /dev/null 2> " + err).c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  std::FILE* f = std::fopen(err.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string text(4096, '\0');
  text.resize(std::fread(text.data(), 1, text.size(), f));
  std::fclose(f);
  EXPECT_NE(text.find("controller.observer.rate = -1: must be > 0"), std::string::npos) << text;
}

}  // namespace
