#pragma once
// The files of one run, as `visforce run` writes them.
#include <filesystem>

#include "visforce/run/run_scenario.hpp"

namespace visforce {

/// Writes `run` of `scenario` into `dir` (made when missing): with a rendered camera camera.mp4,
/// camera.gif (and camera/frame_NNNN.png with `save_frames`) and camera.csv, then trajectory.csv,
/// and summary.json last, so that a folder with summary.json holds every file whole. Each file goes
/// to a temporary name and is renamed. When the video fails, nothing of this run is left (the folder
/// too, when this call made it) and the exception is rethrown.
void write_run(const Scenario& scenario, const RunResult& run, const std::filesystem::path& dir,
               bool save_frames = false);

}  // namespace visforce
