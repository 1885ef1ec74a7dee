#pragma once
// The three-dimensional arm from outside (docs/three-d.md, "Pictures"): an animation of a run and a
// strobe still of it, rendered by MuJoCo (SpatialSceneRenderer's outside view).
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "visforce/spatial/spatial_scenario.hpp"

namespace visforce {

/// A run's poses: its samples' times, joint vectors and the target's points in Σ_w.
struct SpatialArmTrack {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q;
  std::vector<Eigen::Vector3d> p_o;
};

/// Into `dir`: STEM.mp4 and STEM.gif, the run in real time at 25 frames a second (each frame the
/// last sample at or before its time, labelled "t = … s"), and STEM_strobe.png, 8 poses equally
/// spaced in time over one picture (each pixel the darkest of the 8 frames': the arm and the target
/// are darker than the wall and the background), 640 × 480. Every file is written under a temporary
/// name and renamed. Throws std::invalid_argument for an empty or ragged track, FfmpegUnavailable
/// without ffmpeg, RenderingUnavailable without a GL context.
void write_spatial_arm_figures(const SpatialScenario& scenario, const SpatialArmTrack& track,
                               const std::filesystem::path& dir, const std::string& stem = "arm");

}  // namespace visforce
