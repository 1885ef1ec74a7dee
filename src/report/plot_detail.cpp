// The figures' shared pieces (plot_detail.hpp): file names, data files, labels, line styles and
// the gnuplot call.
#include <algorithm>
#include <cmath>
#include <set>

#include "core/format.hpp"
#include "report/plot_detail.hpp"
#include "visforce/io/output.hpp"

namespace visforce {
namespace plot_detail {

std::string safe_file_name(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == '-' || ch == '.';
    out += ok ? ch : '_';
  }
  if (out.empty() || out[0] == '.') out.insert(out.begin(), '_');
  return out;
}

std::string trajectory_columns(const RunData& run, const std::vector<std::string>& columns) {
  std::vector<std::size_t> idx;
  for (const std::string& c : columns) idx.push_back(run.trajectory.column(c));
  std::string out = "#";
  for (const std::string& c : columns) out += " " + c;
  out += '\n';
  for (std::size_t r = 0; r < run.trajectory.rows(); ++r) {
    bool finite = true;
    for (const std::size_t i : idx) finite = finite && run.trajectory.number(r, i).has_value();
    if (!finite) continue;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      if (k) out += ' ';
      out += run.trajectory.text[r][idx[k]];
    }
    out += '\n';
  }
  return out;
}

std::string write_data(const std::filesystem::path& dir, const std::string& name, const std::string& content,
                       std::vector<std::filesystem::path>& written) {
  write_file_atomically(dir / kScriptFolder / name, content);
  written.push_back(dir / kScriptFolder / name);
  return name;
}

std::string run_label(const RunData& run, const std::vector<const RunData*>& group) {
  std::set<std::string> scenarios, loops, plants, sensings, control_rates, sources;
  for (const RunData* r : group) {
    scenarios.insert(r->scenario);
    sources.insert(r->camera_source);
    loops.insert(r->target_velocity);
    plants.insert(r->plant_name());
    sensings.insert(sensing_label(*r));
    if (!control_rate_label(*r).empty()) control_rates.insert(control_rate_label(*r));
  }
  std::vector<std::string> parts;
  if (scenarios.size() > 1) parts.push_back(run.scenario);
  if (loops.size() > 1) parts.push_back("target velocity " + run.target_velocity);
  if (control_rates.size() > 1 && !control_rate_label(run).empty()) parts.push_back(control_rate_label(run));
  if (sensings.size() > 1) parts.push_back(sensing_label(run));
  if (sources.size() > 1) parts.push_back(run.camera_source + " camera");
  if (plants.size() > 1 || parts.empty()) parts.push_back(run.plant_name());
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? ", " : "") + parts[i];
  return s;
}

std::array<std::array<double, 2>, 5> turned_rectangle(double x, double y, double theta, double half_w, double half_h) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double corners[5][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}};
  std::array<std::array<double, 2>, 5> out{};
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double fx = corners[i][0] * half_w, fy = corners[i][1] * half_h;
    out[i] = {x + c * fx - s * fy, y + s * fx + c * fy};
  }
  return out;
}

int line_style(const RunData& run) {
  const int colour = run.target_velocity == "unknown" ? 2 : 1;
  return run.plant == RunPlant::mujoco ? colour + 6 : colour;  // MuJoCo: dashed, green or purple
}

std::string line_spec(const RunData& run, const std::vector<const RunData*>& group) {
  // The estimated loop: bluish green, beside known (blue) and unknown (vermilion); dashed on MuJoCo.
  if (run.target_velocity == "estimated" && !run.resolved().contains("sensing")) {
    return std::string("lc rgb \"#009E73\" lw 2 dt ") + (run.plant == RunPlant::mujoco ? "(8,5)" : "1");
  }
  if (!run.resolved().contains("sensing")) return "ls " + std::to_string(line_style(run));
  // Sampled runs: thinner, a colour of their own each (the rest of the Okabe-Ito palette), dotted
  // when the target velocity is unknown.
  static const char* colours[] = {"#000000", "#56B4E9", "#E69F00", "#CC79A7", "#009E73", "#999999"};
  std::size_t i = 0;
  for (const RunData* r : group) {
    if (r == &run) break;
    if (r->resolved().contains("sensing")) ++i;
  }
  return std::string("lc rgb \"") + colours[i % std::size(colours)] + "\" lw 1.5 dt " +
         (run.target_velocity == "unknown" ? "(2,3)" : "1");
}

std::string gains_text(const RunData& run) {
  const auto& a = run.resolved().value("analysis", nlohmann::json::object());
  if (a.contains("gamma") && a["gamma"].is_number()) {
    return "stated γ = " + format_short(a["gamma"].get<double>());
  }
  return "";
}

void render(const std::filesystem::path& dir, const std::string& name, const std::string& script,
            const std::vector<FigureFormat>& formats, std::vector<std::filesystem::path>& written) {
  const auto files = render_figure(dir, name, script, formats);
  written.push_back(dir / kScriptFolder / (name + ".gp"));
  written.insert(written.end(), files.begin(), files.end());
}

}  // namespace plot_detail

}  // namespace visforce
