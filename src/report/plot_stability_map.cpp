// stability_map: a margins folder's spectral radius ρ of the sampled loop's monodromy over (camera
// rate, latency), with the ρ = 1 contour, the operating point, the delay margin on the map's grid
// and, from a camera sweep of the same scenario, the simulated cells that converged or diverged.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "core/format.hpp"
#include "report/plot_detail.hpp"

namespace visforce {

bool is_margins_folder(const std::filesystem::path& dir) { return std::filesystem::exists(dir / "margins.json"); }

MarginsData load_margins(const std::filesystem::path& dir) {
  for (const char* f : {"margins.json", "margins_map.csv"}) {
    if (!std::filesystem::exists(dir / f)) {
      throw std::invalid_argument(dir.string() + ": no " + f + " (is it a folder written by visforce margins?)");
    }
  }
  MarginsData m;
  m.dir = dir;
  m.folder = std::filesystem::absolute(dir).lexically_normal().filename().string();
  if (m.folder.empty()) m.folder = std::filesystem::absolute(dir).lexically_normal().parent_path().filename().string();
  m.margins = read_json(dir / "margins.json");
  m.map = read_csv(dir / "margins_map.csv");
  return m;
}

namespace plot_detail {
namespace {

/// margins_map.csv as a grid: rates × latencies, sorted, ρ per cell (nullopt: not computed).
struct RhoGrid {
  std::vector<double> rates, latencies;   ///< [Hz], [s]
  std::vector<std::optional<double>> rho;  ///< [i · latencies.size() + j]
  const std::optional<double>& at(std::size_t i, std::size_t j) const { return rho[i * latencies.size() + j]; }
};

RhoGrid rho_grid(const MarginsData& m) {
  const CsvTable& t = m.map;
  const std::string file = (m.dir / "margins_map.csv").string();
  for (const char* key : {"camera_rate", "latency", "rho"}) {
    if (std::find(t.header.begin(), t.header.end(), key) == t.header.end()) {
      throw std::invalid_argument("stability_map: " + file + " has no column " + key);
    }
  }
  const std::size_t cr = t.column("camera_rate"), cl = t.column("latency"), cp = t.column("rho");
  std::set<double> rs, ls;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const auto r = t.number(k, cr), l = t.number(k, cl);
    if (!r || !l || *r <= 0) {
      throw std::invalid_argument("stability_map: " + file + " row " + std::to_string(k + 1) +
                                  ": camera_rate must be a number > 0 and latency a number");
    }
    rs.insert(*r);
    ls.insert(*l);
  }
  RhoGrid g{{rs.begin(), rs.end()}, {ls.begin(), ls.end()}, {}};
  g.rho.resize(g.rates.size() * g.latencies.size());
  std::vector<bool> seen(g.rho.size(), false);
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const std::size_t i = std::lower_bound(g.rates.begin(), g.rates.end(), *t.number(k, cr)) - g.rates.begin();
    const std::size_t j = std::lower_bound(g.latencies.begin(), g.latencies.end(), *t.number(k, cl)) - g.latencies.begin();
    const std::size_t at = i * g.latencies.size() + j;
    if (seen[at]) {
      throw std::invalid_argument("stability_map: " + file + " row " + std::to_string(k + 1) + ": a second row for (" +
                                  t.text[k][cr] + " Hz, " + t.text[k][cl] + " s)");
    }
    seen[at] = true;
    // A spectral radius is ≥ 0; a negative one is as unreadable as an empty cell.
    if (const auto p = t.number(k, cp); p && *p >= 0) g.rho[at] = *p;
  }
  return g;
}

/// log10 ρ, finite: a ρ of exactly 0 (a nilpotent monodromy) is as stable as the colour scale goes.
double log_rho(double rho) { return std::log10(std::max(rho, 1e-300)); }

/// The ρ = 1 contour by marching squares over the cell centres: log10 ρ interpolated linearly in
/// (log rate, latency), as segments "rate latency" pairs separated by blank lines. A square with a
/// cell not computed is left out; a saddle (the four corners alternating) is resolved by the mean.
std::string contour(const RhoGrid& g) {
  std::string out = "# rate latency: segments of the rho = 1 contour (log10 rho interpolated between cell centres)\n";
  for (std::size_t i = 0; i + 1 < g.rates.size(); ++i) {
    for (std::size_t j = 0; j + 1 < g.latencies.size(); ++j) {
      // Corners a, b, c, d counterclockwise from (i, j); edges ab, bc, cd, da.
      const std::size_t ci[4] = {i, i + 1, i + 1, i}, cj[4] = {j, j, j + 1, j + 1};
      double v[4], x[4], y[4];
      bool ok = true;
      for (int k = 0; k < 4; ++k) {
        const auto& p = g.at(ci[k], cj[k]);
        if (!p) {
          ok = false;
          break;
        }
        v[k] = log_rho(*p);
        x[k] = std::log(g.rates[ci[k]]);
        y[k] = g.latencies[cj[k]];
      }
      if (!ok) continue;
      // ρ = 1 is not stable: it counts on the unstable side.
      std::optional<std::array<double, 2>> cross[4];
      int n = 0;
      for (int e = 0; e < 4; ++e) {
        const int a = e, b = (e + 1) % 4;
        if ((v[a] >= 0) == (v[b] >= 0)) continue;
        const double s = v[a] / (v[a] - v[b]);
        cross[e] = std::array<double, 2>{x[a] + s * (x[b] - x[a]), y[a] + s * (y[b] - y[a])};
        ++n;
      }
      std::vector<std::pair<int, int>> segments;
      if (n == 2) {
        int e0 = -1, e1 = -1;
        for (int e = 0; e < 4; ++e) {
          if (cross[e]) (e0 < 0 ? e0 : e1) = e;
        }
        segments.push_back({e0, e1});
      } else if (n == 4) {
        const bool centre_like_a = ((v[0] + v[1] + v[2] + v[3]) / 4 >= 0) == (v[0] >= 0);
        // a and c joined through the centre: cut off b (edges ab, bc) and d (cd, da); else a and c.
        if (centre_like_a) {
          segments = {{0, 1}, {2, 3}};
        } else {
          segments = {{3, 0}, {1, 2}};
        }
      }
      for (const auto& [e0, e1] : segments) {
        for (const int e : {e0, e1}) out += format_exact(std::exp((*cross[e])[0])) + " " + format_exact((*cross[e])[1]) + "\n";
        out += "\n";
      }
    }
  }
  return out;
}

/// The delay margin on the map's grid: for each rate, the largest grid latency up to which (from the
/// lowest) every cell is computed and stable. "rate latency" rows, a blank line where a rate has
/// none (its lowest cell is not stable); `beyond` gets the rates whose every cell is stable (the
/// margin lies above the map).
std::string grid_margin(const RhoGrid& g, std::string& beyond, std::size_t& beyond_count) {
  std::string out =
      "# rate latency: per rate, the largest latency of the grid up to which every cell has rho < 1\n";
  beyond = "# rate latency: rates at which every cell of the map is stable (the margin is above the map)\n";
  beyond_count = 0;
  for (std::size_t i = 0; i < g.rates.size(); ++i) {
    std::optional<std::size_t> last;
    for (std::size_t j = 0; j < g.latencies.size(); ++j) {
      const auto& p = g.at(i, j);
      if (!p || *p >= 1) break;
      last = j;
    }
    if (!last) {
      out += "\n";
      continue;
    }
    const std::string row = format_exact(g.rates[i]) + " " + format_exact(g.latencies[*last]) + "\n";
    out += row;
    if (*last + 1 == g.latencies.size()) {
      beyond += row;
      ++beyond_count;
    }
  }
  return out;
}

bool same_mode(const CsvTable& t, std::size_t row, const std::string& mode) {
  const auto it = std::find(t.header.begin(), t.header.end(), kMode);
  return it == t.header.end() || t.text[row][it - t.header.begin()] == mode;
}

/// The base scenario's name of a sweep as its file's stem ("camera_30hz" of ../scenarios/camera_30hz.yaml).
std::string sweep_scenario(const SweepData& s) { return std::filesystem::path(s.base).stem().string(); }

std::optional<double> number_at(const nlohmann::json& j, const char* a, const char* b = nullptr) {
  if (!j.contains(a)) return std::nullopt;
  const nlohmann::json& x = b ? j[a].value(b, nlohmann::json()) : j[a];
  if (!x.is_number()) return std::nullopt;
  return x.get<double>();
}

struct StabilityPanel {
  const MarginsData* m = nullptr;
  std::string mode, scenario;
  std::string cells, missing, contour, margin, beyond, operating, exact, converged, diverged, other;  ///< data files
  std::size_t n_cells = 0, n_missing = 0, n_beyond = 0, n_converged = 0, n_diverged = 0, n_other = 0;
  std::vector<const SweepData*> sweeps;  ///< the sweeps of this scenario
  RhoGrid grid;
  std::vector<double> re, le;  ///< cell edges
};

}  // namespace

