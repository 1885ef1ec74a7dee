#pragma once
// Three-dimensional scenario files: `task: {space: spatial, ...}` and an arm from URDF
// (docs/three-d.md, "Scenario files"), validated as strictly as planar ones.
#include <string>
#include <vector>

#include "visforce/io/scenario_file.hpp"
#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/spatial/spatial_scenario.hpp"

namespace visforce {

/// Reads, overrides (`--set` strings, as load_scenario_file) and validates a three-dimensional
/// scenario, its bases merged first. Throws ScenarioError listing every problem.
SpatialScenario load_spatial_scenario_file(const std::string& path, const std::vector<std::string>& overrides = {});
/// The same from YAML text, which names no base; a relative arm.urdf is taken as given (as from the
/// working folder). A run's resolved scenario (summary.json's, as scenario_yaml_of writes it) reads
/// back this way: its urdf is absolute.
SpatialScenario load_spatial_scenario_text(const std::string& yaml, const std::vector<std::string>& overrides = {});

}  // namespace visforce
#endif
