// gamma_map: γ_min(q) of Theorem 2 over the certified region, per gain set and loop, with the run.
#include <algorithm>

#include <cmath>
#include <map>

#include "core/format.hpp"
#include "report/plot_detail.hpp"

namespace visforce::plot_detail {
namespace {

struct MapPanel {
  const RunData* map_run = nullptr;   ///< the folder certify wrote the map into
  const RunData* path_run = nullptr;  ///< the run of this loop, whose path is drawn
  std::string loop;
  std::string map_file, nogamma_file, singular_file, path_file;
  std::size_t certifiable = 0, no_gamma = 0, singular = 0;
  double lo = INFINITY, hi = -INFINITY;  ///< the range of γ_min over the certifiable points
};

std::string opt_number(const nlohmann::json& j, const char* key, int digits) {
  if (!j.contains(key) || !j[key].is_number()) return "none";
  return format_short(j[key].get<double>(), digits);
}

}  // namespace

void plot_gamma_map(const std::vector<const RunData*>& runs, const PlotOptions& o,
                    std::vector<std::filesystem::path>& w) {
  // Rows: the scenarios with a map (by name); columns: the loops.
  std::map<std::string, std::vector<const RunData*>> by_scenario;
  for (const RunData* r : runs) {
    if (r->plant == RunPlant::analytic) by_scenario[r->scenario].push_back(r);
  }
  std::vector<MapPanel> panels;
  std::size_t rows = 0;
  for (auto& [scenario, rs] : by_scenario) {
    const RunData* map_run = nullptr;
    for (const RunData* r : rs) {
      if (r->gamma_map("known") || r->gamma_map("unknown")) map_run = map_run ? map_run : r;
    }
    if (!map_run) continue;
    ++rows;
    for (const std::string loop : {"known", "unknown"}) {
      MapPanel p;
      p.map_run = map_run;
      p.loop = loop;
      p.path_run = map_run;
      for (const RunData* r : rs) {
        if (r->target_velocity == loop) p.path_run = r;
      }
      const auto file = map_run->gamma_map(loop);
      std::string cert = "# q1 q2 gamma_min: the certifiable points of " + (file ? file->string() : "") + "\n";
      std::string nog = "# q1 q2: points where no gamma works\n", sing = "# q1 q2: points with |det J_p| < min_det\n";
      if (file) {
        const CsvTable t = read_csv(*file);
        const std::size_t c1 = t.column("q1"), c2 = t.column("q2"), cg = t.column("gamma_min"), cs = t.column("status");
        for (std::size_t k = 0; k < t.rows(); ++k) {
          const std::string& st = t.text[k][cs];
          const std::string q = t.text[k][c1] + " " + t.text[k][c2];
          if (st == "certifiable" && t.number(k, cg)) {
            cert += q + " " + t.text[k][cg] + "\n";
            p.lo = std::min(p.lo, *t.number(k, cg));
            p.hi = std::max(p.hi, *t.number(k, cg));
            ++p.certifiable;
          } else if (st == "singular") {
            sing += q + "\n";
            ++p.singular;
          } else {
            nog += q + "\n";
            ++p.no_gamma;
          }
        }
      }
      const std::string base = "gamma_map__" + safe_file_name(map_run->folder) + "__" + loop;
      p.map_file = write_data(o.out_dir, base + ".dat", cert, w);
      p.nogamma_file = write_data(o.out_dir, base + "__no_gamma.dat", nog, w);
      p.singular_file = write_data(o.out_dir, base + "__singular.dat", sing, w);
      p.path_file = write_data(o.out_dir, base + "__path.dat", trajectory_columns(*p.path_run, {"q1", "q2"}), w);
      panels.push_back(p);
    }
  }

  FigureStyle style{1400, 600 * static_cast<int>(std::max<std::size_t>(rows, 1)), 13};
  std::string g = gnuplot_preamble("gamma_map", style,
                                   "γ_min(q): the smallest γ with P(q) ⪰ 0 (Theorem 2, eq. (28)), over the region");
  g += "set multiplot layout " + std::to_string(std::max<std::size_t>(rows, 1)) + ",2\n";
  g += "set xlabel \"q_1 [rad]\"\nset ylabel \"q_2 [rad]\"\nset cblabel \"γ_{min}(q)\"\n";
  g += "set rmargin 16\n";
  g += "set palette defined (0 \"#fcfdbf\", 0.3 \"#fc8961\", 0.6 \"#b73779\", 1 \"#1d1147\")\n";
  g += "set key outside bottom center horizontal maxrows 2 font \",11\"\nunset grid\nset tics out\n";
  for (const MapPanel& p : panels) {
    const auto& reg = p.map_run->resolved().at("analysis").at("region");
    const double dq1 = (reg.at("q1")[1].get<double>() - reg.at("q1")[0].get<double>()) /
                       std::max(1, reg.at("n")[0].get<int>() - 1);
    const double dq2 = (reg.at("q2")[1].get<double>() - reg.at("q2")[0].get<double>()) /
                       std::max(1, reg.at("n")[1].get<int>() - 1);
    g += "set xrange [" + format_exact(reg.at("q1")[0].get<double>() - dq1 / 2) + ":" +
         format_exact(reg.at("q1")[1].get<double>() + dq1 / 2) + "]\n";
    g += "set yrange [" + format_exact(reg.at("q2")[0].get<double>() - dq2 / 2) + ":" +
         format_exact(reg.at("q2")[1].get<double>() + dq2 / 2) + "]\n";
    std::string title = enhanced_literal(p.map_run->scenario) + ", target velocity " + p.loop;
    nlohmann::json loop_cert;
    if (p.map_run->certificate && p.map_run->certificate->contains("loops")) {
      loop_cert = (*p.map_run->certificate)["loops"].value(p.loop, nlohmann::json::object());
      title += "\nmax γ_{min} over the region = " + opt_number(loop_cert, "gamma_min_region", 4);
    }
    const std::string stated = gains_text(*p.map_run);
    if (!stated.empty()) title += " (" + stated + ")";
    g += "set title " + gnuplot_label(title) + "\n";
    // Each panel has its own colour range: the loops differ by orders of magnitude.
    // A log colour axis only when γ_min spans more than a decade (a log axis within one has no labels).
    if (p.certifiable) {
      g += "set cbrange [" + format_exact(p.lo) + ":" + format_exact(std::max(p.hi, p.lo * 1.001)) + "]\n";
      g += p.hi > 10 * p.lo ? "set logscale cb\n" : "unset logscale cb\n";
    }
    // The half widths of a cell [rad], 2 % wider so that neighbouring cells overlap and no seam shows.
    std::string half = "(";
    half += format_exact(0.51 * dq1);
    half += "):(";
    half += format_exact(0.51 * dq2);
    half += ")";
    std::string plot = "plot ";
    // A full grid is drawn as an image (no seams, small SVG); a grid with holes cell by cell.
    const bool full = p.no_gamma == 0 && p.singular == 0;
    if (p.certifiable && full) plot += "\"" + p.map_file + "\" using 1:2:3 with image notitle, \\\n     ";
    if (p.certifiable && !full) plot += "\"" + p.map_file + "\" using 1:2:" + half + ":3 with boxxyerror fs solid 1.0 noborder lc palette notitle, \\\n     ";
    if (p.no_gamma) plot += "\"" + p.nogamma_file + "\" using 1:2:" + half + " with boxxyerror fs solid 1.0 noborder lc rgb \"#bbbbbb\" notitle, \\\n     ";
    if (p.singular) plot += "\"" + p.singular_file + "\" using 1:2:" + half + " with boxxyerror fs solid 1.0 noborder lc rgb \"#555555\" notitle, \\\n     ";
    plot += "keyentry with boxes fc rgb \"#bbbbbb\" fs solid 1.0 title " +
            gnuplot_text("no γ: Q − ½εᵀε not ≻ 0 (" + std::to_string(p.no_gamma) + " points, left empty)") +
            ", \\\n     keyentry with boxes fc rgb \"#555555\" fs solid 1.0 title " +
            gnuplot_label("|det J_p| < min\\_det, left out (" + std::to_string(p.singular) + " points)") + ", \\\n     ";
    plot += "\"" + p.path_file + "\" using 1:2 with lines lc rgb \"#00c8ff\" lw 3 title " +
            gnuplot_text("path of " + p.path_run->folder);
    if (loop_cert.contains("worst_q_region") && loop_cert["worst_q_region"].is_array()) {
      plot += ", \\\n     \"+\" using (" + format_exact(loop_cert["worst_q_region"][0].get<double>()) + "):(" +
              format_exact(loop_cert["worst_q_region"][1].get<double>()) +
              ") every ::0::0 with points pt 6 ps 2.5 lw 3 lc rgb \"#00c8ff\" title \"worst point of the region\"";
    }
    g += plot + "\n";
  }
  g += "unset multiplot\n";
  render(o.out_dir, "gamma_map", g, o.formats, w);
}

}  // namespace visforce::plot_detail
