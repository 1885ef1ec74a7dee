// scenario_keys(): every key path the validator knows, found by running it.
#include <algorithm>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "io/section.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce {

// A section's keys are known only once the reader has been given the section, so the skeleton
// grows to a fixed point: every key recorded so far is set to an empty map and the file read again;
// a key that is a section then records its own keys. The problems the empty maps cause (a value that
// is not a number, a required key missing) are what they are: only the keys are kept.
std::vector<std::string> scenario_keys() {
  YAML::Node skeleton(YAML::NodeType::Map);
  std::vector<std::string> keys;
  for (bool grew = true; grew;) {
    std::vector<std::string> recorded;
    {
      scenario_io::KeyRecorder recorder(recorded);
      try {
        load_scenario_text(YAML::Dump(skeleton));
      } catch (const std::exception&) {
      }
    }
    grew = false;
    for (const std::string& k : recorded) {
      if (std::find(keys.begin(), keys.end(), k) != keys.end()) continue;
      keys.push_back(k);
      grew = true;
      // The parents were recorded (and made maps) before the key: walk down to set it.
      YAML::Node node = skeleton;
      std::string::size_type start = 0;
      for (std::string::size_type dot; (dot = k.find('.', start)) != std::string::npos; start = dot + 1) {
        node.reset(node[k.substr(start, dot - start)]);
      }
      node[k.substr(start)] = YAML::Node(YAML::NodeType::Map);
    }
  }
  return keys;
}

}  // namespace visforce
