// require_built_layers: a scenario that needs an optional layer runs where the layer is built and is
// refused, by key, value and CMake option, where it is not; run_scenario refuses it before any run.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "visforce/config.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/run/availability.hpp"
#include "visforce/run/run_scenario.hpp"

namespace {

using namespace visforce;

const std::string kGainA = VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml";
const std::string kVision = VISFORCE_SOURCE_DIR "/scenarios/vision_30hz.yaml";

// The problems require_built_layers reports, or none.
std::vector<std::string> problems_of(const Scenario& sc) {
  try {
    require_built_layers(sc);
  } catch (const ScenarioError& e) {
    return e.problems();
  }
  return {};
}

const std::string kNoMujoco =
    "simulation.plant = mujoco: needs visforce built with VISFORCE_WITH_MUJOCO=ON (this build has it OFF)";
const std::string kNoVision =
    "camera.source = rendered: needs visforce built with VISFORCE_WITH_VISION=ON (this build has it OFF)";

TEST(Availability, TheAnalyticPlantOnTheModelCameraNeedsNoOptionalLayer) {
  EXPECT_TRUE(problems_of(load_scenario_file(kGainA)).empty());
}

TEST(Availability, TheMujocoPlantNeedsTheMujocoLayer) {
  const std::vector<std::string> p = problems_of(load_scenario_file(kGainA, {"simulation.plant=mujoco"}));
  if (VISFORCE_HAS_MUJOCO) {
    EXPECT_TRUE(p.empty());
  } else {
    EXPECT_EQ(p, std::vector<std::string>{kNoMujoco});
  }
}

TEST(Availability, TheRenderedCameraNeedsTheVisionLayer) {
  const std::vector<std::string> p = problems_of(load_scenario_file(kVision));
  if (VISFORCE_HAS_VISION) {
    EXPECT_TRUE(p.empty());
  } else {
    EXPECT_EQ(p, std::vector<std::string>{kNoVision});
  }
}

// Both at once: every missing layer is named, in the order of the keys above.
TEST(Availability, EveryMissingLayerIsNamedAtOnce) {
  const std::vector<std::string> p = problems_of(load_scenario_file(kVision, {"simulation.plant=mujoco"}));
  std::vector<std::string> expected;
  if (!VISFORCE_HAS_MUJOCO) expected.push_back(kNoMujoco);
  if (!VISFORCE_HAS_VISION) expected.push_back(kNoVision);
  EXPECT_EQ(p, expected);
}

TEST(Availability, RunScenarioRefusesIt) {
  if (VISFORCE_HAS_MUJOCO) GTEST_SKIP() << "built with the mujoco layer: nothing to refuse";
  EXPECT_THROW(run_scenario(load_scenario_file(kGainA, {"simulation.plant=mujoco"})), ScenarioError);
}

TEST(Availability, TheMujocoLayerForACommand) {
  if (VISFORCE_HAS_MUJOCO) {
    EXPECT_NO_THROW(require_mujoco_layer("export-mjcf", "why"));
    return;
  }
  try {
    require_mujoco_layer("export-mjcf", "why");
    FAIL() << "require_mujoco_layer did not throw in a build without the mujoco layer";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.problems(),
              std::vector<std::string>{"export-mjcf: needs visforce built with VISFORCE_WITH_MUJOCO=ON (this build has it OFF): why"});
  }
}

}  // namespace
