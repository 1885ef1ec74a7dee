#include "visforce/run/availability.hpp"

#include <utility>
#include <vector>

#include "visforce/io/scenario_file.hpp"

namespace visforce {
namespace {

std::string not_built(const std::string& what, const char* option) {
  return what + ": needs visforce built with " + option + "=ON (this build has it OFF)";
}

}  // namespace

void require_built_layers(const Scenario& sc) {
  std::vector<std::string> problems;
  if (!VISFORCE_HAS_MUJOCO && sc.plant_kind == SimulationPlant::mujoco) {
    problems.push_back(not_built("simulation.plant = mujoco", "VISFORCE_WITH_MUJOCO"));
  }
  if (!VISFORCE_HAS_VISION && sc.vision.source == CameraSource::rendered) {
    problems.push_back(not_built("camera.source = rendered", "VISFORCE_WITH_VISION"));
  }
  if (!problems.empty()) throw ScenarioError(std::move(problems));
}

void require_mujoco_layer(const std::string& what, const std::string& why) {
  if (!VISFORCE_HAS_MUJOCO) throw ScenarioError({not_built(what, "VISFORCE_WITH_MUJOCO") + ": " + why});
}

}  // namespace visforce
