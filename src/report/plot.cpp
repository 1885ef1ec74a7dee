#include "visforce/report/plot.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <set>
#include <stdexcept>

#include "core/format.hpp"
#include "report/plot_detail.hpp"
#include "visforce/io/output.hpp"

namespace visforce {
namespace {

using namespace plot_detail;

/// One quantity drawn against t in one panel, for every run of the panel.
struct Panel {
  std::string title;
  std::string ylabel;
  std::string column;            ///< trajectory column
  std::vector<const RunData*> runs;
  bool log_y = false;
  std::optional<double> limit = std::nullopt;  ///< drawn as ±limit (a joint's effort limit)
};

/// A stack of panels over t, the time-series figures (Figs. 4-6, torques).
void time_figure(const std::string& name, const std::string& what, const std::vector<Panel>& panels,
                 const PlotOptions& o, std::vector<std::filesystem::path>& written) {
  // With sampled runs there are more curves than a legend inside a panel can hold: it goes below.
  bool sampled = false;
  for (const Panel& p : panels) {
    for (const RunData* r : p.runs) sampled = sampled || r->resolved().contains("sensing");
  }
  FigureStyle style;
  style.height = (sampled ? 500 : 380) * static_cast<int>(panels.size());
  if (panels.size() == 1 && !sampled) style.height = 600;
  std::string g = gnuplot_preamble(name, style, what);
  g += "set multiplot layout " + std::to_string(panels.size()) + ",1\n";
  g += sampled ? "set xlabel \"t [s]\"\nset key outside bottom center horizontal maxcols 2 font \",10\" spacing 1.0\n"
               : "set xlabel \"t [s]\"\nset key top right\n";
  // One data file per run: t and every column the figure draws of it, copied from trajectory.csv.
  std::map<const RunData*, std::vector<std::string>> columns;
  for (const Panel& p : panels) {
    for (const RunData* r : p.runs) {
      auto& c = columns[r];
      if (c.empty()) c.push_back("t");
      if (std::find(c.begin(), c.end(), p.column) == c.end()) c.push_back(p.column);
    }
  }
  std::map<const RunData*, std::string> files;
  for (const auto& [r, c] : columns) {
    files[r] = write_data(o.out_dir, name + "__" + safe_file_name(r->folder) + ".dat", trajectory_columns(*r, c), written);
  }
  for (const Panel& p : panels) {
    g += "set title " + gnuplot_label(p.title) + "\n";
    g += "set ylabel " + gnuplot_label(p.ylabel) + "\n";
    // A log axis starts at 1e-8: below it ‖z‖ is at the integrator's tolerance (rtol 1e-9 of O(1) values).
    g += p.log_y ? "set logscale y\nset format y \"10^{%T}\"\nset yrange [1e-8:*]\n"
                 : "unset logscale y\nset format y \"%g\"\nset yrange [*:*]\n";
    std::string plot = "plot ";
    for (std::size_t i = 0; i < p.runs.size(); ++i) {
      const RunData& r = *p.runs[i];
      const auto& c = columns[&r];
      const std::string col = std::to_string(std::find(c.begin(), c.end(), p.column) - c.begin() + 1);
      if (i) plot += ", \\\n     ";
      const std::string y = p.log_y ? "($" + col + " > 0 ? $" + col + " : 1/0)" : col;
      plot += "\"" + files[&r] + "\" using 1:" + y + " with lines " + line_spec(r, p.runs) +
              " title " + gnuplot_text(run_label(r, p.runs));
    }
    if (p.limit) {
      plot += ", \\\n     " + format_exact(*p.limit) + " with lines lc rgb \"black\" dt 2 title \"effort limit\", \\\n     " +
              format_exact(-*p.limit) + " with lines lc rgb \"black\" dt 2 notitle";
    }
    g += plot + "\n";
  }
  g += "unset multiplot\n";
  render(o.out_dir, name, g, o.formats, written);
}

std::vector<const RunData*> all(const std::vector<RunData>& runs) {
  std::vector<const RunData*> v;
  for (const RunData& r : runs) v.push_back(&r);
  return v;
}

/// One panel per joint of `column` i (xi1, xi2, ...: as many as the arm with the most joints has), each
/// with the runs that have that joint.
std::vector<Panel> joint_panels(const std::vector<RunData>& runs, const std::string& symbol, const std::string& unit,
                                const std::string& column) {
  std::vector<Panel> panels;
  for (std::size_t i = 1;; ++i) {
    const std::string c = column + std::to_string(i);
    std::vector<const RunData*> rs;
    for (const RunData& r : runs) {
      if (r.trajectory.find_column(c)) rs.push_back(&r);
    }
    if (rs.empty() && i > 2) break;
    const std::string s = symbol + "_" + std::to_string(i);
    panels.push_back({s + "(t)", s + " [" + unit + "]", c, rs.empty() ? all(runs) : rs});
  }
  return panels;
}

void plot_xi(const std::vector<RunData>& runs, const PlotOptions& o, std::vector<std::filesystem::path>& w) {
  time_figure("fig4_xi", "ξ(t) = q̇ − u_d, eq. (20): the paper's Fig. 4", joint_panels(runs, "ξ", "rad/s", "xi"), o, w);
}

void plot_s(const std::vector<RunData>& runs, const PlotOptions& o, std::vector<std::filesystem::path>& w) {
  const auto rs = all(runs);
  if (!runs.empty() && runs.front().spatial) {
    time_figure("fig5_s", "The visual force error s = (s_F, s_c, e_R) of the three-dimensional task (docs/three-d.md)",
                {{"s_F(t) = F − F_d along the wall's normal", "s_F [N]", "sF", rs},
                 {"s_{c,x}(t): the virtual image along x_d", "s_{c,x} [px]", "scx", rs},
                 {"s_{c,y}(t): the virtual image along y_d", "s_{c,y} [px]", "scy", rs},
                 {"e_{R,x}(t) = sk(R_d^T R_c)^∨_x", "e_{R,x}", "eRx", rs},
                 {"e_{R,y}(t)", "e_{R,y}", "eRy", rs},
                 {"e_{R,z}(t)", "e_{R,z}", "eRz", rs}},
                o, w);
    return;
  }
  time_figure("fig5_s", "The visual force error s = (F_ex, c_ey), eqs. (13)-(14): the paper's Fig. 5",
              {{"F_{ex}(t) = F_x − F_{dx}", "F_{ex} [N]", "s1", rs},
               {"c_{ey}(t) = c_y − c_{dy}", "c_{ey} [px]", "s2", rs}},
              o, w);
}

void plot_torques(const std::vector<RunData>& runs, const PlotOptions& o, std::vector<std::filesystem::path>& w) {
  std::vector<Panel> panels = joint_panels(runs, "τ", "N m", "tau");
  // A three-dimensional run's summary gives the URDF's effort limits: drawn as ±limit in each panel.
  for (std::size_t i = 0; i < panels.size(); ++i) {
    for (const RunData* r : panels[i].runs) {
      const auto& arm = r->summary.value("arm", nlohmann::json::object());
      const auto limits = arm.value("effort_limits", nlohmann::json::array());
      if (i < limits.size() && limits[i].is_number()) {
        panels[i].limit = limits[i].get<double>();
        break;
      }
    }
  }
  time_figure("torques", "Joint torques τ of the control law (19)", panels, o, w);
}

void plot_z(const std::vector<RunData>& runs, const PlotOptions& o, std::vector<std::filesystem::path>& w) {
  std::map<std::string, std::vector<const RunData*>> by_scenario;
  for (const RunData& r : runs) by_scenario[r.scenario].push_back(&r);
  std::vector<Panel> panels;
  for (auto& [scenario, rs] : by_scenario) {
    std::stable_sort(rs.begin(), rs.end(), [](const RunData* a, const RunData* b) {
      return std::pair(a->plant, a->target_velocity) < std::pair(b->plant, b->target_velocity);
    });
    const std::string g = gains_text(*rs.front());
    panels.push_back({enhanced_literal(scenario) + (g.empty() ? "" : " (" + g + ")"), "‖z‖ (log scale)", "z", rs, true});
  }
  time_figure("fig6_z", "‖z(t)‖ with z = [ε_ξ ξ; ε_s s] (Theorem 2): the paper's Fig. 6", panels, o, w);
}

void plot_passivity(const std::vector<RunData>& runs, const PlotOptions& o, std::vector<std::filesystem::path>& w) {
  FigureStyle style;
  style.height = 760;
  const std::string name = "passivity";
  std::string g = gnuplot_preamble(name, style, "Lemma 1: V(t) − V(0) = ∫uᵀν dτ; Theorem 1: V decreases to 0");
  g += "set multiplot layout 2,1\nset xlabel \"t [s]\"\n";
  std::vector<std::string> files;
  for (const RunData& r : runs) {
    const CsvTable& t = r.trajectory;
    const std::size_t ct = t.column("t"), cV = t.column("V"), cu = t.column("uv");
    // A three-dimensional run's equality also has w's supply xᵀBw (docs/three-d.md, Lemma 1).
    const std::optional<std::size_t> cw = r.spatial ? t.find_column("supply_w") : std::nullopt;
    std::string out = cw ? "# t V-V(0) integral_of_(uv+supply_w) V   (the integral: trapezoidal rule over the samples)\n"
                         : "# t V-V(0) integral_of_uv V   (the integral: trapezoidal rule over the samples of uv)\n";
    double integral = 0, V0 = 0, t_prev = 0, u_prev = 0;
    bool first = true;
    for (std::size_t k = 0; k < t.rows(); ++k) {
      const auto tt = t.number(k, ct), V = t.number(k, cV);
      auto u = t.number(k, cu);
      if (u && cw) u = *u + t.number(k, *cw).value_or(0.0);
      if (!tt || !V || !u) continue;
      if (first) {
        V0 = *V;
        first = false;
      } else {
        integral += 0.5 * (*u + u_prev) * (*tt - t_prev);
      }
      t_prev = *tt;
      u_prev = *u;
      out += format_exact(*tt) + " " + format_exact(*V - V0) + " " + format_exact(integral) + " " + t.text[k][cV] + "\n";
    }
    files.push_back(write_data(o.out_dir, name + "__" + safe_file_name(r.folder) + ".dat", out, w));
  }
  const auto rs = all(runs);
  g += "set title \"Lemma 1: the storage V gained equals the energy supplied\"\n";
  g += "set ylabel \"energy [J]\"\nset key bottom right\n";
  std::string plot = "plot ";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string lab = run_label(runs[i], rs);
    const std::string prefix = runs.size() > 1 ? lab + ": " : "";
    if (i) plot += ", \\\n     ";
    plot += "\"" + files[i] + "\" using 1:2 with lines ls " + std::to_string(line_style(runs[i])) + " lw 5 title " +
            gnuplot_label(enhanced_literal(prefix) + "V(t) − V(0)") + ", \\\n     \"" + files[i] +
            "\" using 1:3 with lines lc rgb \"#F0E442\" lw 2 dt (6,4) title " +
            gnuplot_label(enhanced_literal(prefix) + (runs[i].spatial ? "∫_0^t (u^Tν + x^TBw) dτ (trapezoidal rule on the samples)"
                                                                       : "∫_0^t u^Tν dτ (trapezoidal rule on the samples)"));
  }
  g += plot + "\n";
  g += "set title \"Theorem 1: V(t) → 0\"\nset ylabel \"V [J]\"\nset logscale y\nset format y \"10^{%T}\"\n";
  g += "set key top right\n";
  plot = "plot ";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (i) plot += ", \\\n     ";
    plot += "\"" + files[i] + "\" using 1:($4 > 0 ? $4 : 1/0) with lines ls " + std::to_string(line_style(runs[i])) +
            " title " + gnuplot_label(enhanced_literal(runs.size() > 1 ? run_label(runs[i], rs) + ": " : "") + "V(t)");
  }
  g += plot + "\nunset multiplot\n";
  render(o.out_dir, name, g, o.formats, w);
}

}  // namespace

