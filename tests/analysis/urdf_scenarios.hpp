#pragma once
// Scenarios of the analysis tests on URDF arms (test_worst_case.cpp, test_chain_margins.cpp).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "visforce/io/scenario_file.hpp"

namespace visforce::test {

/// paper_l2_gain_a with its arm named by the URDF of the same arm (the default arm's lengths and
/// masses, gravity 0), `extra` appended (e.g. a sensing section); its region is the two-link arm's
/// grid, which a URDF arm does not take (the searches and the margins do not use it).
inline Scenario gain_a_on_two_link_urdf(const std::string& extra = "") {
  std::ifstream in(VISFORCE_SOURCE_DIR "/scenarios/paper_l2_gain_a.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string region = "  region:\n    q1: [1.4, 1.7]\n    q2: [-1.7, -1.05]\n    n: [61, 131]\n";
  EXPECT_NE(text.find(region), std::string::npos);
  text.erase(text.find(region), region.size());
  text += "arm:\n  urdf: " VISFORCE_SOURCE_DIR "/models/two_link.urdf\n  base: base_link\n  tip: link2\n"
          "  tool: tool\n  camera: camera_optical\n  gravity: 0\n";
  return load_scenario_text(text + extra);
}

}  // namespace visforce::test
