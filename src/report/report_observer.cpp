// The report's section "Estimating the target": the runs of scripts/observer-runs.sh in DIR/observer/,
// as three tables (the loops at two latencies on both plants, a wrong depth, camera noise), the sine's
// floor, and the figure of the estimate against the truth.
#include <cmath>
#include <map>
#include <optional>

#include "report/report_doc.hpp"
#include "visforce/io/output.hpp"
#include "visforce/report/report.hpp"

namespace visforce::report_detail {
namespace {

// A run's cell: its empirical L2 gain, or "diverged at t = …" with the time of the event.
std::string gain_cell(const std::map<std::string, RunData>& runs, const std::string& name, Sources& src) {
  const auto it = runs.find(name);
  if (it == runs.end()) return "—";
  const RunData& r = it->second;
  const std::string file = std::string(kObserverFolder) + "/" + r.folder + "/summary.json";
  if (r.summary.value("status", std::string()) == "ok") return src.number(r.summary, file, "/empirical_l2_gain", 4);
  const Json& events = r.summary.value("events", Json::array());
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (events[i].value("kind", std::string()) == "diverged") {
      return "diverged at t = " + src.number(r.summary, file, "/events/" + std::to_string(i) + "/t", 3) + " s";
    }
  }
  return "failed";
}

// The standard deviation of column `c` over the samples with t >= t0.
double steady_sd(const RunData& r, const char* c, double t0) {
  const CsvTable& t = r.trajectory;
  const std::size_t ct = t.column("t"), cc = t.column(c);
  double n = 0, mean = 0, m2 = 0;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const auto tk = t.number(k, ct), v = t.number(k, cc);
    if (!tk || !v || *tk < t0) continue;
    n += 1;
    const double d = *v - mean;
    mean += d / n;
    m2 += d * (*v - mean);
  }
  return n > 1 ? std::sqrt(m2 / n) : std::nan("");
}

// `data` written to DIR/report_data/NAME, where the report cites it from; returns that citation.
std::string write_report_data(const std::filesystem::path& dir, const std::string& name, const nlohmann::ordered_json& data) {
  std::filesystem::create_directories(dir / kReportDataFolder);
  write_file_atomically(dir / kReportDataFolder / name, data.dump(2) + "\n");
  return std::string(kReportDataFolder) + "/" + name;
}

// The sine's floor: ∫‖z‖² over the first 67 ms, before frame 1 is in use, against the 5 s run's ∫‖w‖².
// No causal loop knows the target's velocity before then, so one of the sine and its mirror has at
// least that ∫‖z‖² (docs/observer.md, "The sine's floor"). report_data/observer_floor.json keeps it.
void floor_paragraph(const std::filesystem::path& dir, const std::map<std::string, RunData>& runs,
                     std::vector<Block>& doc, Sources& src) {
  const auto blind = runs.find("sine_predicted_blind"), whole = runs.find("sine_predicted_33ms");
  if (blind == runs.end() || whole == runs.end()) return;
  // Each a number where visforce writes it, or no paragraph: a run folder of another shape is not this one.
  const auto number_at = [](const Json& j, const char* pointer) -> std::optional<double> {
    const Json::json_pointer p(pointer);
    if (!j.is_object() || !j.contains(p) || !j.at(p).is_number()) return std::nullopt;
    return j.at(p).get<double>();
  };
  const auto z = number_at(blind->second.summary, "/z_energy");
  const auto until = number_at(blind->second.summary, "/resolved_scenario/simulation/duration");
  const auto w = number_at(whole->second.summary, "/w_energy");
  if (!z || !until || !w || !(*w > 0) || !std::isfinite(*z) || !std::isfinite(*w)) return;
  nlohmann::ordered_json floor = {{"z_energy_before_frame_1", *z}, {"until", *until}, {"w_energy_5s", *w},
                                  {"gain_floor", std::sqrt(*z / *w)}};
  const std::string file = write_report_data(dir, "observer_floor.json", floor);
  doc.push_back({Block::paragraph, 0,
                 "The sine's floor. The sine target starts at full speed; its velocity is first in frame 1, in use from "
                 "the tick at " + src.number(floor, file, "/until", 3, 1000) +
                     " ms. Until then no causal loop knows which way the target moves (the predicted loop's torques "
                     "are those of the mirrored sine, bit for bit), and the target alone puts ∫‖z‖² = " +
                     src.number(floor, file, "/z_energy_before_frame_1") + " into the run (`" + std::string(kObserverFolder) +
                     "/sine_predicted_blind`). Against the 5 s run's ∫‖w‖² = " + src.number(floor, file, "/w_energy_5s") +
                     ", one of the two sines has an empirical L2 gain of at least " +
                     src.number(floor, file, "/gain_floor") + " under any causal observer or controller (to first order in the target's motion).",
                 {}, "", ""});
}

}  // namespace

