#pragma once
// A three-dimensional scenario (docs/three-d.md, "Scenario files"): the arm from URDF, the wall task,
// the target's motion in its plane, a disturbance on the tool, the law's gains, the output weights of
// Theorem 2, the initial state and how to simulate it, as plain data. io/spatial_scenario_file.hpp
// reads it from a file with `task: {space: spatial, ...}`.
#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "visforce/core/robot_description.hpp"
#include "visforce/sim/analysis_settings.hpp"
#include "visforce/sim/mujoco_options.hpp"
#include "visforce/sim/sensing.hpp"
#include "visforce/sim/simulation.hpp"
#include "visforce/sim/vision_options.hpp"
#include "visforce/spatial/spatial_loop.hpp"

namespace visforce {

struct SpatialScenario {
  std::string name;
  RobotDescription robot;              ///< urdf as an absolute path, gravity in Σ_w
  /// arm.tool_offset and arm.camera_offset as given: (x, y, z) [m] and URDF's (roll, pitch, yaw)
  /// [rad] about the fixed axes, R = R_z(yaw) R_y(pitch) R_x(roll); robot's offsets are made of them.
  std::optional<Vector6d> tool_offset, camera_offset;
  WallTaskParameters task;             ///< the plant's task; the controller's is a copy of it
  SpatialPlantParameters plant;        ///< the target's motion and the disturbance
  SpatialControllerParameters controller;
  SpatialOutputWeights weights;        ///< Theorem 2's z = [ε_ξ ξ; ε_s s]
  std::optional<double> gamma;         ///< γ of Theorem 2, when the scenario states one
  /// analysis.region.joints: the box certify searches, one [lo, hi] per joint (none: around the runs).
  std::optional<Eigen::VectorXd> region_lower, region_upper;
  std::size_t region_starts = 32;      ///< analysis.region.starts: the search's seeded starts
  Eigen::VectorXd q0, dq0;             ///< the initial state, n entries each
  SimulationOptions simulation;
  /// simulation.plant: the analytic (KDL) plant, or MuJoCo's (mujoco/mujoco_spatial_plant.hpp), with
  /// simulation.mujoco_timestep and mujoco_integrator.
  SimulationPlant plant_kind = SimulationPlant::analytic;
  MujocoOptions mujoco;
  /// `sensing`: the sampled loop (spatial_sampled_simulation.hpp); absent, the continuous one.
  std::optional<SensingOptions> sensing;
  /// sensing.torque_limit, one per joint (+inf: none), with `sensing`.
  Eigen::VectorXd torque_limit;
  /// analysis.margins: the ranges and the map of `visforce margins` (absent: their defaults).
  std::optional<MarginsOptions> margins;
  /// camera.source: the model's image, or frames rendered from the flange camera by MuJoCo and the
  /// target disc found in their pixels (the vision layer's; with `sensing`).
  CameraSource camera_source = CameraSource::model;
  std::array<double, 2> image_size = kDefaultRenderedImageSize;  ///< camera.image_size [px]
  /// target.appearance.radius: the target disc's [m] (the MJCF's disc; its colour is fixed, red).
  double target_radius = 0.01;
};

/// The scenario's loop: the arm loaded from its URDF, the plant's task and the controller's the same.
/// Throws std::invalid_argument as the robot layer and the task, controller and loop constructors do.
SpatialClosedLoop make_spatial_loop(const SpatialScenario& scenario);
/// (q(0), q̇(0)) and zero integrals.
SpatialState spatial_initial_state(const SpatialScenario& scenario, const SpatialClosedLoop& loop);
/// The run the scenario describes, on the analytic plant: sampled with `sensing`.
SpatialSimulationResult simulate(const SpatialScenario& scenario, const SpatialClosedLoop& loop);

}  // namespace visforce
