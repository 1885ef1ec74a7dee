#pragma once
// `--set KEY=VALUE`: overrides applied to the file's tree before it is read.
#include <string>

#include <yaml-cpp/yaml.h>

#include "io/section.hpp"

namespace visforce::scenario_io {

/// Sets the key path of `assignment` ("controller.K_p=[5, 2.5]", "arm.masses[1]=2") in `root`,
/// creating maps on the way; adds a problem instead when the assignment cannot be applied.
void apply_override(YAML::Node& root, const std::string& assignment, Problems& problems);

}  // namespace visforce::scenario_io
