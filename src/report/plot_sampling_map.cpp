// sampling_map: a sweep's empirical L2 gain over (camera rate, latency), one panel per target
// velocity mode, with the continuous loop's gain as the reference.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "core/format.hpp"
#include "report/plot_detail.hpp"

namespace visforce::plot_detail {
namespace {

/// One (rate, latency) cell of a panel: the worst of the rows that fall on it.
struct Cell {
  std::string rate_text, latency_text;  ///< as written in sweep.csv
  std::optional<double> gain;           ///< the largest empirical L2 gain of its rows
  bool diverged = false;                ///< a row failed or has no gain
};

}  // namespace

std::vector<double> cell_edges(const std::vector<double>& v, bool geometric, double single_half_width) {
  std::vector<double> e(v.size() + 1);
  if (v.size() == 1) {
    e[0] = geometric ? v[0] / single_half_width : v[0] - single_half_width;
    e[1] = geometric ? v[0] * single_half_width : v[0] + single_half_width;
    return e;
  }
  for (std::size_t i = 1; i < v.size(); ++i) e[i] = geometric ? std::sqrt(v[i - 1] * v[i]) : 0.5 * (v[i - 1] + v[i]);
  e[0] = geometric ? v[0] * v[0] / e[1] : 2 * v[0] - e[1];
  e.back() = geometric ? v.back() * v.back() / e[v.size() - 1] : 2 * v.back() - e[v.size() - 1];
  return e;
}

namespace {

std::size_t index_of(const std::vector<double>& v, double x) {
  return static_cast<std::size_t>(std::lower_bound(v.begin(), v.end(), x) - v.begin());
}

bool failed_status(const std::string& status) {
  return status == "failed" || status == "error" || status == "invalid";
}

}  // namespace

namespace {

// A number of the resolved scenario's sensing section (or of its camera), `fallback` when absent. A
// section that is not a map, or a value that is not a number, is a summary.json visforce did not
// write: refused naming it, as load_run refuses one of another shape.
double sensing_number(const RunData& run, const nlohmann::json& section, const char* where, const char* key,
                      double fallback) {
  const auto refuse = [&](const std::string& what) {
    throw std::invalid_argument((run.dir / "summary.json").string() + ": resolved_scenario." + where + what);
  };
  if (!section.is_object()) refuse(" is not a map");
  const auto it = section.find(key);
  if (it == section.end()) return fallback;
  if (!it->is_number()) refuse(std::string(".") + key + " is not a number");
  return it->get<double>();
}

}  // namespace

std::string sensing_label(const RunData& run) {
  const auto& res = run.resolved();
  if (!res.contains("sensing")) return "continuous loop";
  const nlohmann::json& sensing = res["sensing"];
  const nlohmann::json none = nlohmann::json::object();
  const nlohmann::json& cam = sensing.is_object() && sensing.contains("camera") ? sensing["camera"] : none;
  if (!sensing.is_object()) (void)sensing_number(run, sensing, "sensing", "camera", 0.0);  // refuses it
  const double latency = sensing_number(run, cam, "sensing.camera", "latency", 0.0);
  return "camera " + format_short(sensing_number(run, cam, "sensing.camera", "rate", 0.0), 4) + " Hz, " +
         (latency == 0 ? std::string("no latency") : format_short(1000 * latency, 3) + " ms late");
}

std::string control_rate_label(const RunData& run) {
  const auto& res = run.resolved();
  if (!res.contains("sensing")) return "";
  return "controller " + format_short(sensing_number(run, res["sensing"], "sensing", "control_rate", 0.0), 4) + " Hz";
}

void plot_sampling_map(const std::vector<const RunData*>& runs, const std::vector<SweepData>& sweeps,
                       const PlotOptions& o, std::vector<std::filesystem::path>& w) {
  // The reference: the continuous analytic runs given, one per target velocity mode.
  std::map<std::string, const RunData*> continuous;
  for (const RunData* r : runs) {
    if (r->plant != RunPlant::analytic || r->resolved().contains("sensing")) continue;
    const auto [it, fresh] = continuous.emplace(r->target_velocity, r);
    if (!fresh) {
      throw std::invalid_argument("sampling_map: two continuous runs with target velocity " + r->target_velocity +
                                  " (" + it->second->folder + ", " + r->folder +
                                  "): give one per mode as the reference");
    }
  }
  struct MapPanel {
    std::string sweep, mode, file, diverged_file;
    std::size_t cells = 0, diverged = 0;
    std::vector<std::string> rate_labels;
    std::vector<double> rates;
    double latency_lo = 0, latency_hi = 0;  ///< [s] the outer cell edges
  };
  std::vector<MapPanel> panels;
  double lo = INFINITY, hi = -INFINITY;
  for (const SweepData& sw : sweeps) {
    const CsvTable& t = sw.table;
    for (const char* key : {kRate, kLatency, "status", "empirical_l2_gain"}) {
      if (std::find(t.header.begin(), t.header.end(), key) == t.header.end()) {
        throw std::invalid_argument("sampling_map: " + sw.dir.string() + "/sweep.csv has no column " + key +
                                    " (a sweep over " + kRate + " and " + kLatency + " is needed)");
      }
    }
    const std::size_t cr = t.column(kRate), cl = t.column(kLatency), cs = t.column("status"),
                      cg = t.column("empirical_l2_gain");
    const bool has_mode = std::find(t.header.begin(), t.header.end(), kMode) != t.header.end();
    std::set<double> rate_set, latency_set;
    std::set<std::string> modes;
    for (std::size_t k = 0; k < t.rows(); ++k) {
      const auto r = t.number(k, cr), l = t.number(k, cl);
      if (!r || !l) throw std::invalid_argument("sampling_map: " + sw.dir.string() + "/sweep.csv row " +
                                                std::to_string(k + 1) + ": rate or latency is not a number");
      rate_set.insert(*r);
      latency_set.insert(*l);
      modes.insert(has_mode ? t.text[k][t.column(kMode)] : "as in the base scenario");
    }
    const std::vector<double> rates(rate_set.begin(), rate_set.end()), latencies(latency_set.begin(), latency_set.end());
    // A lone rate spans a factor 1.1 either way; a lone latency 1 ms either way.
    const auto re = cell_edges(rates, true, 1.1), le = cell_edges(latencies, false, 0.001);
    for (const std::string& mode : modes) {
      std::map<std::pair<std::size_t, std::size_t>, Cell> cells;
      for (std::size_t k = 0; k < t.rows(); ++k) {
        if (has_mode && t.text[k][t.column(kMode)] != mode) continue;
        Cell& c = cells[{index_of(rates, *t.number(k, cr)), index_of(latencies, *t.number(k, cl))}];
        c.rate_text = t.text[k][cr];
        c.latency_text = t.text[k][cl];
        const auto g = t.number(k, cg);
        if (failed_status(t.text[k][cs]) || !g) {
          c.diverged = true;
        } else {
          c.gain = std::max(c.gain.value_or(*g), *g);
        }
      }
      MapPanel p;
      p.sweep = sw.folder;
      p.mode = mode;
      std::string data = "# rate latency rate_lo rate_hi latency_lo latency_hi empirical_l2_gain: the cells of " +
                         sw.folder + "/sweep.csv that finished (target velocity " + mode + ")\n";
      std::string div = "# rate latency rate_lo rate_hi latency_lo latency_hi: the cells that diverged (status "
                        "failed, error or invalid, or no gain)\n";
      for (const auto& [ij, c] : cells) {
        const auto [i, j] = ij;
        const std::string where = c.rate_text + " " + c.latency_text + " " + format_exact(re[i]) + " " +
                                  format_exact(re[i + 1]) + " " + format_exact(le[j]) + " " + format_exact(le[j + 1]);
        if (c.diverged) {
          div += where + "\n";
          ++p.diverged;
        } else {
          data += where + " " + format_exact(*c.gain) + "\n";
          lo = std::min(lo, *c.gain);
          hi = std::max(hi, *c.gain);
          ++p.cells;
        }
      }
      const std::string base = "sampling_map__" + safe_file_name(sw.folder) + "__" + safe_file_name(mode);
      p.file = write_data(o.out_dir, base + ".dat", data, w);
      p.diverged_file = write_data(o.out_dir, base + "__diverged.dat", div, w);
      p.rates = rates;
      p.latency_lo = le.front();
      p.latency_hi = le.back();
      for (const double r : rates) p.rate_labels.push_back(format_short(r, 4));
      panels.push_back(std::move(p));
    }
  }
  for (const auto& [mode, r] : continuous) {
    if (const auto g = r->summary.find("empirical_l2_gain"); g != r->summary.end() && g->is_number()) {
      lo = std::min(lo, g->get<double>());
      hi = std::max(hi, g->get<double>());
    }
  }

  FigureStyle style{700 * static_cast<int>(std::max<std::size_t>(panels.size(), 1)), 680, 13};
  std::string g = gnuplot_preamble("sampling_map", style,
                                   "The empirical L2 gain through a sampled camera, over its frame rate and latency");
  g += "set multiplot layout 1," + std::to_string(std::max<std::size_t>(panels.size(), 1)) + "\n";
  g += "set xlabel \"camera frame rate [Hz] (log scale)\"\nset ylabel \"camera latency [ms]\"\n";
  g += "set cblabel \"empirical L2 gain √(∫‖z‖²/∫‖w‖²) (log scale)\"\n";
  g += "set logscale x\nset logscale cb\nunset grid\nset tics out\nset rmargin 18\n";
  g += "set palette defined (0 \"#fcfdbf\", 0.3 \"#fc8961\", 0.6 \"#b73779\", 1 \"#1d1147\")\n";
  g += "set key outside bottom center vertical maxrows 3 font \",10\"\n";
  // One colour range for every panel, the reference included, so that colours compare across them.
  if (lo <= hi) g += "set cbrange [" + format_exact(lo) + ":" + format_exact(std::max(hi, lo * 1.001)) + "]\n";
  for (const MapPanel& p : panels) {
    if (!p.rates.empty()) {
      const double r0 = p.rates.front(), r1 = p.rates.back();
      g += "set xrange [" + format_exact(r0 / 1.15) + ":" + format_exact(r1 * 1.15) + "]\n";
      std::string tics = "set xtics (";
      for (std::size_t i = 0; i < p.rates.size(); ++i) {
        tics += (i ? ", " : "") + std::string("\"") + p.rate_labels[i] + "\" " + format_exact(p.rates[i]);
      }
      g += tics + ") font \",10\"\n";
      g += "set yrange [" + format_exact(1000 * p.latency_lo) + ":" + format_exact(1000 * p.latency_hi) + "]\n";
    }
    g += "set title " + gnuplot_label(enhanced_literal(p.sweep) + ", target velocity " + p.mode) + "\n";
    const auto ref = continuous.find(p.mode);
    std::optional<double> ref_gain;
    if (ref != continuous.end()) {
      const auto& s = ref->second->summary;
      if (s.contains("empirical_l2_gain") && s["empirical_l2_gain"].is_number()) ref_gain = s["empirical_l2_gain"].get<double>();
    }
    g += "set cbtics auto\n";
    if (ref_gain) g += "set cbtics add (\"continuous " + format_short(*ref_gain, 3) + "\" " + format_exact(*ref_gain) + ")\n";
    std::string plot = "plot ";
    // Latency in ms; each cell 0.5 % (rate) and 0.05 ms wider than its edges, so that no seam shows.
    const std::string box = "using 1:($2*1000):($3/1.005):($4*1.005):($5*1000-0.05):($6*1000+0.05)";
    if (p.cells) plot += "\"" + p.file + "\" " + box + ":7 with boxxyerror fs solid 1.0 noborder lc palette notitle, \\\n     ";
    if (p.diverged) {
      plot += "\"" + p.diverged_file + "\" " + box +
              " with boxxyerror fs solid 1.0 noborder lc rgb \"#bbbbbb\" notitle, \\\n     \"" + p.diverged_file +
              "\" using 1:($2*1000) with points pt 2 ps 1.2 lw 2 lc rgb \"black\" notitle, \\\n     ";
    }
    plot += "keyentry with points pt 2 ps 1.2 lw 2 lc rgb \"black\" title " +
            gnuplot_text("diverged or failed (" + std::to_string(p.diverged) + " of " +
                         std::to_string(p.cells + p.diverged) + " cells)") +
            ", \\\n     ";
    // latency = 1/rate: one frame late.
    plot += "1000/x with lines lc rgb \"#00c8ff\" lw 2 dt (6,4) title \"latency of one frame, 1 / rate\", \\\n     ";
    if (ref_gain) {
      plot += "keyentry with lines lc rgb \"black\" lw 3 title " +
              gnuplot_text("continuous loop, " + ref->second->folder + ": " + format_short(*ref_gain, 4) +
                           " (on the colour bar)");
    } else {
      plot += "keyentry with lines lc rgb \"black\" lw 3 dt 3 title \"no continuous run given for this mode\"";
    }
    g += plot + "\n";
  }
  g += "unset multiplot\n";
  render(o.out_dir, "sampling_map", g, o.formats, w);
}

}  // namespace visforce::plot_detail
