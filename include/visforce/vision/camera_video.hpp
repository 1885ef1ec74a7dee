#pragma once
// What a user sees of a rendered run (docs/vision.md): each frame re-rendered from camera.csv's
// pose (rendering is deterministic), with the detected centroid, the desired image point and the
// frame time drawn on it, encoded by the ffmpeg command into camera.mp4 (H.264) and camera.gif,
// and with save_frames every frame as camera/frame_NNNN.png. Every file is written under a
// temporary name and renamed.
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "visforce/io/machine_lacks.hpp"
#include "visforce/sim/frame_source.hpp"
#include "visforce/sim/scenario.hpp"
#include "visforce/vision/image.hpp"

namespace visforce {

/// Draws the overlay on a rendered frame: a cross at the detected centroid (none when lost), a
/// circle at the desired image point f_d = Rᵀ(θ)(0, c_dy) with the line c_y = c_dy through it, and
/// "t = … s" with "target lost" when it is.
void annotate_frame(RgbImage& image, const Scenario& scenario, const CameraFrameRecord& frame);
/// The same on a URDF arm's frame (θ its camera frame's).
void annotate_frame(RgbImage& image, const Scenario& scenario, const ChainCameraFrameRecord& frame);

/// The ffmpeg command is not on PATH: the machine lacks what a rendered run needs (the command line
/// exits with 5).
class FfmpegUnavailable : public MachineLacks {
 public:
  using MachineLacks::MachineLacks;
};

/// Writes camera.mp4 and camera.gif into `dir` (and camera/ with save_frames). Throws
/// FfmpegUnavailable when the ffmpeg command is missing, std::runtime_error naming the file or the
/// command when it fails.
void write_camera_video(const Scenario& scenario, const std::vector<CameraFrameRecord>& frames,
                        const std::filesystem::path& dir, bool save_frames);
/// The same for a URDF arm's run (arm.urdf), its frames rendered from the chain's scene.
void write_camera_video(const Scenario& scenario, const std::vector<ChainCameraFrameRecord>& frames,
                        const std::filesystem::path& dir, bool save_frames);

}  // namespace visforce
