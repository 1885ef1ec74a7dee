#include "visforce/io/output.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

#include "core/format.hpp"
#include "io/run_figures.hpp"
#include "visforce/io/file_error.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/io/temp_files.hpp"
#include "visforce/version.hpp"

namespace visforce {
namespace {

nlohmann::ordered_json final_pair(const Vec2& v) { return {v[0], v[1]}; }

// The number of columns of the widest trajectory.csv: 27, 3 sampled, 4 of the observer.
constexpr std::size_t kMaxTrajectoryColumns = 34;

std::size_t trajectory_column_count(const SimulationResult& r) {
  return 27 + (r.sensing ? 3 : 0) + (r.observer ? 4 : 0);
}

// The rows of trajectory.csv into `out`, handing it to `flush` whenever it holds more than `chunk`
// bytes (and once at the end), so that a writer needs only a small buffer.
template <class Flush>
void trajectory_rows(const SimulationResult& r, std::string& out, std::size_t chunk, Flush&& flush) {
  out += kTrajectoryHeader;
  if (r.sensing) out += kSampledTrajectoryColumns;
  if (r.observer) out += kObserverTrajectoryColumns;
  out += '\n';
  const std::size_t n = trajectory_column_count(r);
  std::array<double, kMaxTrajectoryColumns> row{};
  for (const LoopSample& s : r.samples) {
    trajectory_row(r, s, row.data());
    for (std::size_t i = 0; i < n; ++i) {
      if (i) out += ',';
      append_exact(out, row[i]);
    }
    out += '\n';
    if (out.size() > chunk) {
      flush(out);
      out.clear();
    }
  }
  flush(out);
}

// The temporary file's descriptor: every write checked, the error reported under the final name.
class TempFile {
 public:
  TempFile(const std::filesystem::path& path, const std::filesystem::path& tmp) : path_(path) {
    // O_EXCL | O_NOFOLLOW: a file or symlink planted at the temporary name is never written
    // through. Such a name is left by a process with this one's id, or planted: unlinked (a
    // symlink itself, not its target) and tried once more.
    constexpr int kFlags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
    fd_ = ::open(tmp.c_str(), kFlags, 0644);
    if (fd_ < 0 && errno == EEXIST && ::unlink(tmp.c_str()) == 0) fd_ = ::open(tmp.c_str(), kFlags, 0644);
    if (fd_ < 0) throw FileError("write", path_, errno);
  }
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  void write(const char* data, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd_, data, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        throw FileError("write", path_, errno);
      }
      data += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  /// Closes, checked: a file system that reports a failed write late (NFS) reports it here.
  void close() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0 && errno != EINTR) throw FileError("write", path_, errno);
  }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

// Writes through `write(TempFile&)` to a temporary name beside `path`, then renames. On any
// failure the temporary file is removed and the final name is left as it was; a FileError names
// `path`. The rename replaces whatever is at `path`, a symlink included, never writing through it.
template <class Write>
void write_atomically(const std::filesystem::path& path, Write&& write) {
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  const TempFileGuard registered(tmp);  // removed by a SIGINT / SIGTERM while it exists
  try {
    TempFile file(path, tmp);
    write(file);
    file.close();
    if (::rename(tmp.c_str(), path.c_str()) != 0) throw FileError("write", path, errno);
  } catch (...) {
    ::unlink(tmp.c_str());
    throw;
  }
}

}  // namespace

std::vector<std::string> trajectory_columns(const SimulationResult& r) {
  std::string header = kTrajectoryHeader;
  if (r.sensing) header += kSampledTrajectoryColumns;
  if (r.observer) header += kObserverTrajectoryColumns;
  std::vector<std::string> names;
  std::size_t begin = 0;
  for (std::size_t comma; (comma = header.find(',', begin)) != std::string::npos; begin = comma + 1) {
    names.push_back(header.substr(begin, comma - begin));
  }
  names.push_back(header.substr(begin));
  return names;
}