const std::vector<std::string>& figure_names() {
  static const std::vector<std::string> names = {"xi",          "s",   "z",         "passivity",   "torques",
                                                  "image_plane", "arm", "gamma_map", "sampling_map",
                                                  "stability_map", "tradeoff",  "observer"};
  return names;
}

std::string figure_file(const std::string& f) {
  if (f == "xi") return "fig4_xi";
  if (f == "s") return "fig5_s";
  if (f == "z") return "fig6_z";
  return f;
}

bool is_sweep_folder(const std::filesystem::path& dir) {
  return std::filesystem::exists(dir / "sweep.csv") && !std::filesystem::exists(dir / "summary.json");
}

namespace {

/// The cells of one line of sweep.csv: a field holding a comma or a quote is quoted, "" inside
/// standing for one quote (values such as [80, 40] and the messages are).
std::vector<std::string> sweep_cells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

}  // namespace

SweepData load_sweep(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "sweep.csv";
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(dir.string() + ": no sweep.csv (is it a folder written by visforce sweep?)");
  SweepData s;
  s.dir = dir;
  s.folder = std::filesystem::absolute(dir).lexically_normal().filename().string();
  if (s.folder.empty()) s.folder = std::filesystem::absolute(dir).lexically_normal().parent_path().filename().string();
  if (std::filesystem::exists(dir / "sweep.json")) {
    const nlohmann::json meta = read_json(dir / "sweep.json");
    if (meta.contains("base") && meta["base"].is_string()) s.base = meta["base"].get<std::string>();
  }
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(file.string() + ": empty");
  s.table.header = sweep_cells(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    s.table.text.push_back(sweep_cells(line));
    if (s.table.text.back().size() != s.table.header.size()) {
      throw std::invalid_argument(file.string() + ": line " + std::to_string(s.table.text.size() + 1) + " has " +
                                  std::to_string(s.table.text.back().size()) + " cells, the header " +
                                  std::to_string(s.table.header.size()));
    }
  }
  return s;
}

