// scenario_keys(): the validator's key paths, found by running it; the fixture that sets every key
// and the scenario format's reference (docs/scenario-format.md) are checked against them, so that
// neither can lose or invent a key.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "visforce/io/scenario_file.hpp"

namespace {

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every key path of a YAML map ("analysis.region.q1"), sections included.
void paths_of(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& kv : n) {
    const std::string path = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    out.insert(path);
    if (kv.second.IsMap()) paths_of(kv.second, path, out);
  }
}

std::set<std::string> known() {
  const std::vector<std::string> keys = visforce::scenario_keys();
  return {keys.begin(), keys.end()};
}

TEST(ScenarioKeys, EachOnceWithTheSectionsAndTheirKeys) {
  const std::vector<std::string> keys = visforce::scenario_keys();
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), keys.size()) << "a key path twice";
  // A few from each depth, written out by hand from the format's description.
  for (const char* k : {"name", "arm.masses", "sensing", "sensing.camera.latency", "sensing.force_sensor.cutoff",
                        "controller.observer.model", "target.appearance.colour", "analysis.region.min_det",
                        "analysis.margins.control_rates", "simulation.mujoco_integrator"}) {
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  }
}

// tests/io/every_key.yaml sets every key the dump writes: each must be one the validator knows.
TEST(ScenarioKeys, TheEveryKeyFixtureHoldsKnownKeysOnly) {
  std::set<std::string> fixture;
  paths_of(YAML::LoadFile(std::string(VISFORCE_SOURCE_DIR) + "/tests/io/every_key.yaml"), "", fixture);
  const std::set<std::string> keys = known();
  for (const std::string& k : fixture) EXPECT_TRUE(keys.count(k)) << k;
}

// The reference block of docs/scenario-format.md (its first ```yaml block) names exactly the keys
// the validator knows: a key added to a reader and not documented, or documented and not read, fails.
TEST(ScenarioKeys, TheFormatsReferenceNamesEveryKeyAndNoOther) {
  const std::string doc = text_of(std::string(VISFORCE_SOURCE_DIR) + "/docs/scenario-format.md");
  // Found with find, not std::regex: libstdc++'s regex recurses per character and overflows the
  // stack on a page this long under AddressSanitizer.
  const auto open = doc.find("```yaml\n");
  ASSERT_NE(open, std::string::npos) << "no ```yaml block";
  const auto begin = open + 8;
  const auto close = doc.find("\n```", begin);
  ASSERT_NE(close, std::string::npos) << "the ```yaml block is not closed";
  std::set<std::string> documented;
  paths_of(YAML::Load(doc.substr(begin, close + 1 - begin)), "", documented);
  const std::set<std::string> keys = known();
  for (const std::string& k : keys) EXPECT_TRUE(documented.count(k)) << k << ": read, not documented";
  for (const std::string& k : documented) EXPECT_TRUE(keys.count(k)) << k << ": documented, not read";
}

}  // namespace
