#pragma once
// The scenario files the viewer's tests start it on.
#include <string>

namespace visforce::view::test {

inline std::string scenario_path(const std::string& name) {
  return std::string(VISFORCE_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

}  // namespace visforce::view::test