namespace {

std::vector<std::filesystem::path> plot_runs_unchecked(const std::vector<RunData>& runs, const PlotOptions& o,
                                                       const std::vector<SweepData>& sweeps,
                                                       const std::vector<MarginsData>& margins,
                                                       const std::vector<TuneData>& tunes) {
  if (runs.empty() && sweeps.empty() && margins.empty() && tunes.empty()) {
    throw std::invalid_argument("no run, sweep, margins or tune folder given");
  }
  const auto& known = figure_names();
  for (const std::string& f : o.figures) {
    if (std::find(known.begin(), known.end(), f) == known.end()) {
      throw std::invalid_argument("--figures " + f +
                                  ": not a figure (xi, s, z, passivity, torques, image_plane, arm, gamma_map, "
                                  "sampling_map, stability_map, tradeoff, observer)");
    }
  }
  // Data files are named after the run folders, so two folders of one name would overwrite each other.
  std::set<std::string> names;
  for (const RunData& r : runs) {
    if (!names.insert(safe_file_name(r.folder)).second) {
      throw std::invalid_argument("two run folders are named " + r.folder + ": give each run its own folder name");
    }
  }
  for (const SweepData& s : sweeps) {
    if (!names.insert(safe_file_name(s.folder)).second) {
      throw std::invalid_argument("two folders are named " + s.folder + ": give each sweep its own folder name");
    }
  }
  // Margins folders' data files carry the figure's name, so only margins folders can collide.
  std::set<std::string> margins_names;
  for (const MarginsData& m : margins) {
    if (!margins_names.insert(safe_file_name(m.folder)).second) {
      throw std::invalid_argument("two margins folders are named " + m.folder + ": give each its own folder name");
    }
  }
  // The three-dimensional runs' figures are their own (fig5_s has six panels): not mixed with planar ones.
  const auto is_spatial = [](const RunData& r) { return r.spatial; };
  const bool spatial = std::any_of(runs.begin(), runs.end(), is_spatial);
  if (spatial && !std::all_of(runs.begin(), runs.end(), is_spatial)) {
    throw std::invalid_argument("three-dimensional and planar runs cannot share figures: plot them apart");
  }
  const auto planar_only = [&](const std::string& f) {
    return (f == "arm" && !o.spatial_arm) || f == "gamma_map" || f == "observer";
  };
  const bool any_map = std::any_of(runs.begin(), runs.end(), [](const RunData& r) {
    return r.gamma_map("known").has_value() || r.gamma_map("unknown").has_value();
  });
  auto has_data = [&](const std::string& f) {
    if (spatial && planar_only(f)) return false;
    if (f == "gamma_map") return any_map;
    if (f == "sampling_map") return !sweeps.empty();
    if (f == "stability_map") return !margins.empty();
    if (f == "tradeoff") return !tunes.empty();
    if (f == "observer") return std::any_of(runs.begin(), runs.end(), [](const RunData& r) { return has_estimate(r); });
    return !runs.empty();
  };
  std::vector<std::string> figures = o.figures;
  if (figures.empty()) {
    for (const std::string& f : known) {
      if (has_data(f)) figures.push_back(f);
    }
  }
  for (const std::string& f : figures) {
    if (has_data(f)) continue;
    if (spatial && f == "arm") {
      throw std::invalid_argument("--figures arm: a three-dimensional arm is rendered by MuJoCo, and this plot has no "
                                  "renderer (PlotOptions::spatial_arm: visforce plot's, built with VISFORCE_WITH_VISION)");
    }
    if (spatial && planar_only(f)) {
      throw std::invalid_argument("--figures " + f + ": not drawn for a three-dimensional run yet (docs/three-d.md)");
    }
    if (f == "gamma_map") {
      throw std::invalid_argument("--figures gamma_map: no run folder holds gamma_map_known.csv or "
                                  "gamma_map_unknown.csv (run visforce certify into it first)");
    }
    if (f == "sampling_map") {
      throw std::invalid_argument("--figures sampling_map: no sweep folder (with sweep.csv) given");
    }
    if (f == "stability_map") {
      throw std::invalid_argument("--figures stability_map: no margins folder (with margins.json) given");
    }
    if (f == "tradeoff") {
      throw std::invalid_argument("--figures tradeoff: no tune folder (with tradeoff.csv) given");
    }
    if (f == "observer") {
      throw std::invalid_argument("--figures observer: no run of the estimated loop (with xo_hat, ..., vyo_hat) given");
    }
    throw std::invalid_argument("--figures " + f + ": no run folder (with summary.json) given");
  }
  std::filesystem::create_directories(o.out_dir / kScriptFolder);
  std::vector<std::filesystem::path> written;
  const auto rs = all(runs);
  for (const std::string& f : figures) {
    if (f == "xi") plot_xi(runs, o, written);
    if (f == "s") plot_s(runs, o, written);
    if (f == "z") plot_z(runs, o, written);
    if (f == "passivity") plot_passivity(runs, o, written);
    if (f == "torques") plot_torques(runs, o, written);
    if (f == "image_plane") {
      plot_image_plane(runs, o, written);
      if (std::any_of(runs.begin(), runs.end(), [](const RunData& r) { return has_camera(r); })) {
        plot_image_plane_camera(rs, o, written);
      }
    }
    if (f == "arm" && spatial) {
      for (const RunData& r : runs) {
        const std::string stem = runs.size() == 1 ? "arm" : "arm__" + safe_file_name(r.folder);
        for (const auto& file : o.spatial_arm(r, o.out_dir, stem)) written.push_back(file);
      }
    } else if (f == "arm") {
      plot_arm(rs, o, written);
    }
    if (f == "gamma_map") plot_gamma_map(rs, o, written);
    if (f == "sampling_map") plot_sampling_map(rs, sweeps, o, written);
    if (f == "stability_map") plot_stability_map(margins, sweeps, o, written);
    if (f == "tradeoff") plot_tradeoff(tunes, o, written);
    if (f == "observer") plot_observer(rs, o, written);
  }
  return written;
}

}  // namespace

