#pragma once
// The scenario texts and message helpers shared by the tests of the scenario reader.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "visforce/io/scenario_file.hpp"

namespace visforce::test {

// Every key of the schema given explicitly; each line is unique, so a test case can find it and
// replace it. The values are those of paper_stability plus the optional sections.
inline const std::string kFull = R"(name: full_test
arm:
  lengths: [0.3, 0.3]
  masses: [1.0, 1.0]
  com: [0.15, 0.15]
  inertia: [0.0075, 0.0075]
  gravity: 0.0
camera:
  focal_length: 1000.0
  depth: 0.5
  image_size: [640, 480]
wall:
  stiffness: [200.0, 0.0]
  rest_point: [0.3, 0.0]
  contact: bilateral
target:
  motion: static
  position: [0.3, 0.145]
disturbance:
  force: [0.5, -0.3]
  interval: [1.0, 1.5]
controller:
  desired_force: 18.0
  desired_image: 0.0
  K_xi: [0.1, 0.1]
  K_p: [1.0, 0.1]
  K_Fc: [10.0, 0.1]
  target_velocity: known
initial:
  q: [1.5707963267948966, -1.5707963267948966]
  dq: [0.0, 0.0]
simulation:
  duration: 10.0
  output_rate: 1000
  integrator: dopri5
  rtol: 1.0e-9
  atol: 1.0e-12
  step: 1.0e-4
analysis:
  eps_xi: [2.0, 2.0]
  eps_s: [0.25, 0.01]
  gamma: 5.54
)";

// Only the required keys; the arm's lengths and masses are not the defaults so that the derived
// defaults (com = l/2, inertia = m l^2 / 12) are distinguishable from the built-in values.
inline const std::string kMinimal = R"(name: minimal
arm:
  lengths: [0.4, 0.2]
  masses: [2.0, 3.0]
wall:
  stiffness: [150.0, 0.0]
  rest_point: [0.35, 0.0]
target:
  motion: line
  position: [0.3, 0.1]
  velocity: [0.0, 0.05]
controller:
  desired_force: 10.0
  K_xi: [0.1, 0.1]
  K_p: [1.0, 0.1]
  K_Fc: [10.0, 0.1]
initial:
  q: [1.2, -1.0]
simulation:
  duration: 3.0
)";

inline std::string source_dir() { return VISFORCE_SOURCE_DIR; }

// Replaces the single occurrence of `find` in `text` by `replace`; fails the test when `find`
// does not occur exactly once (a case whose mutation silently does nothing would test nothing).
inline std::string mutate(const std::string& text, const std::string& find, const std::string& replace) {
  if (find.empty()) return text;
  const auto pos = text.find(find);
  EXPECT_NE(pos, std::string::npos) << "mutation target not found: " << find;
  if (pos == std::string::npos) return text;
  EXPECT_EQ(text.find(find, pos + 1), std::string::npos) << "mutation target not unique: " << find;
  std::string out = text;
  out.replace(pos, find.size(), replace);
  return out;
}

inline std::string joined(const std::vector<std::string>& problems) {
  std::string out;
  for (const auto& p : problems) out += "  " + p + "\n";
  return out;
}

// The problems a load reports; an empty list (and a test failure) when it does not throw.
inline std::vector<std::string> problems_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    load_scenario_text(yaml, overrides);
  } catch (const ScenarioError& e) {
    EXPECT_FALSE(e.problems().empty()) << "ScenarioError without problems";
    return e.problems();
  }
  ADD_FAILURE() << "expected ScenarioError, the scenario was accepted:\n" << yaml;
  return {};
}

// Whether one single message names both the key path and the rule.
inline bool has_problem(const std::vector<std::string>& problems, const std::string& key, const std::string& rule) {
  return std::any_of(problems.begin(), problems.end(), [&](const std::string& p) {
    return p.find(key) != std::string::npos && p.find(rule) != std::string::npos;
  });
}

}  // namespace visforce::test
