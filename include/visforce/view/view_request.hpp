#pragma once
// What a request to the viewer's API may ask, read and checked before any work is done.
#include <string>
#include <string_view>
#include <vector>

#include "visforce/sim/scenario.hpp"
#include "visforce/view/view_limits.hpp"

namespace visforce::view {

/// The overrides of a request's body, {"set": ["KEY=VALUE", ...]} (an empty body: none), as
/// `--set` takes them. Throws ScenarioError (io/scenario_file.hpp) naming what breaks a rule: the
/// body's size, its JSON, an unknown key, an entry that is not a string, too many entries.
std::vector<std::string> request_overrides(std::string_view body, const ViewLimits& limits);

/// The columns a run of `scenario` has (trajectory.csv's, io/output.hpp).
std::vector<std::string> run_columns(const Scenario& scenario);

/// Throws ScenarioError when a run of `scenario` would break the limits: its duration, or its
/// columns' size (samples × columns × 8 bytes), with what to change.
void check_run_limits(const Scenario& scenario, const ViewLimits& limits);

}  // namespace visforce::view
