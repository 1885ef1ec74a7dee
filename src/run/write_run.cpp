#include "visforce/run/write_run.hpp"

#include <system_error>

#include "visforce/config.hpp"
#include "visforce/io/output.hpp"
#if VISFORCE_HAS_VISION
#include "visforce/vision/camera_video.hpp"
#endif
#if VISFORCE_HAS_URDF
#include "visforce/io/chain_output.hpp"
#endif

namespace visforce {

namespace {

// camera.mp4, camera.gif (camera/ with save_frames) and camera.csv of a rendered run; when the video
// fails, the folder is removed if this run made it, and the exception rethrown.
template <class Record, class CameraCsv>
void write_camera_files(const Scenario& sc, const std::vector<Record>& frames, const std::filesystem::path& dir,
                        bool save_frames, bool new_dir, const CameraCsv& camera_csv_text) {
  try {
#if VISFORCE_HAS_VISION
    if (!frames.empty()) write_camera_video(sc, frames, dir, save_frames);
#else
    (void)sc, (void)save_frames;  // no rendered run without the vision layer: run_scenario refuses it
#endif
  } catch (...) {
    std::error_code ec;
    if (new_dir) std::filesystem::remove_all(dir, ec);
    throw;
  }
  write_file_atomically(dir / "camera.csv", camera_csv_text(frames));
}

}  // namespace

void write_run(const Scenario& sc, const RunResult& run, const std::filesystem::path& dir, bool save_frames) {
  const SimulationResult& r = run.simulation;
  const bool new_dir = !std::filesystem::exists(dir);
  const bool rendered = sc.vision.source == CameraSource::rendered;
#if VISFORCE_HAS_URDF
  if (run.chain) {
    std::filesystem::create_directories(dir);
    if (rendered) {
      const std::size_t n = static_cast<std::size_t>(sc.urdf_arm->dof);
      write_camera_files(sc, run.chain->camera_frames, dir, save_frames, new_dir,
                         [n](const std::vector<ChainCameraFrameRecord>& f) { return camera_csv(f, n); });
    }
    write_file_atomically(dir / "trajectory.csv", chain_trajectory_csv(*run.chain, sc.urdf_arm->dof));
    write_file_atomically(dir / "summary.json", run.summary.dump(2) + "\n");
    return;
  }
#endif
  std::filesystem::create_directories(dir);
  if (rendered) {
    write_camera_files(sc, r.camera_frames, dir, save_frames, new_dir,
                       [](const std::vector<CameraFrameRecord>& f) { return camera_csv(f); });
  }
  write_trajectory_csv(dir / "trajectory.csv", r);
  write_file_atomically(dir / "summary.json", run.summary.dump(2) + "\n");
}

}  // namespace visforce
