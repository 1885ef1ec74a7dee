// observer: the estimated loop's estimate against the truth: ṗ̂_wo,y with the target's ẏ_wo, and
// the position error ‖p_wo − p̂_wo‖, for each run that has the observer's columns.
#include <cmath>
#include <stdexcept>

#include "report/plot_detail.hpp"
#include "visforce/core/target.hpp"
#include "visforce/io/scenario_file.hpp"

namespace visforce::plot_detail {
namespace {

// The target's motion as the run's resolved scenario gives it, for its exact velocity.
TargetMotion target_of(const RunData& r) { return target_motion_of(r.resolved().at("target")); }

}  // namespace

bool has_estimate(const RunData& r) {
  for (const char* c : {"xo_hat", "yo_hat", "vxo_hat", "vyo_hat"}) {
    if (std::find(r.trajectory.header.begin(), r.trajectory.header.end(), c) == r.trajectory.header.end()) return false;
  }
  return true;
}

void plot_observer(const std::vector<const RunData*>& runs, const PlotOptions& o, std::vector<std::filesystem::path>& w) {
  std::string velocity, error;
  int colour = 1;
  for (const RunData* r : runs) {
    if (!has_estimate(*r)) continue;
    const CsvTable& c = r->trajectory;
    const std::size_t ct = c.column("t"), cx = c.column("xo"), cy = c.column("yo"), cxh = c.column("xo_hat"),
                      cyh = c.column("yo_hat"), cvh = c.column("vyo_hat");
    const TargetMotion target = target_of(*r);
    std::string data = "# t vyo vyo_hat position_error_mm   (vyo from the resolved scenario's target motion)\n";
    for (std::size_t k = 0; k < c.rows(); ++k) {
      const auto t = c.number(k, ct), x = c.number(k, cx), y = c.number(k, cy), xh = c.number(k, cxh),
                 yh = c.number(k, cyh), vh = c.number(k, cvh);
      if (!t || !x || !y || !xh || !yh || !vh) continue;
      const double e = 1000 * std::hypot(*x - *xh, *y - *yh);
      data += format_exact(*t) + " " + format_exact(target.velocity_at(*t)[1]) + " " + format_exact(*vh) + " " +
              format_exact(e) + "\n";
    }
    const std::string file = write_data(o.out_dir, "observer__" + safe_file_name(r->folder) + ".dat", data, w);
    const std::string ls = "ls " + std::to_string(colour);
    const std::string name = enhanced_literal(r->folder);
    velocity += (velocity.empty() ? "plot " : ", \\\n     ") + std::string("\"") + file + "\" using 1:2 with lines " + ls +
                " dt (4,4) lw 1.5 title " + gnuplot_label(name + ": ẏ_{wo}, the target") + ", \\\n     \"" + file +
                "\" using 1:3 with lines " + ls + " title " + gnuplot_label(name + ": the estimate");
    // Exactly zero errors (a static target after the prior is forgotten) cannot be drawn on a log scale.
    error += (error.empty() ? "plot " : ", \\\n     ") + std::string("\"") + file +
             "\" using 1:($4 > 0 ? $4 : 1/0) with lines " + ls + " title " + gnuplot_label(name);
    colour = colour % 4 + 1;
  }
  if (velocity.empty()) throw std::invalid_argument("--figures observer: no run of the estimated loop (with xo_hat, ..., vyo_hat) given");
  FigureStyle style;
  style.height = 800;
  std::string g = gnuplot_preamble("observer", style, "The target observer's estimate against the truth");
  g += "set multiplot layout 2,1\nset xlabel \"t [s]\"\nset key outside right top font \",10\"\n";
  g += "set title \"The target's velocity along Y_w and its estimate\"\nset ylabel \"ẏ_{wo} [m/s]\"\n" + velocity + "\n";
  g += "set title \"Position error of the estimate, ‖p_{wo} − p̂_{wo}‖ (predicted to each sample)\"\n"
       "set ylabel \"[mm] (log scale)\"\nset logscale y\n" + error + "\nunset multiplot\n";
  render(o.out_dir, "observer", g, o.formats, w);
}

}  // namespace visforce::plot_detail
