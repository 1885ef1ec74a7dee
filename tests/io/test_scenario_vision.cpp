// The rendered camera's keys: camera.source, camera.distortion, camera.assumed_distortion and
// target.appearance. Their defaults (VisionOptions'), the rules of a rendered camera (it needs
// `sensing`; camera.image_size defaults to 640 x 480 and must be [16, 4096] px), every bad value
// named with its key, value and rule, and the dump: the keys appear only for a rendered camera, so a
// model camera's dump is what it was, and a rendered scenario's dump loads to the same scenario.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "io/scenario_texts.hpp"
#include "visforce/io/scenario_file.hpp"

namespace {

using visforce::CameraSource;
using visforce::load_scenario_text;
using visforce::Scenario;
using visforce::scenario_to_yaml;
using visforce::VisionOptions;
using namespace visforce::test;

const std::string kVisionSensing = "sensing:\n  camera:\n    rate: 30\n";

// kFull on the rendered camera, every key of it set, none at its default; each line unique.
const std::string kRendered = mutate(mutate(kFull, "  image_size: [640, 480]\n",
                                            "  image_size: [320, 240]\n"
                                            "  source: rendered\n"
                                            "  distortion: [-0.2, 0.05, 0.001, -0.002, 0.01]\n"
                                            "  assumed_distortion: [-0.1, 0, 0, 0, 0]\n"),
                                     "  position: [0.3, 0.145]\n",
                                     "  position: [0.3, 0.145]\n"
                                     "  appearance:\n"
                                     "    radius: 0.015\n"
                                     "    colour: [0.1, 0.9, 0.3]\n") +
                              kVisionSensing;

TEST(ScenarioVision, DefaultsAreVisionOptions) {
  const Scenario sc = load_scenario_text(kFull);
  const VisionOptions d;
  EXPECT_EQ(sc.vision.source, CameraSource::model);
  EXPECT_EQ(sc.vision.distortion, d.distortion);
  EXPECT_FALSE(sc.vision.assumed_distortion.has_value());
  EXPECT_EQ(sc.vision.appearance.radius, d.appearance.radius);
  EXPECT_EQ(sc.vision.appearance.colour, d.appearance.colour);
  // The header's defaults themselves: a pinhole, the 1 cm disc of the issue.
  EXPECT_EQ(d.distortion, (visforce::LensDistortion{0, 0, 0, 0, 0}));
  EXPECT_EQ(d.appearance.radius, 0.01);
}

TEST(ScenarioVision, EveryKeyIsRead) {
  const Scenario sc = load_scenario_text(kRendered);
  EXPECT_EQ(sc.vision.source, CameraSource::rendered);
  EXPECT_EQ(sc.vision.distortion, (visforce::LensDistortion{-0.2, 0.05, 0.001, -0.002, 0.01}));
  ASSERT_TRUE(sc.vision.assumed_distortion.has_value());
  EXPECT_EQ(*sc.vision.assumed_distortion, (visforce::LensDistortion{-0.1, 0, 0, 0, 0}));
  EXPECT_EQ(sc.vision.assumed(), *sc.vision.assumed_distortion);
  EXPECT_EQ(sc.vision.appearance.radius, 0.015);
  EXPECT_EQ(sc.vision.appearance.colour, (std::array<double, 3>{0.1, 0.9, 0.3}));
  EXPECT_EQ(*sc.plant.camera.image_size, (std::array<double, 2>{320, 240}));
}

// Without assumed_distortion the detector believes the true lens.
TEST(ScenarioVision, AssumedDistortionDefaultsToTheTrueOne) {
  const Scenario sc = load_scenario_text(mutate(kRendered, "  assumed_distortion: [-0.1, 0, 0, 0, 0]\n", ""));
  EXPECT_FALSE(sc.vision.assumed_distortion.has_value());
  EXPECT_EQ(sc.vision.assumed(), sc.vision.distortion);
}

TEST(ScenarioVision, RenderedImageSizeDefaultsTo640By480) {
  const Scenario sc = load_scenario_text(mutate(kRendered, "  image_size: [320, 240]\n", ""));
  ASSERT_TRUE(sc.plant.camera.image_size.has_value());
  EXPECT_EQ(*sc.plant.camera.image_size, visforce::kDefaultRenderedImageSize);
  EXPECT_EQ(*sc.plant.camera.image_size, (std::array<double, 2>{640, 480}));
  // The resolved scenario shows it, and the controller's camera model is the same.
  EXPECT_NE(scenario_to_yaml(sc).find("image_size: [640, 480]"), std::string::npos) << scenario_to_yaml(sc);
  EXPECT_EQ(sc.controller.camera.image_size, sc.plant.camera.image_size);
  // The model camera keeps no image size unless given.
  EXPECT_FALSE(load_scenario_text(mutate(kFull, "  image_size: [640, 480]\n", "")).plant.camera.image_size);
}

TEST(ScenarioVision, OverrideSwitchesTheSource) {
  const Scenario model = load_scenario_text(kRendered, {"camera.source=model"});
  EXPECT_EQ(model.vision.source, CameraSource::model);
  const Scenario rendered = load_scenario_text(kFull + kVisionSensing, {"camera.source=rendered"});
  EXPECT_EQ(rendered.vision.source, CameraSource::rendered);
}

// The keys are read with a model camera too (so that --set camera.source=model keeps a rendered
// file valid), and have no effect there.
TEST(ScenarioVision, ModelCameraAcceptsTheRenderedKeys) {
  const Scenario sc = load_scenario_text(kRendered, {"camera.source=model"});
  EXPECT_EQ(sc.vision.appearance.radius, 0.015);
  EXPECT_EQ(sc.vision.distortion[0], -0.2);
}

TEST(ScenarioVision, RenderedNeedsSensing) {
  const std::string text = kRendered.substr(0, kRendered.size() - kVisionSensing.size());
  const auto problems = problems_of(text);
  EXPECT_TRUE(has_problem(problems, "camera.source = rendered", "needs a `sensing` section")) << joined(problems);
  EXPECT_TRUE(has_problem(problems, "camera.source = rendered", "sensing.camera.rate")) << joined(problems);
}

// --- bad input ---------------------------------------------------------------------------------

struct BadVision {
  const char* description;
  const char* find;  // a line of kRendered
  const char* replace;
  const char* key;   // the key path with its value, as the message must name it
  const char* rule;
};

void PrintTo(const BadVision& c, std::ostream* os) { *os << c.description; }

class ScenarioVisionBadInput : public ::testing::TestWithParam<BadVision> {};

TEST_P(ScenarioVisionBadInput, IsRejectedNamingTheKeyTheValueAndTheRule) {
  const BadVision& c = GetParam();
  const auto problems = problems_of(mutate(kRendered, c.find, c.replace));
  EXPECT_TRUE(has_problem(problems, c.key, c.rule))
      << "no message names \"" << c.key << "\" with \"" << c.rule << "\"; got:\n" << joined(problems);
}

const char* kSource = "  source: rendered\n";
const char* kDistortion = "  distortion: [-0.2, 0.05, 0.001, -0.002, 0.01]\n";
const char* kAssumed = "  assumed_distortion: [-0.1, 0, 0, 0, 0]\n";
const char* kSize = "  image_size: [320, 240]\n";
const char* kRadius = "    radius: 0.015\n";
const char* kColour = "    colour: [0.1, 0.9, 0.3]\n";

const BadVision kBadVision[] = {
    {"unknown_source", kSource, "  source: photo\n", "camera.source = photo", "must be one of model | rendered"},
    {"source_not_a_string", kSource, "  source: [1]\n", "camera.source = [1]", "must be a string"},
    {"short_distortion", kDistortion, "  distortion: [0, 0, 0, 0]\n", "camera.distortion = [0, 0, 0, 0]",
     "must be a list of 5 numbers"},
    {"long_distortion", kDistortion, "  distortion: [0, 0, 0, 0, 0, 0]\n", "camera.distortion = [0, 0, 0, 0, 0, 0]",
     "must be a list of 5 numbers"},
    {"scalar_distortion", kDistortion, "  distortion: 0.1\n", "camera.distortion = 0.1", "must be a list of 5 numbers"},
    {"nan_distortion", kDistortion, "  distortion: [0, .nan, 0, 0, 0]\n", "camera.distortion[1] = .nan", "must be finite"},
    {"inf_distortion", kDistortion, "  distortion: [0, 0, 0, 0, .inf]\n", "camera.distortion[4] = .inf", "must be finite"},
    {"string_distortion", kDistortion, "  distortion: [0, 0, k, 0, 0]\n", "camera.distortion[2] = k", "must be a number"},
    {"short_assumed", kAssumed, "  assumed_distortion: [0]\n", "camera.assumed_distortion = [0]",
     "must be a list of 5 numbers"},
    {"inf_assumed", kAssumed, "  assumed_distortion: [.inf, 0, 0, 0, 0]\n", "camera.assumed_distortion[0] = .inf",
     "must be finite"},
    {"small_image", kSize, "  image_size: [8, 240]\n", "camera.image_size[0] = 8", "must be in [16, 4096] px"},
    {"large_image", kSize, "  image_size: [320, 5000]\n", "camera.image_size[1] = 5000", "MuJoCo's offscreen buffer"},
    {"fractional_image", kSize, "  image_size: [320.5, 240]\n", "camera.image_size[0] = 320.5", "must be a whole number"},
    {"zero_radius", kRadius, "    radius: 0\n", "target.appearance.radius = 0", "must be > 0"},
    {"negative_radius", kRadius, "    radius: -0.01\n", "target.appearance.radius = -0.01", "must be > 0"},
    {"inf_radius", kRadius, "    radius: .inf\n", "target.appearance.radius = .inf", "must be finite"},
    {"colour_above_one", kColour, "    colour: [0.1, 1.5, 0.3]\n", "target.appearance.colour[1] = 1.5", "must lie in [0, 1]"},
    {"colour_below_zero", kColour, "    colour: [-0.1, 0.5, 0.3]\n", "target.appearance.colour[0] = -0.1", "must lie in [0, 1]"},
    {"colour_nan", kColour, "    colour: [0.1, 0.5, .nan]\n", "target.appearance.colour[2] = .nan", "must be finite"},
    {"colour_of_two", kColour, "    colour: [0.1, 0.5]\n", "target.appearance.colour = [0.1, 0.5]", "must be a list of 3 numbers"},
    {"unknown_appearance_key", kRadius, "    radius: 0.015\n    shape: disc\n", "target.appearance.shape", "unknown key"},
    {"unknown_camera_key", kSource, "  source: rendered\n  lens: fisheye\n", "camera.lens", "unknown key"},
    {"appearance_not_a_map", "  appearance:\n    radius: 0.015\n    colour: [0.1, 0.9, 0.3]\n", "  appearance: red\n",
     "target.appearance = red", "must be a map"},
};

INSTANTIATE_TEST_SUITE_P(Table, ScenarioVisionBadInput, ::testing::ValuesIn(kBadVision),
                         [](const ::testing::TestParamInfo<BadVision>& info) { return std::string(info.param.description); });

// The image-size bounds hold for the rendered camera only: a model camera may be any size.
TEST(ScenarioVision, ModelCameraImageMayBeAnySize) {
  const Scenario sc = load_scenario_text(kFull, {"camera.image_size=[8, 5000]"});
  EXPECT_EQ(*sc.plant.camera.image_size, (std::array<double, 2>{8, 5000}));
  EXPECT_NO_THROW(load_scenario_text(kRendered, {"camera.image_size=[16, 4096]"}));
}

// --- the dump ----------------------------------------------------------------------------------

TEST(ScenarioVision, ModelCameraDumpHasNoneOfTheKeys) {
  for (const std::string& text : {kFull, kFull + kVisionSensing, kRendered}) {
    const std::string dump = scenario_to_yaml(load_scenario_text(text, {"camera.source=model"}));
    for (const char* key : {"source:", "distortion", "appearance", "colour", "radius"}) {
      EXPECT_EQ(dump.find(key), std::string::npos) << key << " in\n" << dump;
    }
  }
}

// The shipped scenarios on the model camera dump none of the keys either (their dumps stay as they
// were before the rendered camera; scripts/compare-outputs.sh checks them byte for byte).
TEST(ScenarioVision, ShippedModelScenariosDumpNoneOfTheKeys) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(source_dir() + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    if (names_spatial_task(e.path().string())) continue;  // three-dimensional: test_scenario_spatial.cpp
    const Scenario sc = visforce::load_scenario_file(e.path().string());
    if (sc.vision.source != CameraSource::model) continue;
    ++n;
    const std::string dump = scenario_to_yaml(sc);
    for (const char* key : {"source:", "distortion", "appearance"}) {
      EXPECT_EQ(dump.find(key), std::string::npos) << e.path() << ": " << key;
    }
  }
  EXPECT_GE(n, 3);
}

