#pragma once
// `visforce plot`: the figures of a reproduction, drawn by gnuplot from the files that `run` and
// `certify` wrote. Every figure is NAME.png / NAME.svg (or arm.gif) in the output folder, plus, in
// its subfolder gnuplot/, NAME.gp (the script, kept so that it can be restyled and run again there)
// and NAME__*.dat (the data it reads).
#include <filesystem>
#include <string>
#include <vector>

#include "visforce/io/run_data.hpp"

namespace visforce {

/// An output format of a figure.
enum class FigureFormat { png, svg, gif };
/// "png", "svg" or "gif"; throws std::invalid_argument naming the value otherwise.
FigureFormat parse_figure_format(const std::string& name);

/// The figures `visforce plot` can draw, by the name given to --figures, with the file each writes:
///   xi          fig4_xi       ξ1(t), ξ2(t) (the paper's Fig. 4), one curve per run
///   s           fig5_s        F_ex(t) and c_ey(t) in two panels (Fig. 5)
///   z           fig6_z        ‖z(t)‖, one panel per scenario, one curve per loop and plant (Fig. 6)
///   passivity   passivity     V(t) − V(0) against ∫uᵀν (Lemma 1) and V(t) on a log scale (Theorem 1)
///   torques     torques       τ1(t), τ2(t)
///   image_plane image_plane   the target's path in the virtual image plane c
///   arm         arm           arm.gif (the arm, the wall, the camera's footprint and the target,
///                             animated, one run after another) and arm_strobe.png
///   gamma_map   gamma_map     γ_min(q) over each certified region and loop, with the run's path
const std::vector<std::string>& figure_names();
/// The file name (without extension) of a figure, e.g. "fig4_xi" for "xi".
std::string figure_file(const std::string& figure);

struct PlotOptions {
  std::filesystem::path out_dir = ".";  ///< the figures; their scripts and data go to out_dir/gnuplot
  std::vector<FigureFormat> formats{FigureFormat::png, FigureFormat::svg};
  std::vector<std::string> figures;  ///< empty: every figure the runs have the data for
};

/// Draws the figures for `runs`; returns the files written (figures, scripts and data).
/// A figure whose data no run has (gamma_map without a certified run) is skipped when `figures` is
/// empty and an error (std::invalid_argument) when it is asked for.
std::vector<std::filesystem::path> plot_runs(const std::vector<RunData>& runs, const PlotOptions& options);

}  // namespace visforce
