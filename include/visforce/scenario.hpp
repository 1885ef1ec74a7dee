#pragma once
// Scenario files: the YAML description of one closed-loop experiment, validated strictly.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visforce/certificate.hpp"
#include "visforce/closed_loop.hpp"
#include "visforce/controller.hpp"
#include "visforce/mujoco_options.hpp"
#include "visforce/simulation.hpp"
#include "visforce/worst_case_options.hpp"

namespace visforce {

/// A fully resolved scenario: every default filled in.
struct Scenario {
  std::string name;
  PlantParameters plant;
  ControllerParameters controller;  ///< the controller's own model is a copy of the plant's
  Vec2 q0{0.0, 0.0};
  Vec2 dq0{0.0, 0.0};
  SimulationOptions simulation;
  OutputWeights weights;
  std::optional<double> gamma;  ///< γ of Theorem 2, when the scenario states one
  bool has_disturbance = false;
  JointRegion region;          ///< analysis.region: where `certify` checks Theorem 2
  WorstCaseOptions worst_case; ///< analysis.worst_case: the family of the lower-bound search
  SimulationPlant plant_kind = SimulationPlant::analytic;  ///< simulation.plant
  MujocoOptions mujoco;        ///< simulation.mujoco_*: used when plant_kind is mujoco
};

/// Every problem found in a scenario, each naming the key path, the value and the rule, e.g.
/// "arm.masses[1] = -1: must be > 0".
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

/// Reads, overrides and validates a scenario. `overrides` are "KEY=VALUE" strings (as given to
/// `--set`), with KEY a path such as controller.K_p or arm.masses[1] and VALUE in YAML; they are
/// applied to the file's tree before validation. Throws ScenarioError listing every problem.
Scenario load_scenario_file(const std::string& path, const std::vector<std::string>& overrides = {});
Scenario load_scenario_text(const std::string& yaml, const std::vector<std::string>& overrides = {});

/// The resolved scenario as a tree, in the order of the file format.
nlohmann::ordered_json scenario_to_json(const Scenario& scenario);
/// The resolved scenario as YAML that load_scenario_text reads back to the same scenario.
std::string scenario_to_yaml(const Scenario& scenario);

/// The simulation a scenario describes, ready to run.
ClosedLoop make_closed_loop(const Scenario& scenario);
LoopState initial_state(const Scenario& scenario);

}  // namespace visforce
