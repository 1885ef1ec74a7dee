#pragma once
// What a run writes: trajectory.csv and summary.json (and camera.csv for a rendered camera), each
// written to a temporary name and renamed.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visforce/sim/scenario.hpp"
#include "visforce/sim/simulation.hpp"

namespace visforce {

/// The columns of trajectory.csv, in order.
inline constexpr const char* kTrajectoryHeader =
    "t,q1,q2,dq1,dq2,x,y,theta,xo,yo,Fx,Fy,fx,fy,cx,cy,s1,s2,xi1,xi2,ud1,ud2,tau1,tau2,V,uv,z";

/// The columns a sampled run (with `sensing`) adds at the end: the s the controller used at the
/// last tick, and the age t_k − t_j of that tick's frame [s].
inline constexpr const char* kSampledTrajectoryColumns = ",s1_used,s2_used,frame_age";

/// The columns a run of the estimated loop (target_velocity: estimated) adds after those: the
/// observer's estimate p̂_wo [m] and ṗ̂_wo [m/s] predicted to the sample's time.
inline constexpr const char* kObserverTrajectoryColumns = ",xo_hat,yo_hat,vxo_hat,vyo_hat";

/// The columns of `result`'s trajectory.csv, in order: kTrajectoryHeader's, then the sampled and
/// the observer's columns when the run has them.
std::vector<std::string> trajectory_columns(const SimulationResult& result);
/// Where one sample's trajectory.csv values live, in column order, into `out`
/// (trajectory_columns(result).size() pointers into `sample`): the one table of the columns, which
/// the text and the Python package's views of the samples both read. Allocation-free.
void trajectory_values(const SimulationResult& result, const LoopSample& sample, const double** out) noexcept;
/// The same places as byte offsets within a LoopSample, into `out` (trajectory_columns(result).size()
/// of them); returns their count. They hold for every sample of `result`.
std::size_t trajectory_offsets(const SimulationResult& result, std::ptrdiff_t* out) noexcept;
/// One sample's row of trajectory.csv as numbers, into `row`: the values the text prints, −0 as +0.
void trajectory_row(const SimulationResult& result, const LoopSample& sample, double* row) noexcept;
/// Writes +0 over every −0 among the samples' trajectory.csv values, the one change the text makes
/// (it prints −0 as 0), so that the samples then hold what trajectory.csv reads back as, bit for bit.
/// Nothing else changes, and neither does the text.
void clear_negative_zeros(SimulationResult& result) noexcept;

/// trajectory.csv: the header, then one row per sample, numbers with 17 significant digits.
std::string trajectory_csv(const SimulationResult& result);
/// The same text written to `path` as write_file_atomically does, through a small buffer.
void write_trajectory_csv(const std::filesystem::path& path, const SimulationResult& result);

/// The columns of camera.csv (a run with camera.source: rendered), one row per frame: its index j and
/// capture time t [s]; found and touches_border (0/1); the detected centroid (u, v) before
/// undistortion [px], the blob's area [px²] and the detected image f [px]; the model's image f (4);
/// the pose the frame was rendered from, q [rad] and p_wo [m]. A lost frame (found = 0) leaves u, v,
/// fx and fy empty (the detector's values mean nothing then); its area is the blob's, 0 without one.
inline constexpr const char* kCameraCsvHeader = "j,t,found,touches_border,u,v,area,fx,fy,fx_model,fy_model,q1,q2,xo,yo";
/// The same columns on an arm of `dof` joints (arm.urdf): q1 … q_n between fy_model and xo.
std::string camera_csv_header(std::size_t dof);

/// camera.csv: the header, then one row per frame, numbers with 17 significant digits.
std::string camera_csv(const std::vector<CameraFrameRecord>& frames);
/// A URDF arm's, with camera_csv_header(dof).
std::string camera_csv(const std::vector<ChainCameraFrameRecord>& frames, std::size_t dof);
/// The same text written to `path` atomically.
void write_camera_csv(const std::filesystem::path& path, const std::vector<CameraFrameRecord>& frames);

/// How well the detector found the target in `frames`: frames, frames_found, frames_on_border (lost
/// because the blob touched the border), frames_without_target (no blob), and over the found frames
/// mean_error_px and max_error_px of ‖f − f_model‖ (null without a found frame).
nlohmann::ordered_json detection_summary(const std::vector<CameraFrameRecord>& frames);
nlohmann::ordered_json detection_summary(const std::vector<ChainCameraFrameRecord>& frames);

/// summary.json's `camera` of a rendered run: source, image_size [px], gl (the GL backend's name),
/// renderer (GL_RENDERER) and detection (detection_summary of the run's camera_frames).
nlohmann::ordered_json camera_summary(const Scenario& scenario, const SimulationResult& result, const std::string& gl,
                                      const std::string& renderer);
/// The same with the detection already summarised (a URDF arm's run: detection_summary of its frames).
nlohmann::ordered_json camera_summary(const Scenario& scenario, nlohmann::ordered_json detection, const std::string& gl,
                                      const std::string& renderer);

/// Puts `value` under `key` in `summary` just before its "events" (at the end when there are none),
/// so that the file reads top-down.
void insert_before_events(nlohmann::ordered_json& summary, const std::string& key, nlohmann::ordered_json value);

/// summary.json's content for a run of `scenario` (whose closed loop is `loop`).
nlohmann::ordered_json run_summary(const Scenario& scenario, const ClosedLoop& loop, const SimulationResult& result);

/// summary.json's `observer` of a run of the estimated loop: velocity_error_energy [m²/s],
/// max_position_error [m], updates; a value that is not finite is null with a `<key>_reason`.
nlohmann::ordered_json observer_summary(const ObserverReport& report);

/// Writes `content` to `path` through a temporary file in the same folder and a rename, so that a
/// killed process never leaves a half-written file under the final name. Throws FileError naming
/// `path` when it cannot be written (the temporary file removed, `path` left as it was).
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace visforce
