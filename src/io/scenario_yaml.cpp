// Scenario files: the whole file with its bases merged in (scenario_base.cpp) and the overrides
// applied, read section by section; and the resolved scenario written back as YAML.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <optional>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "core/format.hpp"
#include "io/overrides.hpp"
#include "io/scenario_base.hpp"
#include "io/scenario_sections.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce {
namespace scenario_io {

void read_name(Section& top, std::string& out, bool has_base) {
  const std::string rule =
      top.rule("name", "must be letters, digits, '_', '.' or '-' (it names the output folder)");
  if (const auto name = top.string("name", scenario_io::Default::required())) {
    const auto allowed = [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '.' || c == '-'; };
    if (name->empty() || !std::isalnum(static_cast<unsigned char>((*name)[0])) ||
        !std::all_of(name->begin(), name->end(), allowed)) {
      top.problem("name", *name, rule);
    }
    out = *name;
  } else if (!top.has("name")) {
    top.missing("name", has_base ? "required: a file with a base names its own output folder, the base's name "
                                   "is not inherited"
                                 : "required");
  }
}

YAML::Node merged_tree(const std::function<YAML::Node()>& read, const BaseOrigin& origin,
                       const std::vector<std::string>& overrides, bool& has_base) {
  Problems problems;
  YAML::Node root;
  try {
    root = read();
  } catch (const YAML::Exception& e) {
    throw ScenarioError({"not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")"});
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  const YAML::Node& given = root;
  has_base = given.IsMap() && given["base"] && !given["base"].IsNull();
  root = resolve_bases(root, origin);
  for (const auto& o : overrides) apply_override(root, o, problems);
  if (const YAML::Node& tree = root; tree.IsMap() && tree["base"]) {
    problems.push_back("--set base = " + show(tree["base"]) +
                       ": the base cannot be overridden (it is merged before the overrides apply); "
                       "name it in the file");
  }
  if (!problems.empty()) throw ScenarioError(problems);
  return root;
}

std::string read_file_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError({path + ": cannot be read (no such file, or no permission)"});
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

BaseOrigin file_origin(const std::string& path) {
  return {path, std::filesystem::path(path), std::filesystem::path(path).parent_path()};
}

}  // namespace scenario_io

namespace {

using scenario_io::file_origin;
using scenario_io::Problems;
using scenario_io::read_file_text;
using scenario_io::Section;

Scenario parse(const YAML::Node& root, Problems& problems, bool has_base,
               const std::optional<std::filesystem::path>& directory) {
  Scenario sc;
  using scenario_io::kNoUnit;
  Section top(root, "", problems,
              {{"name", kNoUnit, "the scenario's name: the default output folder is out/<name>"},
               {"arm", kNoUnit, "the two-link arm (1)-(3), or a planar arm from URDF"},
               {"camera", kNoUnit, "the eye-in-hand camera (4)"},
               {"wall", kNoUnit, "the compliant, frictionless wall (8)"},
               {"target", kNoUnit, "the target the camera keeps centred"},
               {"disturbance", kNoUnit, "a force d on the end-effector (3)"},
               {"controller", kNoUnit, "the passivity-based controller (19), (26)"},
               {"initial", kNoUnit, "the initial state"},
               {"simulation", kNoUnit, "how the run is integrated and written, and on which plant"},
               {"analysis", kNoUnit, "the output weights, gamma, and what certify, tune and margins check"},
               {"sensing", kNoUnit, "the loop as it runs on hardware (absent: the paper's continuous loop)"}});
  if (!top.present()) return sc;
  if (root.IsMap() && root["task"].IsDefined()) {
    problems.push_back("task: a three-dimensional scenario (docs/three-d.md): visforce run, validate, certify, "
                       "margins and export-mjcf read it; this command does not yet");
    return sc;
  }
  // The order matters where a section's defaults or rules depend on another's values.
  scenario_io::read_name(top, sc.name, has_base);
  scenario_io::read_arm(top, sc, directory);
  scenario_io::read_camera(top, sc.plant.camera, sc.vision);
  scenario_io::read_wall(top, sc.plant.wall);
  scenario_io::read_simulation(top, sc);
  scenario_io::read_target(top, sc);
  scenario_io::read_disturbance(top, sc);
  scenario_io::read_controller(top, sc.controller, sc.urdf_arm ? &*sc.urdf_arm : nullptr);
  const bool region_q2_given = scenario_io::read_analysis(top, sc);
  scenario_io::read_initial(top, sc);
  scenario_io::read_sensing(top, sc);
  scenario_io::read_rendered_camera(top, sc);
  top.finish();
  // analysis.region.q2 defaults to the elbow branch of q(0): q2 in [0, pi] or [-pi, 0].
  if (!region_q2_given) {
    sc.region.q2 = sc.q0[1] >= 0 ? std::array<double, 2>{0.0, std::numbers::pi}
                                 : std::array<double, 2>{-std::numbers::pi, 0.0};
  }
  // The controller's own model starts as a copy of the plant's.
  sc.controller.arm = sc.plant.arm;
  sc.controller.k_ex = sc.plant.wall.stiffness[0];
  sc.controller.camera = sc.plant.camera;
  sc.controller.target = sc.plant.target;
  return sc;
}

Scenario load(const std::function<YAML::Node()>& read, const scenario_io::BaseOrigin& origin,
              const std::vector<std::string>& overrides) {
  bool has_base = false;
  const YAML::Node root = scenario_io::merged_tree(read, origin, overrides, has_base);
  Problems problems;
  Scenario sc = parse(root, problems, has_base, origin.directory);
  if (!problems.empty()) throw ScenarioError(problems);
  return sc;
}

void emit(YAML::Emitter& e, const nlohmann::ordered_json& j) {
  if (j.is_object()) {
    e << YAML::BeginMap;
    for (const auto& [k, v] : j.items()) {
      e << YAML::Key << k << YAML::Value;
      emit(e, v);
    }
    e << YAML::EndMap;
  } else if (j.is_array()) {
    e << YAML::Flow << YAML::BeginSeq;
    for (const auto& v : j) emit(e, v);
    e << YAML::EndSeq;
  } else if (j.is_number_float()) {
    e << format_shortest(j.get<double>());
  } else if (j.is_number()) {
    e << j.dump();
  } else if (j.is_string()) {
    e << j.get<std::string>();
  } else if (j.is_boolean()) {
    e << (j.get<bool>() ? "true" : "false");
  } else {
    e << YAML::Null;
  }
}

}  // namespace

ScenarioError::ScenarioError(std::vector<std::string> problems)
    : std::runtime_error(problems.empty() ? "invalid scenario" : problems.front()), problems_(std::move(problems)) {}

Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string text = read_file_text(path);
  return load([&] { return YAML::Load(text); }, file_origin(path), overrides);
}

Scenario load_scenario_text(const std::string& yaml, const std::vector<std::string>& overrides) {
  return load([&] { return YAML::Load(yaml); }, {"the scenario text", std::nullopt, std::nullopt}, overrides);
}

Scenario load_scenario_text(const std::string& yaml, const std::vector<std::string>& overrides,
                            const std::filesystem::path& base_directory) {
  return load([&] { return YAML::Load(yaml); }, {"the scenario text", std::nullopt, base_directory}, overrides);
}

bool names_spatial_task(const std::string& path) {
  try {
    bool has_base = false;
    const std::string text = scenario_io::read_file_text(path);
    const YAML::Node root =
        scenario_io::merged_tree([&] { return YAML::Load(text); }, scenario_io::file_origin(path), {}, has_base);
    return root.IsMap() && root["task"].IsDefined();
  } catch (const std::exception&) {
    return false;  // the planar loader reports it
  }
}

std::string resolve_scenario_bases(const std::string& text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return text;  // the loader reports it, with its line
  }
  // Without a base the text stays as written: its messages' lines, and a sweep's identity, are the file's.
  if (const YAML::Node& tree = root; !tree.IsMap() || !tree["base"]) return text;
  return scenario_io::tree_to_yaml(scenario_io::resolve_bases(root, file_origin(path)));
}

std::string scenario_yaml_of(const nlohmann::ordered_json& tree) {
  YAML::Emitter e;
  emit(e, tree);
  return std::string(e.c_str()) + "\n";
}

std::string scenario_to_yaml(const Scenario& sc) { return scenario_yaml_of(scenario_to_json(sc)); }

}  // namespace visforce
