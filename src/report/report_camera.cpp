// The report's section "On a real camera": the sampled runs and the margins folders it finds, and
// the rows of their tables.
#include <algorithm>
#include <cmath>

#include "core/format.hpp"
#include "report/report_doc.hpp"
#include "visforce/report/report.hpp"

namespace visforce::report_detail {

std::vector<std::filesystem::path> folders_with(const std::filesystem::path& parent, const char* file) {
  std::vector<std::filesystem::path> dirs;
  if (std::filesystem::is_directory(parent)) {
    for (const auto& e : std::filesystem::directory_iterator(parent)) {
      if (e.is_directory() && std::filesystem::exists(e.path() / file)) dirs.push_back(e.path());
    }
  }
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

/// The sampled runs of a report: DIR/sampled/*/ with a summary.json whose scenario has a `sensing`
/// section, in name order.
std::vector<RunData> sampled_runs(const std::filesystem::path& dir) {
  std::vector<RunData> runs;
  for (const auto& d : folders_with(dir / kSampledFolder, "summary.json")) {
    RunData r = load_run(d);
    if (r.plant == RunPlant::analytic && r.resolved().contains("sensing")) runs.push_back(std::move(r));
  }
  return runs;
}

/// What `visforce margins` wrote into DIR/margins/*/ (the folders with margins.json), in name order.
std::vector<std::filesystem::path> margins_folders(const std::filesystem::path& dir) {
  return folders_with(dir / kMarginsFolder, "margins.json");
}

namespace {

/// A reason from margins.json as a code span (its own words, numbers included, not the report's).
std::string reason_text(const Json& node, const char* key) {
  std::string r = node.is_object() && node.contains(key) && node[key].is_string() ? node[key].get<std::string>()
                                                                                  : "no reason given";
  std::replace(r.begin(), r.end(), '`', '\'');
  std::replace(r.begin(), r.end(), '|', '/');
  return "none: `" + r + "`";
}

}  // namespace

/// The table of one margins folder: its scenario and operating point, ρ, the decay rate and the
/// three margins, every number through `src`; a margin that is null prints its reason.
std::vector<std::vector<std::string>> margins_rows(const Json& m, const std::string& file, Sources& src) {
  const Json cam = m.value("camera", Json::object()), force = m.value("force_sensor", Json::object());
  std::vector<std::vector<std::string>> rows = {{"quantity", "value", "from `margins.json`"}};
  rows.push_back({"scenario", "`" + m.value("scenario", std::string("?")) + "`", "scenario"});
  rows.push_back({"controller rate [Hz]", src.number(m, file, "/control_rate", 4), "control_rate"});
  rows.push_back({"camera rate [Hz]", src.number(m, file, "/camera/rate", 4), "camera.rate"});
  rows.push_back({"camera latency [ms]", src.number(m, file, "/camera/latency", 3, 1000), "camera.latency"});
  rows.push_back({"ρ, the spectral radius of Φ over one period (< 1: locally stable)", src.number(m, file, "/rho", 4), "rho"});
  rows.push_back({"decay rate −ln ρ / P [1/s]", src.number(m, file, "/decay_rate", 4), "decay_rate"});
  std::string camera;
  if (cam.contains("delay_margin") && cam["delay_margin"].is_number()) {
    camera = src.number(m, file, "/camera/delay_margin", 3, 1000) + " ms";
    const std::string frames = src.number(m, file, "/camera/delay_margin_frames", 3);
    if (frames != "—") camera += " (" + frames + " frames)";
  } else {
    camera = reason_text(cam, "reason");
  }
  rows.push_back({"camera delay margin", camera, "camera.delay_margin, camera.delay_margin_frames"});
  rows.push_back({"force sensor delay margin",
                  force.contains("delay_margin") && force["delay_margin"].is_number()
                      ? src.number(m, file, "/force_sensor/delay_margin", 3, 1000) + " ms"
                      : reason_text(force, "reason"),
                  "force_sensor.delay_margin"});
  rows.push_back({"control-rate margin (lowest stable control rate) [Hz]",
                  m.contains("control_rate_margin") && m["control_rate_margin"].is_number()
                      ? src.number(m, file, "/control_rate_margin", 4)
                      : reason_text(m, "control_rate_reason"),
                  "control_rate_margin"});
  return rows;
}

/// The camera a sampled run had: (rate [Hz], latency [s]).
std::pair<double, double> camera_of(const RunData& r) {
  const auto& cam = r.resolved().at("sensing").value("camera", Json::object());
  return {cam.value("rate", 0.0), cam.value("latency", 0.0)};
}

/// "camera 30 Hz, latency 33.3 ms (one frame)": the row's name.
std::string camera_text(double rate, double latency) {
  std::string t = "camera " + format_short(rate, 4) + " Hz, ";
  if (latency == 0) return t + "no latency";
  t += "latency " + format_short(1000 * latency, 3) + " ms";
  // One frame: the latency 1/rate, as the run was given it (to the schedule's tolerance).
  if (std::abs(latency - 1 / rate) <= 1e-9) t += " (one frame)";
  return t;
}

}  // namespace visforce::report_detail
