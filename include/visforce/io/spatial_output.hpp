#pragma once
// What a three-dimensional run writes (docs/three-d.md, "Runs"): trajectory.csv with the task's
// quantities in Σ_w and s ∈ R⁶, and summary.json with Lemma 1's residual, the measured L2 gain and
// the torque extrema per joint. Built with VISFORCE_WITH_URDF.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/spatial/spatial_scenario.hpp"

namespace visforce {

/// The columns of a three-dimensional trajectory.csv for n joints, in order: t, q1..qn, dq1..dqn,
/// xt, yt, zt (the tool), xc, yc, zc (the camera), xo, yo, zo (the target), Fx, Fy, Fz, dx, dy, dz (the
/// disturbance), fx, fy (the real image), cx, cy (the virtual image), h (the camera's height above
/// the target plane), phi, sF, scx, scy, eRx, eRy, eRz, xi1..xin, ud1..udn, tau1..taun, V, uv,
/// supply_w, z, manipulability; a sampled run's (`sensing`) then sF_used, scx_used, scy_used,
/// eRx_used, eRy_used, eRz_used (the s of the last tick) and frame_age; the estimated loop's then
/// xo_hat, yo_hat, zo_hat, vxo_hat, vyo_hat, vzo_hat (the last tick's estimate in Σ_w).
std::vector<std::string> spatial_trajectory_columns(int n, bool sampled = false, bool estimated = false);
/// One sample's row of that table, into `row`: the values the text prints, −0 as +0.
void spatial_trajectory_row(const SpatialSample& sample, std::vector<double>& row, bool sampled = false,
                            bool estimated = false);
/// trajectory.csv: the header, then one row per sample, numbers with 17 significant digits.
std::string spatial_trajectory_csv(const SpatialSimulationResult& result, int n);
/// summary.json: status, the final state and s, extrema (|q̇|, |τ| per joint, √det(J_y J_yᵀ), the
/// normal force), V, the supplies ∫uᵀν and ∫xᵀBw and Lemma 1's residual V(T) − V(0) − ∫uᵀν − ∫xᵀBw,
/// the L2 energies and their measured gain, counts, events and the resolved scenario.
nlohmann::ordered_json spatial_run_summary(const SpatialScenario& scenario, const SpatialClosedLoop& loop,
                                           const SpatialSimulationResult& result);
/// The same with the final values from `final_sample` (a MuJoCo run's, which the analytic model would
/// not reproduce from the final state).
nlohmann::ordered_json spatial_run_summary(const SpatialScenario& scenario, const SpatialClosedLoop& loop,
                                           const SpatialSimulationResult& result, const SpatialSample& final_sample);
/// Writes trajectory.csv, then summary.json, into `dir` (made when missing), each to a temporary
/// name renamed into place: a folder with summary.json holds both files whole.
void write_spatial_run(const SpatialScenario& scenario, const SpatialClosedLoop& loop,
                       const SpatialSimulationResult& result, const std::filesystem::path& dir);
/// The same with a given summary.json (a MuJoCo run's, mujoco/mujoco_spatial_plant.hpp), n joints.
void write_spatial_run(const SpatialSimulationResult& result, int n, const nlohmann::ordered_json& summary,
                       const std::filesystem::path& dir);
/// The resolved scenario as a tree that the loader reads back to the same scenario.
nlohmann::ordered_json spatial_scenario_to_json(const SpatialScenario& scenario);

}  // namespace visforce
#endif