void trajectory_values(const SimulationResult& r, const LoopSample& s, const double** out) noexcept {
  const double* const main[] = {&s.t,      &s.q[0],   &s.q[1],   &s.dq[0],  &s.dq[1], &s.p_wc[0], &s.p_wc[1],
                                &s.theta,  &s.p_wo[0], &s.p_wo[1], &s.F[0],   &s.F[1],  &s.f[0],    &s.f[1],
                                &s.c[0],   &s.c[1],   &s.s[0],   &s.s[1],   &s.xi[0], &s.xi[1],   &s.u_d[0],
                                &s.u_d[1], &s.tau[0], &s.tau[1], &s.V,      &s.uv,    &s.z_norm};
  out = std::copy(std::begin(main), std::end(main), out);
  if (r.sensing) {
    *out++ = &s.s_used[0];
    *out++ = &s.s_used[1];
    *out++ = &s.frame_age;
  }
  if (r.observer) {
    *out++ = &s.p_wo_hat[0];
    *out++ = &s.p_wo_hat[1];
    *out++ = &s.dp_wo_hat[0];
    *out++ = &s.dp_wo_hat[1];
  }
}

void trajectory_row(const SimulationResult& r, const LoopSample& s, double* row) noexcept {
  std::array<const double*, kMaxTrajectoryColumns> values{};
  trajectory_values(r, s, values.data());
  const std::size_t n = trajectory_column_count(r);
  // −0 as +0, as the text prints it (x + 0.0 changes nothing else, NaN included).
  for (std::size_t i = 0; i < n; ++i) row[i] = *values[i] + 0.0;
}

std::size_t trajectory_offsets(const SimulationResult& r, std::ptrdiff_t* out) noexcept {
  // The columns' places in one sample hold for all: the samples are one array of one struct.
  const LoopSample probe;
  std::array<const double*, kMaxTrajectoryColumns> values{};
  trajectory_values(r, probe, values.data());
  const std::size_t n = trajectory_column_count(r);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = reinterpret_cast<const char*>(values[i]) - reinterpret_cast<const char*>(&probe);
  }
  return n;
}

void clear_negative_zeros(SimulationResult& r) noexcept {
  std::array<std::ptrdiff_t, kMaxTrajectoryColumns> offsets{};
  const std::size_t n = trajectory_offsets(r, offsets.data());
  for (LoopSample& s : r.samples) {
    char* const base = reinterpret_cast<char*>(&s);
    for (std::size_t i = 0; i < n; ++i) {
      double& v = *reinterpret_cast<double*>(base + offsets[i]);
      if (v == 0.0) v = 0.0;  // written only where it is zero: −0 becomes +0, nothing else changes
    }
  }
}

std::string trajectory_csv(const SimulationResult& r) {
  std::string out;
  out.reserve((r.samples.size() + 1) * 27 * 24);
  trajectory_rows(r, out, static_cast<std::size_t>(-1), [](const std::string&) {});
  return out;
}

void write_trajectory_csv(const std::filesystem::path& path, const SimulationResult& r) {
  // A 64 KiB buffer instead of the whole text: a long run's file never sits in memory whole.
  constexpr std::size_t kChunk = 64 * 1024;
  write_atomically(path, [&](TempFile& file) {
    std::string buffer;
    // Room for one more row of the widest file: its columns of at most 24 characters and a comma.
    buffer.reserve(kChunk + kMaxTrajectoryColumns * 25);
    trajectory_rows(r, buffer, kChunk, [&](const std::string& text) {
      file.write(text.data(), text.size());
    });
  });
}

nlohmann::ordered_json io_detail::sensing_summary(const Scenario& sc, const SensingReport& sr) {
  return sensing_summary(sr, sc.plant_kind, sc.vision.source);
}

