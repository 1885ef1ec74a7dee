// `visforce plot`.
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "visforce/config.hpp"
#include "visforce/report/plot.hpp"
#if VISFORCE_HAS_VISION
#if VISFORCE_HAS_URDF
#include "visforce/io/spatial_scenario_file.hpp"
#include "visforce/vision/arm_video.hpp"
#endif
#endif

namespace visforce::cli {
namespace {

#if VISFORCE_HAS_VISION && VISFORCE_HAS_URDF
// A three-dimensional run's arm, rendered from its resolved scenario and trajectory.csv's t, q and
// the target's (xo, yo, zo).
std::vector<std::filesystem::path> spatial_arm(const RunData& r, const std::filesystem::path& dir, const std::string& stem) {
  const SpatialScenario sc = load_spatial_scenario_text(r.resolved().dump());
  const CsvTable& c = r.trajectory;
  const int n = static_cast<int>(sc.q0.size());
  std::vector<std::size_t> q_columns;
  for (int i = 1; i <= n; ++i) q_columns.push_back(c.column("q" + std::to_string(i)));
  const std::size_t ct = c.column("t"), cx = c.column("xo"), cy = c.column("yo"), cz = c.column("zo");
  SpatialArmTrack track;
  for (std::size_t k = 0; k < c.rows(); ++k) {
    const auto t = c.number(k, ct), x = c.number(k, cx), y = c.number(k, cy), z = c.number(k, cz);
    if (!t || !x || !y || !z) continue;
    Eigen::VectorXd q(n);
    bool finite = true;
    for (int i = 0; i < n; ++i) {
      const auto v = c.number(k, q_columns[static_cast<std::size_t>(i)]);
      finite = finite && v.has_value();
      q[i] = v.value_or(0.0);
    }
    if (!finite) continue;
    track.t.push_back(*t);
    track.q.push_back(q);
    track.p_o.emplace_back(*x, *y, *z);
  }
  if (track.t.empty()) throw BadInput("--figures arm: " + r.folder + "/trajectory.csv has no finite sample");
  write_spatial_arm_figures(sc, track, dir, stem);
  return {dir / (stem + ".gif"), dir / (stem + ".mp4"), dir / (stem + "_strobe.png")};
}
#endif

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream is(s);
  while (std::getline(is, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

Command add_plot(CLI::App& app) {
  struct Options {
    std::vector<std::string> dirs;
    std::string out = "out/plot";
    std::string formats = "png,svg";
    std::string figures;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("plot", "draw figures (gnuplot) from the folders written by run, certify, sweep and margins");
  cmd->add_option("run_dirs", o->dirs, "run folders (each with trajectory.csv and summary.json), sweep folders (with sweep.csv) and "
                 "margins folders (with margins.json)")->required();
  cmd->footer("Example: visforce plot out/paper_stability --figures xi,s --format svg --out out/plot\n"
              "Exit status: 0 drawn; 2 bad input; 1 a file or gnuplot failed (docs/command-line.md)");
  cmd->add_option("--out", o->out, "folder for the figures, their scripts and data (default out/plot)")->type_name("DIR");
  cmd->add_option("--format", o->formats, "comma-separated: png, svg (default png,svg; arm is always gif + png)");
  cmd->add_option("--figures", o->figures,
                  "comma-separated: xi,s,z,passivity,torques,image_plane,arm,gamma_map,sampling_map,stability_map,tradeoff,"
                  "observer "
                  "(default: all with data)");
  return {cmd, [o] {
            PlotOptions p;
            p.out_dir = o->out;
            p.formats.clear();
            for (const std::string& f : split_list(o->formats)) {
              const FigureFormat ff = parse_figure_format(f);
              if (ff == FigureFormat::gif) throw BadInput("--format gif: only arm is animated (it always is)");
              p.formats.push_back(ff);
            }
            if (p.formats.empty()) throw BadInput("--format: give png, svg or both");
            p.figures = split_list(o->figures);
#if VISFORCE_HAS_VISION && VISFORCE_HAS_URDF
            p.spatial_arm = spatial_arm;
#endif
            const auto files = plot_folders({o->dirs.begin(), o->dirs.end()}, p);
            std::size_t figures = 0;
            for (const auto& f : files) {
              const std::string ext = f.extension().string();
              if (ext == ".png" || ext == ".svg" || ext == ".gif") {
                std::cout << f.string() << "\n";
                ++figures;
              }
            }
            std::cerr << "plot: " << figures << " figure files -> " << p.out_dir.string() << "\n";
            return kOk;
          }};
}

}  // namespace visforce::cli