TEST(ScenarioVision, RenderedDumpLoadsToTheSameScenario) {
  for (const std::string& text : {kRendered, mutate(kRendered, kAssumed, "")}) {
    const Scenario sc = load_scenario_text(text);
    const std::string dump = scenario_to_yaml(sc);
    Scenario back;
    try {
      back = load_scenario_text(dump);
    } catch (const visforce::ScenarioError& e) {
      FAIL() << "the dump does not load:\n" << joined(e.problems()) << dump;
    }
    EXPECT_EQ(scenario_to_yaml(back), dump);
    EXPECT_EQ(back.vision.source, sc.vision.source);
    EXPECT_EQ(back.vision.distortion, sc.vision.distortion);
    EXPECT_EQ(back.vision.assumed_distortion, sc.vision.assumed_distortion);
    EXPECT_EQ(back.vision.appearance.radius, sc.vision.appearance.radius);
    EXPECT_EQ(back.vision.appearance.colour, sc.vision.appearance.colour);
    EXPECT_EQ(back.plant.camera.image_size, sc.plant.camera.image_size);
  }
}

// The shipped rendered scenario: vision_30hz is camera_30hz with the rendered camera of 640 x 480.
TEST(ScenarioVision, ShippedVision30HzIsCamera30HzRendered) {
  const Scenario v = visforce::load_scenario_file(source_dir() + "/scenarios/vision_30hz.yaml");
  EXPECT_EQ(v.vision.source, CameraSource::rendered);
  ASSERT_TRUE(v.sensing.has_value());
  EXPECT_EQ(v.sensing->camera.rate, 30);
  EXPECT_EQ(v.sensing->camera.latency, 0.033);
  EXPECT_EQ(v.sensing->control_rate, 1000);
  const Scenario c = visforce::load_scenario_file(source_dir() + "/scenarios/camera_30hz.yaml",
                                                  {"name=vision_30hz", "camera.source=rendered",
                                                   "camera.image_size=[640, 480]"});
  EXPECT_EQ(scenario_to_yaml(v), scenario_to_yaml(c));
}

}  // namespace
