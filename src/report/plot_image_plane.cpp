// The figure image_plane: the target's path in the virtual image plane c, of the planar runs (c = R(θ) f,
// eq. (7), with the image's border) or of the three-dimensional ones (the rotation homography's c).
#include <algorithm>

#include "core/format.hpp"
#include "report/gnuplot.hpp"
#include "report/plot_detail.hpp"

namespace visforce::plot_detail {

void plot_image_plane(const std::vector<RunData>& runs, const PlotOptions& o,
                      std::vector<std::filesystem::path>& w) {
  const std::string name = "image_plane";
  FigureStyle style;
  style.height = 800;
  const bool spatial = !runs.empty() && runs.front().spatial;
  std::string g = gnuplot_preamble(name, style, spatial ? "The target's path in the virtual image plane c, the rotation homography's "
                                                          "(docs/three-d.md)"
                                                        : "The target's path in the virtual image plane c = R(θ) f, eq. (7)");
  g += "set xlabel \"c_x [px]\"\nset ylabel \"c_y [px]\"\nset key outside bottom center horizontal maxrows 3\n";
  g += "set title \"Target in the virtual image plane (o: t = 0, □: end)\"\n";
  std::vector<const RunData*> rs;
  for (const RunData& r : runs) rs.push_back(&r);
  std::string plot = "plot ";
  bool border = false;
  std::string border_data;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunData& r = runs[i];
    const std::string file =
        write_data(o.out_dir, name + "__" + safe_file_name(r.folder) + ".dat", trajectory_columns(r, {"t", "cx", "cy"}), w);
    const std::string ls = std::to_string(line_style(r));
    if (i) plot += ", \\\n     ";
    plot += "\"" + file + "\" using 2:3 with lines ls " + ls + " title " + gnuplot_text(run_label(r, rs)) + ", \\\n     \"" +
            file + "\" every ::0::0 using 2:3 with points ls " + ls + " pt 7 ps 1.5 notitle, \\\n     \"" + file +
            "\" every ::" + std::to_string(std::max<std::size_t>(r.trajectory.rows(), 1) - 1) +
            " using 2:3 with points ls " + ls + " pt 5 ps 1.5 notitle";
    const auto cam = r.resolved().value("camera", nlohmann::json::object());
    if (!border && cam.contains("image_size") && cam["image_size"].is_array()) {
      // The image's border in c = R(θ) f, at the final θ.
      const double wpx = cam["image_size"][0].get<double>(), hpx = cam["image_size"][1].get<double>();
      const std::size_t ct = r.trajectory.column("theta");
      const auto th = r.trajectory.number(r.trajectory.rows() - 1, ct);
      for (const auto& k : turned_rectangle(0, 0, th.value_or(0.0), wpx / 2, hpx / 2)) {
        border_data += format_exact(k[0]) + " " + format_exact(k[1]) + "\n";
      }
      border = true;
    }
    if (has_camera(r)) {
      // A rendered camera's detections, in c as the controller used them.
      const std::string det =
          write_data(o.out_dir, name + "__" + safe_file_name(r.folder) + "__detected.dat", detected_virtual_image(r), w);
      plot += ", \\\n     \"" + det + "\" using 1:2 with points ls " + ls + " pt 6 ps 0.8 title " +
              gnuplot_text(run_label(r, rs) + ": detected in the rendered frames");
    }
    if (i == 0 && spatial) {
      const auto& cd = r.resolved().at("task").at("desired_image");
      const std::string file = write_data(o.out_dir, name + "__desired.dat",
                                          "# c_dx c_dy\n" + format_exact(cd[0].get<double>()) + " " +
                                              format_exact(cd[1].get<double>()) + "\n",
                                          w);
      plot += ", \\\n     \"" + file + "\" using 1:2 with points ls 9 pt 3 ps 3 title \"c = c_d (desired)\"";
    } else if (i == 0) {
      const double cdy = r.resolved().at("controller").value("desired_image", 0.0);
      plot += ", \\\n     " + format_exact(cdy) + " with lines ls 9 title \"c_y = c_{dy} (desired)\"";
    }
  }
  if (border) {
    const std::string file = write_data(o.out_dir, name + "__border.dat", "# c_x c_y\n" + border_data, w);
    plot += ", \\\n     \"" + file + "\" using 1:2 with lines lc rgb \"black\" lw 2 title \"image border at the final θ\"";
  }
  g += plot + "\n";
  render(o.out_dir, name, g, o.formats, w);
}

}  // namespace visforce::plot_detail
