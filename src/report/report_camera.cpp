// The report's section "On a real camera": the sampled runs and the margins folders it finds, the
// rows of their tables, and the section itself.
#include <algorithm>
#include <cmath>
#include <set>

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
    check_urdf_summary(r);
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

namespace {

/// A row of a scenario's table: `name`, then for each loop (known, unknown) the run `run_of(loop)`
/// (summary.json under `parent`): its empirical L2 gain and status, "not run" without one; then the
/// folders of those found.
template <class RunOf>
std::vector<std::string> loop_row(std::string name, const std::string& parent, RunOf run_of, Sources& src) {
  std::vector<std::string> row = {std::move(name)};
  std::string folders;
  for (const std::string loop : {"known", "unknown"}) {
    const RunData* r = run_of(loop);
    if (!r) {
      row.push_back("—");
      row.push_back("not run");
      continue;
    }
    const std::string status = r->summary.value("status", "?");
    const std::string file = parent + r->folder + "/summary.json";
    row.push_back(status == "failed" ? "— (diverged)" : src.number(r->summary, file, "/empirical_l2_gain"));
    row.push_back(status);
    folders += (folders.empty() ? "`" : ", `") + r->folder + "`";
  }
  row.push_back(folders.empty() ? "—" : folders);
  return row;
}

/// The table of scenario `sc`: its continuous loop (of `runs`), then each camera of its `sampled`
/// runs by rate (fastest first) and latency.
void sampled_table(const std::string& sc, const std::vector<RunData>& runs, const std::vector<RunData>& sampled,
                   std::vector<Block>& doc, Sources& src) {
  std::vector<std::pair<double, double>> cameras;
  const RunData* first = nullptr;
  for (const RunData& r : sampled) {
    if (r.scenario != sc) continue;
    first = first ? first : &r;
    if (std::find(cameras.begin(), cameras.end(), camera_of(r)) == cameras.end()) cameras.push_back(camera_of(r));
  }
  std::sort(cameras.begin(), cameras.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  add_heading(doc, 3, "`" + sc + "`" + (first->urdf_arm ? " on " + arm_text(*first) : std::string()));
  add_paragraph(doc, "Controller at " + format_short(first->resolved().at("sensing").value("control_rate", 0.0), 4) +
                         " Hz. The sampled runs are in `" + std::string(kSampledFolder) +
                         "/`, the continuous ones beside them.");
  std::vector<std::vector<std::string>> rows = {{"loop", "target velocity known: empirical L2 gain", "status",
                                                 "target velocity unknown: empirical L2 gain", "status", "run folders"}};
  auto continuous = [&](const std::string& loop) -> const RunData* {
    for (const RunData& r : runs) {
      if (r.scenario == sc && r.target_velocity == loop && r.plant == RunPlant::analytic &&
          !r.resolved().contains("sensing")) {
        return &r;
      }
    }
    return nullptr;
  };
  rows.push_back(loop_row("continuous loop", "", continuous, src));
  for (const auto& cam : cameras) {
    auto on_camera = [&](const std::string& loop) -> const RunData* {
      for (const RunData& s : sampled) {
        if (s.scenario == sc && s.target_velocity == loop && camera_of(s) == cam) return &s;
      }
      return nullptr;
    };
    rows.push_back(loop_row(camera_text(cam.first, cam.second), std::string(kSampledFolder) + "/", on_camera, src));
  }
  add_table(doc, std::move(rows));
}

/// The figure `name`.png of DIR with `caption`, linking `name`.svg when it is there.
void map_figure(const std::filesystem::path& dir, const std::string& name, std::string caption,
                std::vector<Block>& doc) {
  const std::string svg = std::filesystem::exists(dir / (name + ".svg")) ? name + ".svg" : "";
  doc.push_back({Block::figure, 0, std::move(caption), {}, name + ".png", svg});
}

/// The part "Stability margins of the sampled loop": what they are, the stability map when DIR has
/// it, and a table per margins folder.
void margins_part(const std::filesystem::path& dir, const std::vector<std::filesystem::path>& margins,
                  bool stability_map, std::vector<Block>& doc, Sources& src) {
  if (!margins.empty() || stability_map) {
    add_heading(doc, 3, "Stability margins of the sampled loop");
    add_paragraph(
        doc,
        "At the equilibrium (the target at rest, s = 0) the sampled loop is a linear periodic system; the "
        "monodromy Φ, its map over one period P of the sampling pattern (the least common multiple of the "
        "controller's and the camera's periods), decides local exponential stability: ρ = max |eig Φ| < 1. "
        "`visforce margins` computes it (in `" + std::string(kMarginsFolder) + "/`), with the delay margin (the "
        "largest latency L such that the loop is stable for every latency in [0, L]) of the camera and of the force "
        "sensor, and the lowest control rate at which it is still stable. A margin that does not exist is given "
        "with the reason `margins` states.");
  }
  if (stability_map) {
    map_figure(dir, "stability_map",
               "ρ over the camera's frame rate and latency (colour: blue stable, red unstable, white ρ = 1), with "
               "the ρ = 1 contour, the operating point, the delay margin on the map's grid (for each rate the "
               "largest latency of the grid up to which every cell is stable; the exact margin lies between it "
               "and the next grid latency) and the exact one at the scenario's rate. Where the camera sweep of the "
               "same scenario was given, each simulated cell of the same target velocity mode is marked: a circle "
               "converged, a cross diverged. ρ is Φ's over one period P of the sampling pattern, and P differs "
               "between rates (0.05 s at 20 Hz, 1 s at 19 Hz with a 1 kHz controller): the colours compare "
               "within a column, the boundary ρ = 1 across them.",
               doc);
  }
  for (const auto& d : margins) {
    const std::string folder = d.filename().string();
    const std::string file = std::string(kMarginsFolder) + "/" + folder + "/margins.json";
    add_heading(doc, 4, "`" + folder + "`");
    add_table(doc, margins_rows(read_json(d / "margins.json"), file, src));
  }
}

}  // namespace

void camera_section(const std::filesystem::path& dir, const std::vector<RunData>& runs,
                    const std::vector<RunData>& sampled, std::vector<Block>& doc, Sources& src) {
  const bool map = std::filesystem::exists(dir / "sampling_map.png");
  const std::vector<std::filesystem::path> margins = margins_folders(dir);
  const bool stability_map = std::filesystem::exists(dir / "stability_map.png");
  if (sampled.empty() && !map && margins.empty() && !stability_map) return;
  add_heading(doc, 2, "On a real camera");
  add_paragraph(doc,
                "The paper's controller acts continuously on an image known at once. On hardware it runs at a fixed "
                "rate and holds its torque between ticks, and the camera delivers frames at its own rate, each late by "
                "its latency (a scenario's `sensing` section, docs/scenario-format.md). The table gives the "
                "empirical L2 gain √(∫‖z‖²/∫‖w‖²) of the continuous loop and of the sampled ones: without latency the "
                "frame in use is up to one frame period old, with one frame of latency (1/rate) between one and two. "
                "A run that diverged (a joint rate above `sensing.divergence_rate`) stopped with status `failed`; its "
                "gain up to then is not shown.");
  std::set<std::string> scenarios;
  for (const RunData& r : sampled) scenarios.insert(r.scenario);
  for (const std::string& sc : scenarios) sampled_table(sc, runs, sampled, doc, src);
  if (map) {
    map_figure(dir, "sampling_map",
               "A sweep of the camera (in `make reproduce`, `sweeps/camera_rate_latency.yaml`): the empirical L2 "
               "gain over the camera's frame rate and latency (log colour scale), for each target velocity mode. "
               "Grey cells with a cross diverged; the dashed line is a latency of one frame; the continuous loop's "
               "gain is marked on the colour bar.",
               doc);
  }
  margins_part(dir, margins, stability_map, doc, src);
}

}  // namespace visforce::report_detail