void observer_section(const std::filesystem::path& dir, std::vector<Block>& doc, Sources& src) {
  std::map<std::string, RunData> runs;
  for (const auto& d : folders_with(dir / kObserverFolder, "summary.json")) {
    RunData r = load_run(d);
    runs.emplace(r.folder, std::move(r));
  }
  if (runs.empty()) return;
  doc.push_back({Block::heading, 2, "Estimating the target", {}, "", ""});
  doc.push_back({Block::paragraph, 0,
                 "The estimated loop (`controller.target_velocity: estimated`, docs/observer.md): a Kalman filter on "
                 "the target's position in Σ_w, run on the frames' capture times with the camera's motion taken from "
                 "the encoders, feeds ṗ̂_wo forward in ṡ; with `image: predicted` s is formed from the image predicted "
                 "to each tick against the encoders instead of the stale frame. Gain A, a 1 kHz controller and a 30 Hz "
                 "camera; the line target of `scenarios/observer_30hz.yaml` (constant-velocity model) and the sine "
                 "(0.02 m, 0.5 Hz) of `scenarios/observer_sine_30hz.yaml` (constant-acceleration model). Empirical L2 "
                 "gains over 5 s; `unknown` is the loop that uses the frame with ṗ_wo = 0.",
                 {}, "", ""});
  std::vector<std::vector<std::string>> rows = {{"target, latency, plant", "unknown (frame)", "estimated, frame",
                                                 "estimated, predicted"}};
  for (const std::string target : {"line", "sine"}) {
    for (const std::string c : {"33ms", "100ms", "33ms_mujoco"}) {
      std::vector<std::string> row = {target + ", " + (c == "100ms" ? "100 ms" : "33 ms") +
                                      (c == "33ms_mujoco" ? ", MuJoCo" : ", analytic")};
      for (const std::string loop : {"unknown", "frame", "predicted"}) {
        // The 33 ms MuJoCo runs carry the plant as a suffix.
        const std::string name = target + "_" + loop + "_" + c;
        row.push_back(gain_cell(runs, name, src));
      }
      rows.push_back(row);
    }
  }
  doc.push_back({Block::table, 0, "", rows, "", ""});

  doc.push_back({Block::paragraph, 0,
                 "The predicted loop with the observer's belief of the depth wrong (`controller.observer.depth`; "
                 "the true depth is 0.5 m), 33 ms latency:",
                 {}, "", ""});
  std::vector<std::vector<std::string>> depth = {{"target", "ẑ = 0.35 m (−30 %)", "0.45 m (−10 %)", "0.5 m (true)",
                                                  "0.55 m (+10 %)", "0.65 m (+30 %)"}};
  for (const std::string target : {"line", "sine"}) {
    depth.push_back({target, gain_cell(runs, target + "_predicted_depth0.35", src),
                     gain_cell(runs, target + "_predicted_depth0.45", src), gain_cell(runs, target + "_predicted_33ms", src),
                     gain_cell(runs, target + "_predicted_depth0.55", src),
                     gain_cell(runs, target + "_predicted_depth0.65", src)});
  }
  doc.push_back({Block::table, 0, "", depth, "", ""});

  // The jitter is computed here from trajectory.csv; report_data/observer_jitter.json keeps it citable.
  nlohmann::ordered_json jitter = nlohmann::ordered_json::object();
  for (const std::string loop : {"unknown", "frame", "predicted"}) {
    const auto it = runs.find("line_" + loop + "_noise");
    if (it == runs.end()) continue;
    jitter[loop] = {{"F_ex_sd", steady_sd(it->second, "s1", 3.0)}, {"c_ey_sd", steady_sd(it->second, "s2", 3.0)}};
  }
  if (!jitter.empty()) {
    const std::string file = write_report_data(dir, "observer_jitter.json", jitter);
    doc.push_back({Block::paragraph, 0,
                   "With 0.5 px of camera noise (line target, at rest from 2 s): the standard deviations over the "
                   "steady state t ∈ [3, 5] s, computed from each run's trajectory.csv (`" + file + "`):",
                   {}, "", ""});
    std::vector<std::vector<std::string>> j = {{"loop", "F_ex [N]", "c_ey [px]"}};
    for (auto it = jitter.begin(); it != jitter.end(); ++it) {
      j.push_back({it.key(), src.number(jitter, file, "/" + it.key() + "/F_ex_sd", 3),
                   src.number(jitter, file, "/" + it.key() + "/c_ey_sd", 3)});
    }
    doc.push_back({Block::table, 0, "", j, "", ""});
  }
  floor_paragraph(dir, runs, doc, src);
  if (std::filesystem::exists(dir / "observer.png")) {
    const std::string svg = std::filesystem::exists(dir / "observer.svg") ? "observer.svg" : "";
    doc.push_back({Block::figure, 0,
                   "The estimate against the truth in the two observer scenarios: ṗ̂_wo,y against the target's ẏ_wo, and "
                   "the position error of the estimate predicted to each sample (log scale).",
                   {}, "observer.png", svg});
  }
}

}  // namespace visforce::report_detail
