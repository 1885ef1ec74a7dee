// What a user sees of a rendered run: each frame re-rendered and annotated, and encoded by one
// ffmpeg process into camera.mp4 (and the PNG sequence), then camera.gif from the mp4.
#include "visforce/vision/camera_video.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/format.hpp"
#include "visforce/core/camera.hpp"
#include "visforce/io/file_error.hpp"
#include "visforce/io/temp_files.hpp"
#include "visforce/vision/lens.hpp"
#include "visforce/vision/scene_renderer.hpp"


namespace visforce {
namespace {

// The overlay's colours (RGB: the image's byte order).
const cv::Scalar kDetected(0, 190, 255);   // the detected centroid: sky blue
const cv::Scalar kDesired(0, 160, 0);      // the desired image point and its line: green
const cv::Scalar kLost(220, 0, 0);         // "target lost": red
const cv::Scalar kText(0, 0, 0), kHalo(255, 255, 255);

Camera camera_of(const Scenario& sc, const RgbImage& image) {
  CameraParameters p = sc.plant.camera;
  p.image_size = std::array<double, 2>{static_cast<double>(image.width), static_cast<double>(image.height)};
  return Camera(p);
}

// Where the true lens shows the ideal pixel uv: the rendered frame is distorted, so are the marks.
cv::Point2d shown(const Camera& cam, const Scenario& sc, const Vec2& uv) {
  const LensDistortion& d = sc.vision.distortion;
  const Vec2 c = cam.pixel(Vec2(0, 0));
  const Vec2 p = is_pinhole(d) ? uv : distort_pixel(uv, c, cam.parameters().focal_length, d);
  return {p[0], p[1]};
}

// Text with a light halo, legible on any background.
void label(cv::Mat& m, const std::string& text, cv::Point at, const cv::Scalar& colour) {
  constexpr double kScale = 0.6;
  cv::putText(m, text, at, cv::FONT_HERSHEY_SIMPLEX, kScale, kHalo, 4, cv::LINE_AA);
  cv::putText(m, text, at, cv::FONT_HERSHEY_SIMPLEX, kScale, colour, 1, cv::LINE_AA);
}

// --- ffmpeg as a child process ------------------------------------------------------------------

std::string tail_of(const std::filesystem::path& log, std::size_t max_lines = 6) {
  std::ifstream in(log);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(line);
  }
  std::string out;
  const std::size_t first = lines.size() > max_lines ? lines.size() - max_lines : 0;
  for (std::size_t i = first; i < lines.size(); ++i) out += (out.empty() ? "" : "; ") + lines[i];
  return out.empty() ? "no message" : out;
}

std::string command_text(const std::vector<std::string>& args) {
  std::string s = "ffmpeg";
  for (const std::string& a : args) s += " " + a;
  return s;
}

/// ffmpeg started with `args`, its stdin a pipe when `with_input`, its stderr into `log`; SIGPIPE is
/// blocked on this thread while the pipe is written so that an ffmpeg that died is an error, not a
/// signal.
class Ffmpeg {
 public:
  Ffmpeg(std::vector<std::string> args, const std::filesystem::path& log, bool with_input, const std::string& what)
      : args_(std::move(args)), log_(log), what_(what) {
    std::vector<std::string> all{"ffmpeg"};
    all.insert(all.end(), args_.begin(), args_.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2] = {-1, -1};
    if (with_input && ::pipe2(fds, O_CLOEXEC) != 0) {
      throw std::runtime_error("cannot make a pipe to ffmpeg for " + what_ + ": " + std::strerror(errno));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    if (with_input) posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
    else posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    const std::string log_name = log_.string();
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, log_name.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    // killed by the CLI's SIGINT / SIGTERM handler
    const int rc = spawn_registered_child(pid_, "ffmpeg", &actions, argv.data(), registered_);
    posix_spawn_file_actions_destroy(&actions);
    if (with_input) ::close(fds[0]);
    if (rc != 0) {
      if (with_input) ::close(fds[1]);
      const std::string message = "cannot start ffmpeg, which writes " + what_ + ": " + std::strerror(rc) +
                                  " (install it: the Debian package ffmpeg)";
      if (rc == ENOENT) throw FfmpegUnavailable(message);
      throw std::runtime_error(message);
    }
    in_ = with_input ? fds[1] : -1;
  }
  ~Ffmpeg() {
    if (in_ >= 0) ::close(in_);
    if (pid_ > 0) {
      int status = 0;
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {}
    }
  }
  Ffmpeg(const Ffmpeg&) = delete;
  Ffmpeg& operator=(const Ffmpeg&) = delete;

  /// Writes all of `data`; false when ffmpeg no longer reads (it failed: finish() says why).
  bool write(const std::uint8_t* data, std::size_t n) {
    sigset_t pipe_signal, old;
    sigemptyset(&pipe_signal);
    sigaddset(&pipe_signal, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_signal, &old);
    bool ok = true;
    while (n > 0) {
      const ssize_t w = ::write(in_, data, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        ok = false;
        break;
      }
      data += w;
      n -= static_cast<std::size_t>(w);
    }
    if (!ok) {
      // Take the SIGPIPE the failed write raised, so that it is not delivered when unblocked.
      const timespec zero{0, 0};
      sigtimedwait(&pipe_signal, nullptr, &zero);
    }
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
    return ok;
  }

  /// Closes the input and waits; throws std::runtime_error naming the command when ffmpeg failed.
  void finish() {
    if (in_ >= 0) ::close(in_);
    in_ = -1;
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0) {
      if (errno != EINTR) throw std::runtime_error("waiting for ffmpeg (" + what_ + "): " + std::strerror(errno));
    }
    pid_ = -1;
    registered_.reset();
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
    const std::string how = WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                              : "signal " + std::to_string(WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    // Its own message says why (a full disk: "File too large", "No space left on device").
    throw FileError("write", what_, "ffmpeg failed (" + how + "): " + tail_of(log_) + "; the command was: " +
                                        command_text(args_));
  }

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
  ~Temporaries() {
    std::error_code ec;
    for (const auto& p : paths) std::filesystem::remove_all(p, ec);
  }
};

}  // namespace

// Either arm's frame: θ is the image's rotation at t_j.
template <class JointVector>
void annotate_frame_at(RgbImage& image, const Scenario& sc, const CameraFrameRecordOf<JointVector>& frame,
                       double theta);
template <class Record>
void write_camera_video_of(const Scenario& sc, const std::vector<Record>& frames, const std::filesystem::path& dir,
                           bool save_frames);

void annotate_frame(RgbImage& image, const Scenario& sc, const CameraFrameRecord& frame) {
  annotate_frame_at(image, sc, frame, image_rotation(frame));
}

void annotate_frame(RgbImage& image, const Scenario& sc, const ChainCameraFrameRecord& frame) {
  annotate_frame_at(image, sc, frame, image_rotation(frame));
}

template <class JointVector>
void annotate_frame_at(RgbImage& image, const Scenario& sc, const CameraFrameRecordOf<JointVector>& frame,
                       double theta) {
  if (image.width <= 0 || image.height <= 0) return;
  cv::Mat m(image.height, image.width, CV_8UC3, image.data.data());
  const Camera cam = camera_of(sc, image);
  const double c = std::cos(theta), s = std::sin(theta);
  // Rᵀ(θ) g: the image f whose virtual image R(θ) f is g (7).
  const auto image_of_virtual = [&](double gx, double gy) { return Vec2(c * gx + s * gy, -s * gx + c * gy); };
  const double c_dy = sc.controller.desired_image;

  // The line c_y = c_dy: f(σ) = Rᵀ(θ)(σ, c_dy), sampled where its ideal pixel lies in the image (the
  // lens's polynomial folds far outside it), each sample through the lens.
  const double reach = std::hypot(image.width, image.height);
  std::vector<cv::Point> line;
  constexpr int kSamples = 129;
  for (int i = 0; i < kSamples; ++i) {
    const double sigma = -reach + 2 * reach * i / (kSamples - 1);
    const Vec2 uv = cam.pixel(image_of_virtual(sigma, c_dy));
    if (uv[0] < -1 || uv[1] < -1 || uv[0] > image.width || uv[1] > image.height) continue;
    const cv::Point2d p = shown(cam, sc, uv);
    // In 1/16 px (shift 4): anti-aliased drawing takes sub-pixel positions.
    line.emplace_back(static_cast<int>(std::lround(16 * p.x)), static_cast<int>(std::lround(16 * p.y)));
  }
  if (line.size() >= 2) cv::polylines(m, line, false, kDesired, 1, cv::LINE_AA, 4);

  // The desired image point f_d = Rᵀ(θ)(0, c_dy), ringed at the size the target's disc would have there.
  const cv::Point2d d = shown(cam, sc, cam.pixel(image_of_virtual(0, c_dy)));
  const int ring = std::max(4, static_cast<int>(std::lround(sc.vision.appearance.radius * cam.scale())));
  cv::circle(m, cv::Point(static_cast<int>(std::lround(d.x)), static_cast<int>(std::lround(d.y))), ring, kDesired, 2,
             cv::LINE_AA);

  if (frame.capture.found) {
    const Vec2& p = frame.capture.pixel;
    cv::drawMarker(m, cv::Point(static_cast<int>(std::lround(p[0])), static_cast<int>(std::lround(p[1]))), kDetected,
                   cv::MARKER_CROSS, 24, 2, cv::LINE_AA);
  }
  char t[48];
  std::snprintf(t, sizeof t, "t = %.3f s", frame.t);
  label(m, t, cv::Point(8, 22), kText);
  if (!frame.capture.found) label(m, "target lost", cv::Point(8, 46), kLost);
}

void write_camera_video(const Scenario& sc, const std::vector<CameraFrameRecord>& frames,
                        const std::filesystem::path& dir, bool save_frames) {
  write_camera_video_of(sc, frames, dir, save_frames);
}

void write_camera_video(const Scenario& sc, const std::vector<ChainCameraFrameRecord>& frames,
                        const std::filesystem::path& dir, bool save_frames) {
  write_camera_video_of(sc, frames, dir, save_frames);
}

template <class Record>
void write_camera_video_of(const Scenario& sc, const std::vector<Record>& frames, const std::filesystem::path& dir,
                           bool save_frames) {
  if (!sc.sensing) throw std::invalid_argument("write_camera_video: the scenario has no `sensing` (no camera rate)");
  if (frames.empty()) throw std::invalid_argument("write_camera_video: no frames to write");
  // The renderer's size (SceneRenderer: camera.image_size, else the default), known before it is
  // made: ffmpeg is started first, so that a missing ffmpeg is found without a GL context.
  const std::array<double, 2> size = sc.plant.camera.image_size.value_or(kDefaultRenderedImageSize);
  const int w = static_cast<int>(size[0]), h = static_cast<int>(size[1]);
  const std::string rate = format_shortest(sc.sensing->camera.rate);
  const std::string pid = std::to_string(::getpid());
  const std::filesystem::path mp4 = dir / "camera.mp4", gif = dir / "camera.gif", pngs = dir / "camera";
  const std::filesystem::path mp4_tmp = dir / ("camera.mp4.tmp." + pid), gif_tmp = dir / ("camera.gif.tmp." + pid),
                              pngs_tmp = dir / ("camera.tmp." + pid), log = dir / ("camera.ffmpeg.log.tmp." + pid);
  Temporaries temporaries{{mp4_tmp, gif_tmp, pngs_tmp, log}};
  // The files (not the frames' folder) are removed by the CLI's SIGINT / SIGTERM handler too.
  const TempFileGuard registered[] = {TempFileGuard(mp4_tmp), TempFileGuard(gif_tmp), TempFileGuard(log)};
  if (save_frames) std::filesystem::create_directories(pngs_tmp);

  // One process: raw RGB frames in; H.264 (yuv420p wants even sides: padded) and the PNGs out.
  std::vector<std::string> args = {"-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", std::to_string(w) + "x" + std::to_string(h),
                                   "-r", rate, "-i", "-",
                                   "-map", "0", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
                                   "-preset", "veryfast", "-crf", "20", "-pix_fmt", "yuv420p", "-movflags", "+faststart",
                                   "-f", "mp4", mp4_tmp.string()};
  if (save_frames) {
    for (const char* a : {"-map", "0", "-f", "image2", "-start_number", "0"}) args.emplace_back(a);
    args.push_back((pngs_tmp / "frame_%04d.png").string());
  }
  {
    Ffmpeg encoder(args, log, true, mp4.string());
    SceneRenderer renderer(sc);
    if (renderer.width() != w || renderer.height() != h) {
      throw std::logic_error("write_camera_video: the renderer's frames are not camera.image_size");
    }
    RgbImage frame(w, h);
    for (const Record& fr : frames) {
      const RgbImage& rendered = renderer.render(fr.q, fr.p_wo);
      std::copy(rendered.data.begin(), rendered.data.end(), frame.data.begin());
      annotate_frame_at(frame, sc, fr, image_rotation(fr));
      if (!encoder.write(frame.data.data(), frame.data.size())) break;
    }
    encoder.finish();
  }
  // The report's GIF: 320 px wide (or the image's width when smaller), one palette for the whole clip.
  const int gif_width = std::min(w, 320);
  const std::string filter = "scale=" + std::to_string(gif_width) +
                             ":-1:flags=lanczos,split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse";
  {
    Ffmpeg gif_maker({"-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-i", mp4_tmp.string(), "-vf", filter, "-loop", "0",
                      "-f", "gif", gif_tmp.string()},
                     log, false, gif.string());
    gif_maker.finish();
  }
  const auto commit = [](const std::filesystem::path& from, const std::filesystem::path& to) {
    if (::rename(from.c_str(), to.c_str()) != 0) throw FileError("write", to, errno);
  };
  commit(mp4_tmp, mp4);
  commit(gif_tmp, gif);
  if (save_frames) {
    std::filesystem::remove_all(pngs);
    commit(pngs_tmp, pngs);
  }
}

}  // namespace visforce
