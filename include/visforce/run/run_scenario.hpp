#pragma once
// The one way to run a scenario: it picks the plant (simulation.plant) and the integrator, and
// returns the samples, the events and summary.json's content.
#include <optional>

#include <nlohmann/json.hpp>

#include "visforce/config.hpp"
#include "visforce/sim/scenario.hpp"
#include "visforce/sim/simulation.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/chain/chain_simulation.hpp"
#endif

namespace visforce {

struct RunResult {
  SimulationResult simulation;     ///< samples on the output grid, events, final state and status
  nlohmann::ordered_json summary;  ///< summary.json
  /// On the MuJoCo plant: the analytic plant's run of the same scenario, which the summary compares.
  std::optional<SimulationResult> analytic;
#if VISFORCE_HAS_URDF
  /// A URDF arm's run (arm.urdf): its samples, events and status; `simulation` is then empty.
  std::optional<ChainSimulationResult> chain;
  /// A URDF arm's MuJoCo run: the analytic plant's run of the same scenario, which the summary compares.
  std::optional<ChainSimulationResult> analytic_chain;
#endif

  /// The run's events, status, output samples and integrator steps, whichever loop ran.
  const std::vector<Event>& events() const;
  RunStatus status() const;
  std::size_t sample_count() const;
  std::uint64_t steps() const;
};

/// Runs `scenario` on the plant it names (a URDF arm, arm.urdf, on the chain layer's loop): the analytic model with its integrator, or MuJoCo (which
/// also runs the analytic plant, for summary.json's comparison). Never throws for a failing
/// integration: that is an event and RunStatus::failed. Throws std::invalid_argument when the
/// scenario cannot be built on its plant (a MuJoCo wall with a tangential stiffness). With
/// camera.source: rendered every frame comes from a RenderedCamera (two on the MuJoCo plant: the run
/// and its analytic twin), on either arm, the result's camera_frames (a URDF arm's: chain's) lists
/// them and summary.json gets `camera`;
/// throws RenderingUnavailable (vision/gl_context.hpp) when no GL context can be made.
RunResult run_scenario(const Scenario& scenario);

}  // namespace visforce
