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

void write_run(const Scenario& sc, const RunResult& run, const std::filesystem::path& dir, bool save_frames) {
  const SimulationResult& r = run.simulation;
#if VISFORCE_HAS_URDF
  if (run.chain) {
    std::filesystem::create_directories(dir);
    write_file_atomically(dir / "trajectory.csv", chain_trajectory_csv(*run.chain, sc.urdf_arm->dof));
    write_file_atomically(dir / "summary.json", run.summary.dump(2) + "\n");
    return;
  }
#endif
  const bool new_dir = !std::filesystem::exists(dir);
  std::filesystem::create_directories(dir);
  if (sc.vision.source == CameraSource::rendered) {
    try {
#if VISFORCE_HAS_VISION
      if (!r.camera_frames.empty()) write_camera_video(sc, r.camera_frames, dir, save_frames);
#else
      (void)save_frames;  // no rendered run without the vision layer: run_scenario refuses it
#endif
    } catch (...) {
      std::error_code ec;
      if (new_dir) std::filesystem::remove_all(dir, ec);
      throw;
    }
    write_camera_csv(dir / "camera.csv", r.camera_frames);
  }
  write_trajectory_csv(dir / "trajectory.csv", r);
  write_file_atomically(dir / "summary.json", run.summary.dump(2) + "\n");
}

}  // namespace visforce
