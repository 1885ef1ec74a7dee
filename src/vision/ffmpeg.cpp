// ffmpeg as a child process, and the MP4 + GIF (+ PNGs) of a sequence of frames.
#include "vision/ffmpeg.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "visforce/io/file_error.hpp"
#include "visforce/vision/camera_video.hpp"

namespace visforce::vision_detail {
namespace {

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

void commit(const std::filesystem::path& from, const std::filesystem::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) throw FileError("write", to, errno);
}

}  // namespace

Ffmpeg::Ffmpeg(std::vector<std::string> args, const std::filesystem::path& log, bool with_input, const std::string& what)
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

Ffmpeg::~Ffmpeg() {
  if (in_ >= 0) ::close(in_);
  if (pid_ > 0) {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {}
  }
}

bool Ffmpeg::write(const std::uint8_t* data, std::size_t n) {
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


void Ffmpeg::finish() {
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


Temporaries::~Temporaries() {
  std::error_code ec;
  for (const auto& p : paths) std::filesystem::remove_all(p, ec);
}

struct VideoFiles::Impl {
  std::filesystem::path mp4, gif, pngs, mp4_tmp, gif_tmp, pngs_tmp, log;
  int width = 0;
  bool save_frames = false;
  Temporaries temporaries;
  std::vector<std::unique_ptr<TempFileGuard>> registered;
  std::optional<Ffmpeg> encoder;
};

VideoFiles::VideoFiles(const std::filesystem::path& dir, const std::string& stem, int w, int h, const std::string& rate,
                       bool save_frames)
    : impl_(std::make_unique<Impl>()) {
  Impl& v = *impl_;
  const std::string pid = std::to_string(::getpid());
  v.width = w;
  v.save_frames = save_frames;
  v.mp4 = dir / (stem + ".mp4");
  v.gif = dir / (stem + ".gif");
  v.pngs = dir / stem;
  v.mp4_tmp = dir / (stem + ".mp4.tmp." + pid);
  v.gif_tmp = dir / (stem + ".gif.tmp." + pid);
  v.pngs_tmp = dir / (stem + ".tmp." + pid);
  v.log = dir / (stem + ".ffmpeg.log.tmp." + pid);
  v.temporaries.paths = {v.mp4_tmp, v.gif_tmp, v.pngs_tmp, v.log};
  // The files (not the frames' folder) are removed by the CLI's SIGINT / SIGTERM handler too.
  for (const auto& p : {v.mp4_tmp, v.gif_tmp, v.log}) v.registered.push_back(std::make_unique<TempFileGuard>(p));
  if (save_frames) std::filesystem::create_directories(v.pngs_tmp);

  // One process: raw RGB frames in; H.264 (yuv420p wants even sides: padded) and the PNGs out.
  std::vector<std::string> args = {"-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", std::to_string(w) + "x" + std::to_string(h),
                                   "-r", rate, "-i", "-",
                                   "-map", "0", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
                                   "-preset", "veryfast", "-crf", "20", "-pix_fmt", "yuv420p", "-movflags", "+faststart",
                                   "-f", "mp4", v.mp4_tmp.string()};
  if (save_frames) {
    for (const char* a : {"-map", "0", "-f", "image2", "-start_number", "0"}) args.emplace_back(a);
    args.push_back((v.pngs_tmp / "frame_%04d.png").string());
  }
  v.encoder.emplace(args, v.log, true, v.mp4.string());
}

VideoFiles::~VideoFiles() = default;

bool VideoFiles::write(const RgbImage& frame) { return impl_->encoder->write(frame.data.data(), frame.data.size()); }

void VideoFiles::finish() {
  Impl& v = *impl_;
  v.encoder->finish();
  // The report's GIF: 320 px wide (or the image's width when smaller), one palette for the whole clip.
  const int gif_width = std::min(v.width, 320);
  const std::string filter = "scale=" + std::to_string(gif_width) +
                             ":-1:flags=lanczos,split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse";
  {
    Ffmpeg gif_maker({"-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-i", v.mp4_tmp.string(), "-vf", filter,
                      "-loop", "0", "-f", "gif", v.gif_tmp.string()},
                     v.log, false, v.gif.string());
    gif_maker.finish();
  }
  commit(v.mp4_tmp, v.mp4);
  commit(v.gif_tmp, v.gif);
  if (v.save_frames) {
    std::filesystem::remove_all(v.pngs);
    commit(v.pngs_tmp, v.pngs);
  }
}

void write_png(const RgbImage& image, const std::filesystem::path& path) {
  const std::string pid = std::to_string(::getpid());
  const std::filesystem::path tmp = path.string() + ".tmp." + pid, log = path.string() + ".ffmpeg.log.tmp." + pid;
  Temporaries temporaries{{tmp, log}};
  const TempFileGuard registered[] = {TempFileGuard(tmp), TempFileGuard(log)};
  Ffmpeg encoder({"-hide_banner", "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s",
                  std::to_string(image.width) + "x" + std::to_string(image.height), "-i", "-", "-frames:v", "1", "-f",
                  "image2", "-c:v", "png", tmp.string()},
                 log, true, path.string());
  (void)encoder.write(image.data.data(), image.data.size());
  encoder.finish();
  commit(tmp, path);
}

}  // namespace visforce::vision_detail
