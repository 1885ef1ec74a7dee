#pragma once
// Scenario files: the YAML description of one closed-loop experiment, validated strictly.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visforce/sim/scenario.hpp"

namespace visforce {

/// Every problem found in a scenario, each naming the key path, the value and the rule, e.g.
/// "arm.masses[1] = -1: must be > 0".
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

/// Reads, overrides and validates a scenario. A file may name a `base:` scenario file (relative to
/// its own folder, or absolute) whose keys it inherits and overrides (docs/scenario-format.md); the
/// chain of bases is merged first. `overrides` are "KEY=VALUE" strings (as given to `--set`), with
/// KEY a path such as controller.K_p or arm.masses[1] and VALUE in YAML; they are applied to the
/// merged tree before validation. Throws ScenarioError listing every problem.
Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides = {});
/// Whether the scenario file (with its bases merged in) has a `task` section: a three-dimensional
/// scenario (io/spatial_scenario_file.hpp reads it; load_scenario_file refuses it). False for a file
/// that cannot be read or is not YAML (load_scenario_file reports it).
bool names_spatial_task(const std::string& path);
/// A scenario from YAML text, which names no base: a text has no folder to resolve one against.
Scenario load_scenario_text(const std::string& yaml, const std::vector<std::string>& overrides = {});
/// A scenario from YAML text whose relative `base:` is resolved against `base_directory`.
Scenario load_scenario_text(const std::string& yaml, const std::vector<std::string>& overrides,
                            const std::filesystem::path& base_directory);

/// The YAML of the scenario file `path`, whose text is `text`, with its chain of bases merged in:
/// load_scenario_text of it gives the scenario load_scenario_file(path) gives, without reading a
/// file again. `text` itself when it names no base (or is not YAML, which the loader reports).
/// Throws ScenarioError for a bad base.
std::string resolve_scenario_bases(const std::string& text, const std::string& path);

/// The target's motion from a resolved scenario's `target` section (as summary.json holds it), read
/// and validated as the loader reads it. Throws ScenarioError listing every problem.
TargetMotion target_motion_of(const nlohmann::ordered_json& target);

/// The resolved scenario as a tree, in the order of the file format.
nlohmann::ordered_json scenario_to_json(const Scenario& scenario);
/// Every key path a scenario file may hold ("sensing.camera.latency"), sections and their keys, as
/// the validator itself knows them: the paths of scenario_schema() (visforce/io/scenario_schema.hpp).
std::vector<std::string> scenario_keys();
/// The resolved scenario as YAML that load_scenario_text reads back to the same scenario.
std::string scenario_to_yaml(const Scenario& scenario);
/// A scenario's tree (scenario_to_json, spatial_scenario_to_json) as YAML, numbers in their shortest
/// exact form.
std::string scenario_yaml_of(const nlohmann::ordered_json& tree);

}  // namespace visforce
