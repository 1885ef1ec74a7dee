#pragma once
// The one way to run a three-dimensional scenario: on the plant simulation.plant names, the analytic
// (KDL) one or MuJoCo's, with summary.json's content. Built with VISFORCE_WITH_URDF.
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/spatial/spatial_scenario.hpp"

namespace visforce {

struct SpatialRunResult {
  SpatialSimulationResult simulation;  ///< samples on the output grid, events, final state and status
  nlohmann::ordered_json summary;      ///< summary.json
  /// On the MuJoCo plant: the analytic plant's run of the same loop, which the summary compares.
  std::optional<SpatialSimulationResult> analytic;
};

/// Runs `loop` (make_spatial_loop(scenario)) on the scenario's plant. A failing integration is an event
/// and RunStatus::failed, never a throw. Throws ScenarioError when the plant is MuJoCo's and this
/// build has no mujoco layer, std::invalid_argument when MuJoCo's model of the URDF is not the chain's
/// arm (mujoco_spatial_plant.hpp).
SpatialRunResult run_spatial_scenario(const SpatialScenario& scenario, const SpatialClosedLoop& loop);

/// The run folder: trajectory.csv and summary.json (write_spatial_run), and a rendered run's
/// camera.csv, camera.mp4 and camera.gif (camera/ with save_frames).
void write_spatial_run_folder(const SpatialScenario& scenario, const SpatialClosedLoop& loop,
                              const SpatialRunResult& result, const std::filesystem::path& dir, bool save_frames);

}  // namespace visforce
#endif