void plot_stability_map(const std::vector<MarginsData>& margins, const std::vector<SweepData>& sweeps,
                        const PlotOptions& o, std::vector<std::filesystem::path>& w) {
  for (const SweepData& sw : sweeps) {
    for (const char* key : {kRate, kLatency, "status"}) {
      if (std::find(sw.table.header.begin(), sw.table.header.end(), key) == sw.table.header.end()) {
        throw std::invalid_argument("stability_map: " + sw.dir.string() + "/sweep.csv has no column " + key +
                                    " (a sweep over " + kRate + " and " + kLatency + " is needed)");
      }
    }
  }
  std::vector<StabilityPanel> panels;
  double extent = 0;  // the largest |log10 ρ| over every panel's cells
  for (const MarginsData& m : margins) {
    StabilityPanel p;
    p.m = &m;
    p.scenario = m.margins.value("scenario", m.folder);
    const auto& res = m.margins.value("resolved_scenario", nlohmann::json::object());
    p.mode = res.value("controller", nlohmann::json::object()).value("target_velocity", "known");
    p.grid = rho_grid(m);
    const RhoGrid& g = p.grid;
    // A lone rate spans a factor 1.1 either way, a lone latency 1 ms, as in sampling_map.
    p.re = cell_edges(g.rates, true, 1.1);
    p.le = cell_edges(g.latencies, false, 0.001);
    std::string cells = "# rate latency rate_lo rate_hi latency_lo latency_hi rho log10_rho: the cells of " + m.folder +
                        "/margins_map.csv\n";
    std::string missing = "# rate latency rate_lo rate_hi latency_lo latency_hi: cells not computed (rho empty)\n";
    for (std::size_t i = 0; i < g.rates.size(); ++i) {
      for (std::size_t j = 0; j < g.latencies.size(); ++j) {
        const std::string where = format_exact(g.rates[i]) + " " + format_exact(g.latencies[j]) + " " +
                                  format_exact(p.re[i]) + " " + format_exact(p.re[i + 1]) + " " + format_exact(p.le[j]) +
                                  " " + format_exact(p.le[j + 1]);
        if (const auto& r = g.at(i, j)) {
          cells += where + " " + format_exact(*r) + " " + format_exact(log_rho(*r)) + "\n";
          extent = std::max(extent, std::abs(log_rho(*r)));
          ++p.n_cells;
        } else {
          missing += where + "\n";
          ++p.n_missing;
        }
      }
    }
    const std::string base = "stability_map__" + safe_file_name(m.folder);
    p.cells = write_data(o.out_dir, base + ".dat", cells, w);
    p.missing = write_data(o.out_dir, base + "__not_computed.dat", missing, w);
    p.contour = write_data(o.out_dir, base + "__contour.dat", contour(g), w);
    std::string beyond;
    p.margin = write_data(o.out_dir, base + "__grid_margin.dat", grid_margin(g, beyond, p.n_beyond), w);
    p.beyond = write_data(o.out_dir, base + "__grid_margin_beyond.dat", beyond, w);
    const auto& cam = m.margins.value("camera", nlohmann::json::object());
    const auto rate = number_at(m.margins, "camera", "rate"), latency = number_at(m.margins, "camera", "latency");
    std::string op = "# rate latency: the scenario's camera (margins.json camera.rate, camera.latency)\n";
    if (rate && latency) op += format_exact(*rate) + " " + format_exact(*latency) + "\n";
    p.operating = write_data(o.out_dir, base + "__operating_point.dat", op, w);
    std::string ex = "# rate latency: the exact delay margin at the scenario's rate (margins.json camera.delay_margin)\n";
    if (rate && cam.contains("delay_margin") && cam["delay_margin"].is_number()) {
      ex += format_exact(*rate) + " " + format_exact(cam["delay_margin"].get<double>()) + "\n";
    }
    p.exact = write_data(o.out_dir, base + "__exact_margin.dat", ex, w);
    // The simulated cells of the same scenario and target velocity mode.
    std::string conv = "# rate latency: simulated cells (sweep.csv) with status ok\n";
    std::string div = "# rate latency: simulated cells with status failed (diverged)\n";
    std::string oth = "# rate latency status: simulated cells with another status\n";
    for (const SweepData& sw : sweeps) {
      if (sweep_scenario(sw) != p.scenario) continue;
      p.sweeps.push_back(&sw);
      const CsvTable& t = sw.table;
      const std::size_t cr = t.column(kRate), cl = t.column(kLatency), cs = t.column("status");
      for (std::size_t k = 0; k < t.rows(); ++k) {
        if (!same_mode(t, k, p.mode)) continue;
        if (!t.number(k, cr) || !t.number(k, cl)) {
          throw std::invalid_argument("stability_map: " + sw.dir.string() + "/sweep.csv row " + std::to_string(k + 1) +
                                      ": rate or latency is not a number");
        }
        const std::string where = t.text[k][cr] + " " + t.text[k][cl];
        const std::string& st = t.text[k][cs];
        if (st == "ok") {
          conv += where + "\n";
          ++p.n_converged;
        } else if (st == "failed") {
          div += where + "\n";
          ++p.n_diverged;
        } else {
          oth += where + " " + safe_file_name(st) + "\n";
          ++p.n_other;
        }
      }
    }
    p.converged = write_data(o.out_dir, base + "__converged.dat", conv, w);
    p.diverged = write_data(o.out_dir, base + "__diverged.dat", div, w);
    p.other = write_data(o.out_dir, base + "__other_status.dat", oth, w);
    panels.push_back(std::move(p));
  }

  // One colour range for every panel, centred on ρ = 1 (log10 ρ = 0): ±the largest |log10 ρ|, at
  // most a factor 10 either way (beyond it the colour saturates) and at least a factor 1.01, so a
  // map of ρ near 1 still has a range.
  const double c = std::clamp(extent, std::log10(1.01), 1.0);
  const std::size_t n = std::max<std::size_t>(panels.size(), 1);
  FigureStyle style{760 * static_cast<int>(n), 940, 13};
  std::string g = gnuplot_preamble("stability_map", style,
                                   "Local stability of the sampled loop: the spectral radius ρ of its monodromy over "
                                   "the camera's frame rate and latency");
  g += "set multiplot layout 1," + std::to_string(n) + "\n";
  g += "set xlabel \"camera frame rate [Hz] (log scale)\"\nset ylabel \"camera latency [ms]\"\n";
  g += "set cblabel \"ρ, spectral radius of the monodromy (log scale; < 1: locally stable)\"\n";
  g += "set logscale x\nunset grid\nset tics out\nset rmargin 18\n";
  // Blue stable, white at ρ = 1, red unstable.
  g += "set palette defined (-1 \"#2166ac\", -0.5 \"#92c5de\", 0 \"#f7f7f7\", 0.5 \"#f4a582\", 1 \"#b2182b\")\n";
  g += "set cbrange [" + format_exact(-c) + ":" + format_exact(c) + "]\n";
  std::string cbtics = "set cbtics (";
  for (int k = -2; k <= 2; ++k) {
    const double v = c * k / 2;
    cbtics += (k > -2 ? ", " : "") + std::string("\"") + format_short(std::pow(10.0, v), 3) + "\" " + format_exact(v);
  }
  g += cbtics + ")\n";
  // The legend below each panel, one entry a line (up to nine), with room for it under the x label.
  g += "set key outside bottom center vertical maxrows 9 Left reverse font \",10\" spacing 1.1\nset bmargin 13\n";
  for (const StabilityPanel& p : panels) {
    const RhoGrid& grid = p.grid;
    if (!grid.rates.empty()) {
      g += "set xrange [" + format_exact(p.re.front()) + ":" + format_exact(p.re.back()) + "]\n";
      g += "set yrange [" + format_exact(1000 * p.le.front()) + ":" + format_exact(1000 * p.le.back()) + "]\n";
    }
    const auto& cam = p.m->margins.value("camera", nlohmann::json::object());
    const auto rate = number_at(p.m->margins, "camera", "rate"), latency = number_at(p.m->margins, "camera", "latency");
    std::string title = enhanced_literal(p.m->folder) + " (" + enhanced_literal(p.scenario) + "), target velocity " + p.mode;
    if (const auto rho = number_at(p.m->margins, "rho")) title += "\nρ = " + format_short(*rho, 4) + " at the operating point";
    if (const auto cr = number_at(p.m->margins, "control_rate")) title += ", controller " + format_short(*cr, 4) + " Hz";
    g += "set title " + gnuplot_label(title) + "\n";
    std::string plot = "plot ";
    // Latency in ms; each cell 0.5 % (rate) and 0.05 ms wider than its edges, so that no seam shows.
    const std::string box = "using 1:($2*1000):($3/1.005):($4*1.005):($5*1000-0.05):($6*1000+0.05)";
    if (p.n_cells) plot += "\"" + p.cells + "\" " + box + ":8 with boxxyerror fs solid 1.0 noborder lc palette notitle, \\\n     ";
    if (p.n_missing) {
      plot += "\"" + p.missing + "\" " + box + " with boxxyerror fs solid 1.0 noborder lc rgb \"#bbbbbb\" title " +
              gnuplot_text("not computed (" + std::to_string(p.n_missing) + " cells)") + ", \\\n     ";
    }
    plot += "\"" + p.contour + "\" using 1:($2*1000) with lines lc rgb \"black\" lw 2.5 title " +
            gnuplot_label("ρ = 1 (log ρ interpolated between cell centres)") + ", \\\n     ";
    plot += "\"" + p.margin + "\" using 1:($2*1000) with linespoints lc rgb \"#00c8ff\" lw 2 pt 7 ps 0.8 title " +
            gnuplot_text("delay margin on the map's grid (per rate, every cell stable up to it)") +
            ", \\\n     ";
    if (p.n_beyond) {
      plot += "\"" + p.beyond + "\" using 1:($2*1000) with points lc rgb \"#00c8ff\" pt 9 ps 1.6 title " +
              gnuplot_text("every cell stable: the margin is above the map") + ", \\\n     ";
    }
    if (rate && cam.contains("delay_margin") && cam["delay_margin"].is_number()) {
      plot += "\"" + p.exact + "\" using 1:($2*1000) with points lc rgb \"#ff00ff\" pt 11 ps 2.2 title " +
              gnuplot_text("exact delay margin at " + format_short(*rate, 4) + " Hz: " +
                           format_short(1000 * cam["delay_margin"].get<double>(), 3) + " ms") +
              ", \\\n     ";
    } else if (rate) {
      plot += "keyentry with points lc rgb \"#ff00ff\" pt 11 ps 2.2 title " +
              gnuplot_text("no delay margin at " + format_short(*rate, 4) + " Hz: " + cam.value("reason", std::string("none given"))) +
              ", \\\n     ";
    }
    if (rate && latency) {
      plot += "\"" + p.operating + "\" using 1:($2*1000) with points lc rgb \"#ffd700\" pt 5 ps 2.2 title " +
              gnuplot_text("operating point: " + format_short(*rate, 4) + " Hz, " + format_short(1000 * *latency, 3) +
                           " ms");
    } else {
      plot += "keyentry with points lc rgb \"#ffd700\" pt 5 title \"no operating point (camera.rate, camera.latency) in margins.json\"";
    }
    if (p.sweeps.empty()) {
      plot += ", \\\n     keyentry with points lc rgb \"black\" pt 6 title " +
              gnuplot_text("no simulated sweep of " + p.scenario + " given");
    } else {
      std::string names;
      for (const SweepData* s : p.sweeps) names += (names.empty() ? "" : ", ") + s->folder;
      plot += ", \\\n     \"" + p.converged + "\" using 1:($2*1000) with points lc rgb \"black\" pt 6 ps 1.3 lw 1.5 title " +
              gnuplot_text("simulated (" + names + "), converged: " + std::to_string(p.n_converged));
      plot += ", \\\n     \"" + p.diverged + "\" using 1:($2*1000) with points lc rgb \"black\" pt 2 ps 1.3 lw 2 title " +
              gnuplot_text("simulated, diverged: " + std::to_string(p.n_diverged));
      if (p.n_other) {
        plot += ", \\\n     \"" + p.other + "\" using 1:($2*1000) with points lc rgb \"#555555\" pt 12 ps 1.3 lw 1.5 title " +
                gnuplot_text("simulated, another status (e.g. assumption_violated): " + std::to_string(p.n_other));
      }
    }
    g += plot + "\n";
  }
  g += "unset multiplot\n";
  render(o.out_dir, "stability_map", g, o.formats, w);
}

}  // namespace plot_detail
}  // namespace visforce
