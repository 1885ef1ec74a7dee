#pragma once
// Every public header of visforce, layer by layer. Link visforce::visforce (or the layers used).

#include "visforce/version.hpp"  // kVersion
#include "visforce/config.hpp"   // VISFORCE_HAS_URDF, VISFORCE_HAS_MUJOCO, VISFORCE_HAS_VISION: the optional layers built

// core: the paper's model and control law (Eigen alone).
#include "visforce/core/types.hpp"               // Vec2, Mat2, R(θ) of (7)
#include "visforce/core/enum_names.hpp"          // the enumerations' names in scenario files
#include "visforce/core/number_text.hpp"         // format_short(): numbers as the command line prints them
#include "visforce/core/arm.hpp"                 // TwoLinkArm: (1)-(3), (5)
#include "visforce/core/camera.hpp"              // Camera: (4), (6), (7)
#include "visforce/core/wall.hpp"                // Wall: (8)
#include "visforce/core/target.hpp"              // TargetMotion, Disturbance
#include "visforce/core/visual_force_error.hpp"  // s of (13)-(14), ṡ of (16)/(18)
#include "visforce/core/controller.hpp"          // PassivityController: (19) with (26)
#include "visforce/core/storage.hpp"             // V (23), ν and uᵀν (22), (24), z
#include "visforce/core/l2_gain.hpp"             // smallest_l2_gain(): γ_min of a Theorem 2 inequality
#include "visforce/core/target_observer.hpp"     // TargetObserver: the Kalman filter on p_wo
#include "visforce/core/robot_description.hpp"   // RobotDescription: which URDF arm to load

// robot: serial arms from URDF (KDL and urdfdom stay private); built with VISFORCE_WITH_URDF.
#if VISFORCE_HAS_URDF
#include "visforce/robot/robot_model.hpp"  // RobotModel, RobotData: M, C v, g, frames of any serial arm
#endif

// sim: the closed loop (21), its simulation and the scenario as data.
#include "visforce/sim/closed_loop.hpp"        // Plant, ClosedLoop, LoopSample
#include "visforce/sim/events.hpp"             // Event, EventKind, RunStatus
#include "visforce/sim/monitor.hpp"            // AssumptionMonitor, segment_ends()
#include "visforce/sim/simulation.hpp"         // simulate(), SimulationResult
#include "visforce/sim/analysis_settings.hpp"  // JointRegion, WorstCaseOptions
#include "visforce/sim/mujoco_options.hpp"     // SimulationPlant, MujocoOptions
#include "visforce/sim/scenario.hpp"           // Scenario, make_closed_loop()
#include "visforce/sim/sensing.hpp"            // Sensing: the loop as it runs on hardware
#include "visforce/sim/vision_options.hpp"     // where the camera's frames come from
#include "visforce/sim/frame_source.hpp"       // FrameSource: a sampled camera's frames
#include "visforce/sim/sampled_sensors.hpp"     // the sensors at the ticks, whatever the arm
#include "visforce/sim/sampled_controller.hpp"  // the two-link controller at its ticks
#include "visforce/sim/sampled_events.hpp"     // the sampled loop's events
#include "visforce/sim/sampled_simulation.hpp"  // simulate_sampled(): the sampled loop

// chain: the paper's loop on a planar arm of any number of joints from URDF; with VISFORCE_WITH_URDF.
#if VISFORCE_HAS_URDF
#include "visforce/chain/planar_chain.hpp"      // PlanarChain: the planar task's J_y, poses, (3) for n joints
#include "visforce/chain/chain_controller.hpp"  // ChainController: (19) with (26) for n joints
#include "visforce/chain/chain_loop.hpp"        // ChainClosedLoop, ChainSample
#include "visforce/chain/chain_simulation.hpp"  // simulate() of a ChainClosedLoop
#include "visforce/chain/chain_sampled_controller.hpp"  // the chain's controller at its ticks
#include "visforce/chain/chain_sampled_simulation.hpp"  // simulate_sampled() on a chain
#include "visforce/chain/chain_scenario.hpp"    // make_chain_loop(): a scenario's loop on a URDF arm
#include "visforce/chain/chain_dissipation.hpp" // Theorem 2's Q, B, P, gamma_min for n joints
#include "visforce/chain/chain_two_channel.hpp" // the estimated loop's b_e, P(gamma_w, gamma_e), gamma_e for n joints
#include "visforce/chain/chain_certificate.hpp" // ChainScan over configurations, box_samples()
#include "visforce/chain/chain_certify.hpp"     // certify_chain(): visforce certify on a URDF arm
#endif

// spatial: the three-dimensional visual force task (docs/three-d.md); with VISFORCE_WITH_URDF.
#if VISFORCE_HAS_URDF
#include "visforce/spatial/wall_task.hpp"           // WallTask: s ∈ R⁶, the virtual image, e_R, J_y (6 × n)
#include "visforce/spatial/spatial_controller.hpp"  // SpatialController: the three-dimensional (19), (26)
#include "visforce/spatial/spatial_loop.hpp"        // SpatialClosedLoop, simulate() of it
#include "visforce/spatial/spatial_dissipation.hpp" // Theorem 2 in 3-D: Q, B, P(γ), γ_min
#include "visforce/spatial/spatial_sampled_controller.hpp"  // SpatialSampledController: the 3-D law at the sensors' ticks
#include "visforce/spatial/spatial_sampled_simulation.hpp"  // simulate_sampled() of the 3-D loop
#include "visforce/spatial/spatial_scenario.hpp"    // SpatialScenario: a three-dimensional scenario as data
#endif

