#pragma once
// The optional layers a scenario needs, against those this build has (visforce/config.hpp).
#include <string>

#include "visforce/config.hpp"
#include "visforce/sim/scenario.hpp"

namespace visforce {

/// Throws ScenarioError (visforce/io/scenario_file.hpp) listing each key whose value needs a layer
/// this build lacks, with the CMake option that builds it: simulation.plant = mujoco without
/// VISFORCE_WITH_MUJOCO, camera.source = rendered without VISFORCE_WITH_VISION. run_scenario calls
/// it first; in a build with both layers it never throws.
void require_built_layers(const Scenario& scenario);

/// Throws ScenarioError when this build has no mujoco layer: "WHAT: needs visforce built with
/// VISFORCE_WITH_MUJOCO=ON (this build has it OFF)", then `why`.
void require_mujoco_layer(const std::string& what, const std::string& why);

}  // namespace visforce
