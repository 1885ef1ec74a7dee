// image_plane for a rendered camera (camera.csv): the detected image f against the model's f (4)
// over time, with the lost frames marked, and the detected target in the virtual image plane.
#include <cmath>
#include <stdexcept>

#include "report/plot_detail.hpp"

namespace visforce::plot_detail {
namespace {

struct CameraColumns {
  std::size_t t, found, fx, fy, fx_model, fy_model, q1, q2;
  explicit CameraColumns(const CsvTable& c)
      : t(c.column("t")), found(c.column("found")), fx(c.column("fx")), fy(c.column("fy")),
        fx_model(c.column("fx_model")), fy_model(c.column("fy_model")), q1(c.column("q1")), q2(c.column("q2")) {}
};

}  // namespace

bool has_camera(const RunData& r) { return r.camera.has_value(); }

std::string detected_virtual_image(const RunData& r) {
  const CsvTable& c = *r.camera;
  const CameraColumns k(c);
  std::string out = "# cx cy   (c = R(theta) f of each found frame, theta = q1 + q2: eq. (7))\n";
  for (std::size_t i = 0; i < c.rows(); ++i) {
    const auto fx = c.number(i, k.fx), fy = c.number(i, k.fy), q1 = c.number(i, k.q1), q2 = c.number(i, k.q2);
    if (c.number(i, k.found).value_or(0) != 1 || !fx || !fy || !q1 || !q2) continue;
    const double th = *q1 + *q2, cs = std::cos(th), sn = std::sin(th);
    out += format_exact(cs * *fx - sn * *fy) + " " + format_exact(sn * *fx + cs * *fy) + "\n";
  }
  return out;
}

void plot_image_plane_camera(const std::vector<const RunData*>& runs, const PlotOptions& o,
                             std::vector<std::filesystem::path>& w) {
  const std::string name = "image_plane_camera";
  std::string px, py, err;
  int colour = 1;
  std::vector<const RunData*> rendered;
  for (const RunData* r : runs) {
    if (has_camera(*r)) rendered.push_back(r);
  }
  if (rendered.empty()) throw std::invalid_argument("image_plane_camera: no run with camera.csv given");
  for (const RunData* r : rendered) {
    const CsvTable& c = *r->camera;
    const CameraColumns k(c);
    std::string found = "# t fx fy fx_model fy_model error_px   (found frames, from camera.csv)\n";
    std::string lost = "# t fx_model fy_model   (lost frames: no target, or its blob on the border)\n";
    std::size_t n_lost = 0;
    for (std::size_t i = 0; i < c.rows(); ++i) {
      const auto t = c.number(i, k.t), fxm = c.number(i, k.fx_model), fym = c.number(i, k.fy_model);
      if (!t || !fxm || !fym) continue;
      const auto fx = c.number(i, k.fx), fy = c.number(i, k.fy);
      if (c.number(i, k.found).value_or(0) == 1 && fx && fy) {
        found += c.text[i][k.t] + " " + c.text[i][k.fx] + " " + c.text[i][k.fy] + " " + c.text[i][k.fx_model] + " " +
                 c.text[i][k.fy_model] + " " + format_exact(std::hypot(*fx - *fxm, *fy - *fym)) + "\n";
      } else {
        lost += c.text[i][k.t] + " " + c.text[i][k.fx_model] + " " + c.text[i][k.fy_model] + "\n";
        ++n_lost;
      }
    }
    const std::string stem = name + "__" + safe_file_name(r->folder);
    const std::string ff = write_data(o.out_dir, stem + ".dat", found, w);
    const std::string lf = write_data(o.out_dir, stem + "__lost.dat", lost, w);
    const std::string ls = "ls " + std::to_string(colour);
    const std::string who = rendered.size() > 1 ? enhanced_literal(r->folder) + ": " : "";
    const auto add = [&](std::string& plot, int col_model, int col_detected, const char* what) {
      plot += (plot.empty() ? "plot " : ", \\\n     ") + std::string("\"") + ff + "\" using 1:" +
              std::to_string(col_model) + " with lines " + ls + " dt (4,4) title " +
              gnuplot_label(who + "model " + what) + ", \\\n     \"" + ff + "\" using 1:" + std::to_string(col_detected) +
              " with points " + ls + " pt 7 ps 0.6 title " + gnuplot_label(who + "detected " + what);
      if (n_lost) {
        plot += ", \\\n     \"" + lf + "\" using 1:" + std::to_string(col_model - 2) +
                " with points lc rgb \"#D55E00\" pt 2 ps 1.5 title " + gnuplot_label(who + "lost frames (at the model's f)");
      }
    };
    add(px, 4, 2, "f_x");
    add(py, 5, 3, "f_y");
    err += (err.empty() ? "plot " : ", \\\n     ") + std::string("\"") + ff + "\" using 1:6 with linespoints " + ls +
           " pt 7 ps 0.5 title " + gnuplot_label(who + "‖f − f_{model}‖");
    colour = colour % 4 + 1;
  }
  FigureStyle style;
  style.height = 1000;
  std::string g = gnuplot_preamble(name, style, "The rendered camera: the detected image f against the model's f (4)");
  g += "set multiplot layout 3,1\nset xlabel \"t [s]\"\nset key outside right top font \",10\"\n";
  g += "set title \"f_x: detected (dots) and model (dashed)\"\nset ylabel \"f_x [px]\"\n" + px + "\n";
  g += "set title \"f_y: detected (dots) and model (dashed)\"\nset ylabel \"f_y [px]\"\n" + py + "\n";
  g += "set title \"Detection error over the found frames\"\nset ylabel \"[px]\"\nset yrange [0:*]\n" + err +
       "\nunset multiplot\n";
  render(o.out_dir, name, g, o.formats, w);
}

}  // namespace visforce::plot_detail