// analysis: Theorems 1 and 2 over runs and regions, worst case, tuning.
#include "visforce/analysis/progress.hpp"     // WorkProgress: the long analyses' callback
#include "visforce/analysis/dissipation.hpp"  // dissipation inequality (28)-(32)
#include "visforce/analysis/two_channel.hpp"  // the estimated loop's two-channel supply rate
#include "visforce/analysis/certificate.hpp"  // Theorem 1's preconditions, Theorem 2's certificate
#include "visforce/analysis/worst_case.hpp"   // lower bound on the L2 gain
#include "visforce/analysis/certify.hpp"      // `visforce certify`
#include "visforce/analysis/tune.hpp"         // `visforce tune`
#include "visforce/analysis/gamma_map.hpp"    // γ_min(q) over a region
#include "visforce/analysis/margins.hpp"      // `visforce margins`: ρ, delay margins, maps
#include "visforce/analysis/spatial_region_search.hpp"  // Theorem 2 in 3-D over a joint box: a seeded multi-start search (VISFORCE_HAS_URDF)
#include "visforce/analysis/spatial_certify.hpp"  // certify of a three-dimensional scenario: along its runs and over a joint box (VISFORCE_HAS_URDF)
#include "visforce/analysis/spatial_margins.hpp"  // margins of the three-dimensional sampled loop: its equilibrium, monodromy and margins (VISFORCE_HAS_URDF)
#include "visforce/analysis/chain_margins.hpp" // the margins on a URDF arm, the self-motion left out (VISFORCE_HAS_URDF)

// io: scenario files, run outputs, run folders.
#include "visforce/io/scenario_file.hpp"  // load_scenario_file(), ScenarioError
#include "visforce/io/scenario_schema.hpp"  // scenario_schema(): every key, as the validator knows it
#include "visforce/io/output.hpp"         // trajectory.csv, summary.json
#include "visforce/io/chain_output.hpp"   // a URDF arm's trajectory.csv and summary.json (VISFORCE_HAS_URDF)
#include "visforce/io/spatial_scenario_file.hpp"  // three-dimensional scenario files (VISFORCE_HAS_URDF)
#include "visforce/io/spatial_output.hpp"  // a three-dimensional run's trajectory.csv and summary.json (VISFORCE_HAS_URDF)
#include "visforce/io/run_data.hpp"       // load_run(), read_csv()
#include "visforce/io/file_error.hpp"     // FileError: a file the machine could not write
#include "visforce/io/machine_lacks.hpp"  // MachineLacks: what the scenario needs is not on the machine
#include "visforce/io/temp_files.hpp"     // temporary files, cleaned up on a signal

// mujoco: the MuJoCo plant (MuJoCo itself stays private); built with VISFORCE_WITH_MUJOCO.
#if VISFORCE_HAS_MUJOCO
#include "visforce/mujoco/mujoco_plant.hpp"  // MJCF export, MuJoCo closed loop
#include "visforce/mujoco/mujoco_handlers.hpp"  // MuJoCo's handlers, scoped
#include "visforce/mujoco/mujoco_chain_plant.hpp"  // the MuJoCo plant of a URDF arm (VISFORCE_HAS_URDF)
#include "visforce/mujoco/mujoco_spatial_plant.hpp"  // the MuJoCo plant of a three-dimensional scenario (VISFORCE_HAS_URDF)
#endif

// vision: the rendered camera (MuJoCo's renderer, OpenCV's detector; both private); built with
// VISFORCE_WITH_VISION.
#if VISFORCE_HAS_VISION
#include "visforce/vision/image.hpp"            // Image: an 8-bit RGB frame
#include "visforce/vision/gl_context.hpp"       // a headless GL context (EGL, OSMesa)
#include "visforce/vision/scene_renderer.hpp"   // SceneRenderer: what the camera sees
#include "visforce/vision/lens.hpp"             // Brown-Conrady distortion
#include "visforce/vision/target_detector.hpp"  // TargetDetector: the target in the pixels
#include "visforce/vision/rendered_camera.hpp"  // camera.source: rendered
#include "visforce/vision/camera_video.hpp"     // camera.mp4, camera.gif
#if VISFORCE_HAS_URDF
#include "visforce/vision/spatial_scene_renderer.hpp"  // SpatialSceneRenderer: the 3-D scene's pictures
#include "visforce/vision/spatial_rendered_camera.hpp"  // camera.source: rendered in 3-D
#include "visforce/vision/arm_video.hpp"               // the 3-D arm from outside: arm.mp4, arm_strobe.png
#endif
#endif

// run: the one entry that picks the plant.
#include "visforce/run/availability.hpp"  // require_built_layers()
#include "visforce/run/run_scenario.hpp"  // run_scenario()
#include "visforce/run/run_spatial.hpp"  // run_spatial_scenario(): a three-dimensional scenario on its plant (VISFORCE_HAS_URDF)
#include "visforce/run/write_run.hpp"     // write_run(): the files of `visforce run`

// sweep: grids and random draws of runs.
#include "visforce/sweep/sweep.hpp"        // `visforce sweep`
#include "visforce/sweep/sweep_spec.hpp"   // sweep files
#include "visforce/sweep/sweep_run.hpp"    // running, resuming, shards

// report: figures and reports.
#include "visforce/report/plot.hpp"     // `visforce plot`
#include "visforce/report/report.hpp"   // `visforce report`