// The JSON files are read where each value is needed: one of the wrong type is bad input.
std::vector<std::filesystem::path> plot_runs(const std::vector<RunData>& runs, const PlotOptions& o,
                                             const std::vector<SweepData>& sweeps,
                                             const std::vector<MarginsData>& margins,
                                             const std::vector<TuneData>& tunes) {
  try {
    return plot_runs_unchecked(runs, o, sweeps, margins, tunes);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("a summary.json, certificate.json, margins.json, sweep.json or tune.json "
                                            "given is not as visforce wrote it: ") + e.what());
  }
}

std::vector<std::filesystem::path> plot_folders(const std::vector<std::filesystem::path>& folders,
                                                const PlotOptions& options) {
  std::vector<RunData> runs;
  std::vector<SweepData> sweeps;
  std::vector<MarginsData> margins;
  std::vector<TuneData> tunes;
  for (const auto& d : folders) {
    if (is_tune_folder(d)) {
      tunes.push_back(load_tune(d));
    } else if (is_margins_folder(d)) {
      margins.push_back(load_margins(d));
    } else if (is_sweep_folder(d)) {
      sweeps.push_back(load_sweep(d));
    } else {
      runs.push_back(load_run(d));
    }
  }
  return plot_runs(runs, options, sweeps, margins, tunes);
}

}  // namespace visforce
