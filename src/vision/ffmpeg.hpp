#pragma once
// ffmpeg as a child process, and the videos made with it: raw RGB frames in, an H.264 MP4 and the
// report's GIF out (and, when asked, the PNG of each frame), every file under a temporary name until
// it is complete.
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "visforce/io/temp_files.hpp"
#include "visforce/vision/image.hpp"

namespace visforce::vision_detail {

/// ffmpeg started with `args`, its stdin a pipe when `with_input`, its stderr into `log`; SIGPIPE is
/// blocked on this thread while the pipe is written so that an ffmpeg that died is an error, not a
/// signal. Throws FfmpegUnavailable when the command is missing.
class Ffmpeg {
 public:
  Ffmpeg(std::vector<std::string> args, const std::filesystem::path& log, bool with_input, const std::string& what);
  ~Ffmpeg();
  Ffmpeg(const Ffmpeg&) = delete;
  Ffmpeg& operator=(const Ffmpeg&) = delete;

  /// Writes all of `data`; false when ffmpeg no longer reads (it failed: finish() says why).
  bool write(const std::uint8_t* data, std::size_t n);
  /// Closes the input and waits; throws std::runtime_error naming the command when ffmpeg failed.
  void finish();

 private:
  std::vector<std::string> args_;
  std::filesystem::path log_;
  std::string what_;
  pid_t pid_ = -1;
  int in_ = -1;
  std::optional<ChildGuard> registered_;
};

/// The temporary files of one video, removed unless committed.
struct Temporaries {
  std::vector<std::filesystem::path> paths;
  ~Temporaries();
};

/// STEM.mp4 (H.264, sides padded to even) and STEM.gif (320 px wide or less, one palette) in `dir`
/// from w × h frames at `rate` frames per second, and with save_frames STEM/frame_NNNN.png. The
/// encoder starts at construction (a missing ffmpeg is found before anything is rendered); finish()
/// makes the GIF and renames the files into place.
class VideoFiles {
 public:
  VideoFiles(const std::filesystem::path& dir, const std::string& stem, int w, int h, const std::string& rate,
             bool save_frames);
  ~VideoFiles();
  /// One frame of w × h; false when ffmpeg no longer reads (finish() says why).
  bool write(const RgbImage& frame);
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `image` as the PNG `path`, written by ffmpeg under a temporary name and renamed.
void write_png(const RgbImage& image, const std::filesystem::path& path);

}  // namespace visforce::vision_detail