nlohmann::ordered_json io_detail::sensing_summary(const SensingReport& sr, SimulationPlant plant, CameraSource source) {
  using J = nlohmann::ordered_json;
  J sensing = {{"ticks", sr.ticks},
               {"frames_captured", sr.frames_captured},
               {"frames_lost", sr.frames_lost},
               {"frames_used", sr.frames_used},
               {"max_frame_age", sr.max_frame_age},
               {"saturated_ticks", sr.saturated_ticks}};
  if (plant == SimulationPlant::mujoco) sensing["frame_capture"] = "first MuJoCo step at or after t_j";
  // Only the rendered camera's detector loses a target: the model camera's summaries stay as they were.
  if (source == CameraSource::rendered) {
    sensing["frames_target_lost"] = sr.frames_target_lost;
    sensing["first_target_lost"] = sr.first_target_lost >= 0 ? J(sr.first_target_lost) : J();
  }
  return sensing;
}

nlohmann::ordered_json run_summary(const Scenario& sc, const ClosedLoop& loop, const SimulationResult& r) {
  using J = nlohmann::ordered_json;
  J j;
  j["scenario"] = sc.name;
  j["status"] = to_string(r.status);
  j["visforce_version"] = kVersion;

  LoopSample fin;
  loop.evaluate(r.final_time, r.final_state, fin);
  j["final"] = {{"t", r.final_time}, {"q", final_pair(fin.q)}, {"s", final_pair(fin.s)}, {"xi", final_pair(fin.xi)}};

  double max_dq = 0, max_tau = 0, min_det = INFINITY, min_Fx = INFINITY, max_rise = 0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const LoopSample& s = r.samples[k];
    max_dq = std::max(max_dq, s.dq.cwiseAbs().maxCoeff());
    max_tau = std::max(max_tau, s.tau.cwiseAbs().maxCoeff());
    min_det = std::min(min_det, std::abs(s.det_J));
    min_Fx = std::min(min_Fx, s.F[0]);
    if (k) max_rise = std::max(max_rise, s.V - r.samples[k - 1].V);
  }
  io_detail::put_run_figures(
      j, {r.samples.empty(), max_dq, max_tau, "min_abs_det_J", min_det, min_Fx,
          r.samples.empty() ? fin.V : r.samples.front().V, fin.V, max_rise, r.final_state[kSupplyIntegral],
          r.final_state[kZEnergy], r.final_state[kWEnergy], r.samples.size(), r.steps, r.rhs_evaluations});
  if (r.sensing) j["sensing"] = io_detail::sensing_summary(sc, *r.sensing);
  if (r.observer) j["observer"] = observer_summary(*r.observer);
  J events = J::array();
  for (const Event& e : r.events) events.push_back({{"t", e.t}, {"kind", to_string(e.kind)}, {"detail", e.detail}});
  j["events"] = events;
  j["resolved_scenario"] = scenario_to_json(sc);
  return j;
}

namespace {

// camera.csv of either arm's frames: `header`'s columns, q's entries between f_model and p_wo.
template <class Record>
std::string camera_csv_text(const std::vector<Record>& frames, const std::string& header) {
  std::string out = header;
  out += '\n';
  const std::size_t columns = frames.empty() ? 15 : 13 + static_cast<std::size_t>(frames.front().q.size());
  out.reserve(frames.size() * columns * 25 + out.size());
  const auto cell = [&](double v) {
    out += ',';
    append_exact(out, v);
  };
  for (const Record& fr : frames) {
    const FrameCapture& c = fr.capture;
    out += std::to_string(fr.j);
    cell(fr.t);
    out += c.found ? ",1" : ",0";
    out += c.touches_border ? ",1" : ",0";
    if (c.found) {
      cell(c.pixel[0]);
      cell(c.pixel[1]);
    } else {
      out += ",,";
    }
    cell(c.area);
    if (c.found) {
      cell(c.f[0]);
      cell(c.f[1]);
    } else {
      out += ",,";
    }
    cell(fr.f_model[0]);
    cell(fr.f_model[1]);
    for (Eigen::Index i = 0; i < fr.q.size(); ++i) cell(fr.q[i]);
    cell(fr.p_wo[0]);
    cell(fr.p_wo[1]);
    out += '\n';
  }
  return out;
}

template <class Record>
nlohmann::ordered_json detection_summary_of(const std::vector<Record>& frames) {
  using J = nlohmann::ordered_json;
  std::uint64_t found = 0, border = 0, none = 0;
  double sum = 0, max = 0;
  for (const Record& fr : frames) {
    if (fr.capture.found) {
      const double e = (fr.capture.f - fr.f_model).norm();
      ++found;
      sum += e;
      max = std::max(max, e);
    } else if (fr.capture.touches_border) {
      ++border;
    } else {
      ++none;
    }
  }
  J j;
  j["frames"] = frames.size();
  j["frames_found"] = found;
  j["frames_on_border"] = border;
  j["frames_without_target"] = none;
  j["mean_error_px"] = found ? J(sum / static_cast<double>(found)) : J();
  j["max_error_px"] = found ? J(max) : J();
  return j;
}

}  // namespace

