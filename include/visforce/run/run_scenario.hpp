#pragma once
// The one way to run a scenario: it picks the plant (simulation.plant) and the integrator, and
// returns the samples, the events and summary.json's content.
#include <optional>

#include <nlohmann/json.hpp>

#include "visforce/sim/scenario.hpp"
#include "visforce/sim/simulation.hpp"

namespace visforce {

struct RunResult {
  SimulationResult simulation;     ///< samples on the output grid, events, final state and status
  nlohmann::ordered_json summary;  ///< summary.json
  /// On the MuJoCo plant: the analytic plant's run of the same scenario, which the summary compares.
  std::optional<SimulationResult> analytic;
};

/// Runs `scenario` on the plant it names: the analytic model with its integrator, or MuJoCo (which
/// also runs the analytic plant, for summary.json's comparison). Never throws for a failing
/// integration: that is an event and RunStatus::failed. Throws std::invalid_argument when the
/// scenario cannot be built on its plant (a MuJoCo wall with a tangential stiffness). With
/// camera.source: rendered every frame comes from a RenderedCamera (two on the MuJoCo plant: the run
/// and its analytic twin), the result's camera_frames lists them and summary.json gets `camera`;
/// throws RenderingUnavailable (vision/gl_context.hpp) when no GL context can be made.
RunResult run_scenario(const Scenario& scenario);

}  // namespace visforce
