// A request's overrides and the limits a run must keep: the viewer's input, read before any work
// (and what fuzz/fuzz_view_request.cpp feeds).
#include "visforce/view/view_request.hpp"

#include "visforce/core/number_text.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce::view {

using json = nlohmann::ordered_json;

std::vector<std::string> request_overrides(std::string_view body, const ViewLimits& limits) {
  if (body.size() > limits.max_request_bytes) {
    throw ScenarioError({"request: " + std::to_string(body.size()) + " bytes: must be at most " +
                         std::to_string(limits.max_request_bytes)});
  }
  if (body.find_first_not_of(" \t\r\n") == std::string_view::npos) return {};
  const json request = json::parse(body.begin(), body.end(), nullptr, false);
  if (request.is_discarded() || !request.is_object()) {
    throw ScenarioError({"request: must be a JSON object such as {\"set\": [\"controller.K_p=[80,40]\"]}"});
  }
  std::vector<std::string> problems, sets;
  for (const auto& [key, value] : request.items()) {
    if (key != "set") problems.push_back("request." + key + ": unknown key (the keys: set)");
  }
  if (request.contains("set")) {
    const json& set = request["set"];
    if (!set.is_array()) {
      problems.push_back("request.set: must be a list of \"KEY=VALUE\" strings");
    } else if (set.size() > limits.max_overrides) {
      problems.push_back("request.set: " + std::to_string(set.size()) + " entries: must be at most " +
                         std::to_string(limits.max_overrides));
    } else {
      for (std::size_t i = 0; i < set.size(); ++i) {
        if (set[i].is_string()) {
          sets.push_back(set[i].get<std::string>());
        } else {
          problems.push_back("request.set[" + std::to_string(i) + "]: must be a \"KEY=VALUE\" string");
        }
      }
    }
  }
  if (!problems.empty()) throw ScenarioError(problems);
  return sets;
}

std::vector<std::string> run_columns(const Scenario& sc) {
  SimulationResult shape;
  if (sc.sensing) shape.sensing.emplace();
  if (sc.controller.target_velocity == TargetVelocity::estimated) shape.observer.emplace();
  return trajectory_columns(shape);
}

void check_run_limits(const Scenario& sc, const ViewLimits& limits) {
  std::vector<std::string> problems;
  if (sc.simulation.duration > limits.max_duration) {
    problems.push_back("simulation.duration = " + format_short(sc.simulation.duration) +
                       ": the viewer runs at most " + format_short(limits.max_duration) + " s (visforce view --max-duration)");
  }
  const double bytes = 8.0 * static_cast<double>(output_sample_count(sc.simulation)) *
                       static_cast<double>(run_columns(sc).size());
  if (bytes > static_cast<double>(limits.max_payload_bytes)) {
    problems.push_back("simulation.output_rate = " + format_short(sc.simulation.output_rate) + ": the run's " +
                       format_short(bytes / 1e6) + " MB of columns exceed the viewer's " +
                       format_short(static_cast<double>(limits.max_payload_bytes) / 1e6) +
                       " MB: lower the output rate or the duration");
  }
  if (!problems.empty()) throw ScenarioError(problems);
}

}  // namespace visforce::view