std::string camera_csv_header(std::size_t dof) {
  std::string h = "j,t,found,touches_border,u,v,area,fx,fy,fx_model,fy_model";
  for (std::size_t i = 1; i <= dof; ++i) h += ",q" + std::to_string(i);
  return h + ",xo,yo";
}

std::string camera_csv(const std::vector<CameraFrameRecord>& frames) { return camera_csv_text(frames, kCameraCsvHeader); }

std::string camera_csv(const std::vector<ChainCameraFrameRecord>& frames, std::size_t dof) {
  return camera_csv_text(frames, camera_csv_header(dof));
}

void write_camera_csv(const std::filesystem::path& path, const std::vector<CameraFrameRecord>& frames) {
  write_file_atomically(path, camera_csv(frames));
}

nlohmann::ordered_json detection_summary(const std::vector<CameraFrameRecord>& frames) {
  return detection_summary_of(frames);
}

nlohmann::ordered_json detection_summary(const std::vector<ChainCameraFrameRecord>& frames) {
  return detection_summary_of(frames);
}

nlohmann::ordered_json camera_summary(const Scenario& sc, const SimulationResult& r, const std::string& gl,
                                      const std::string& renderer) {
  return camera_summary(sc, detection_summary(r.camera_frames), gl, renderer);
}

nlohmann::ordered_json camera_summary(const Scenario& sc, nlohmann::ordered_json detection, const std::string& gl,
                                      const std::string& renderer) {
  using J = nlohmann::ordered_json;
  J j;
  j["source"] = to_string(sc.vision.source);
  const auto& size = sc.plant.camera.image_size;
  j["image_size"] = size ? J{(*size)[0], (*size)[1]} : J();
  j["gl"] = gl;
  j["renderer"] = renderer;
  j["detection"] = std::move(detection);
  return j;
}

void insert_before_events(nlohmann::ordered_json& summary, const std::string& key, nlohmann::ordered_json value) {
  nlohmann::ordered_json out;
  bool done = false;
  for (auto it = summary.begin(); it != summary.end(); ++it) {
    if (!done && it.key() == "events") {
      out[key] = std::move(value);
      done = true;
    }
    if (it.key() != key) out[it.key()] = it.value();
  }
  if (!done) out[key] = std::move(value);
  summary = std::move(out);
}

// A value that is not finite is null with its reason: JSON has no such number, and nlohmann would
// write null without a word.
nlohmann::ordered_json observer_summary(const ObserverReport& o) {
  using J = nlohmann::ordered_json;
  J j;
  const auto value = [&](const char* key, double v) {
    if (std::isfinite(v)) {
      j[key] = v;
    } else {
      j[key] = J();
      j[std::string(key) + "_reason"] = "not finite (" + format_shortest(v) + "): the estimate diverged";
    }
  };
  value("velocity_error_energy", o.velocity_error_energy);
  value("max_position_error", o.max_position_error);
  j["updates"] = o.updates;
  return j;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
  write_atomically(path, [&](TempFile& out) { out.write(content.data(), content.size()); });
}

}  // namespace visforce
