#pragma once
// `visforce plot`: the figures of a reproduction, drawn by gnuplot from the files that `run` and
// `certify` wrote. Every figure is NAME.png / NAME.svg (or arm.gif) in the output folder, plus, in
// its subfolder gnuplot/, NAME.gp (the script, kept so that it can be restyled and run again there)
// and NAME__*.dat (the data it reads).
#include <filesystem>
#include <functional>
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
///   image_plane image_plane   the target's path in the virtual image plane c (a rendered camera's
///                             detections as points on it), and for runs with camera.csv also
///               image_plane_camera the detected f against the model's f over time, lost frames
///                             marked, and the detection error ‖f − f_model‖
///   arm         arm           arm.gif (the arm, the wall, the camera's footprint and the target,
///                             animated, one run after another) and arm_strobe.png
///   gamma_map   gamma_map     γ_min(q) over each certified region and loop, with the run's path
///   sampling_map sampling_map a sweep's empirical L2 gain over (camera rate, latency), one panel per
///                             target velocity mode, diverged cells marked, the continuous runs
///                             given as the reference on the colour bar and in the legend
///   stability_map stability_map a margins folder's ρ (the sampled loop's monodromy) over (camera
///                             rate, latency), one panel per margins folder: the ρ = 1 contour, the
///                             operating point, the delay margin on the map's grid and, with a sweep
///                             of the same scenario, each simulated cell converged or diverged
///   tradeoff    tradeoff      a tune folder's certified γ against the exact camera delay margin over
///                             the points of tradeoff.csv, the frontier joined, the given and the
///                             tuned gains marked, the bound analysis.gamma drawn
///   observer    observer      the estimated loop's ṗ̂_wo,y against the target's ẏ_wo, and the
///                             position error ‖p_wo − p̂_wo‖ (log scale), one curve per such run
const std::vector<std::string>& figure_names();
/// The file name (without extension) of a figure, e.g. "fig4_xi" for "xi".
std::string figure_file(const std::string& figure);

/// Draws one three-dimensional run's arm as STEM.mp4, STEM.gif and STEM_strobe.png into a folder
/// and returns the files written.
using SpatialArmFigures =
    std::function<std::vector<std::filesystem::path>(const RunData& run, const std::filesystem::path& dir, const std::string& stem)>;

struct PlotOptions {
  std::filesystem::path out_dir = ".";  ///< the figures; their scripts and data go to out_dir/gnuplot
  std::vector<FigureFormat> formats{FigureFormat::png, FigureFormat::svg};
  std::vector<std::string> figures;  ///< empty: every figure the runs have the data for
  /// `arm` of three-dimensional runs, which MuJoCo renders (the command line passes the vision
  /// layer's); absent, `arm` is not drawn for them. STEM is "arm", or "arm__FOLDER" for each of
  /// several runs.
  SpatialArmFigures spatial_arm;
};

/// A sweep's folder read back: the sweep.csv that `visforce sweep` wrote, cells as written.
struct SweepData {
  std::filesystem::path dir;
  std::string folder;  ///< the folder's name, e.g. camera_rate_latency
  std::string base;    ///< sweep.json's base scenario file as written; "" when there is no sweep.json
  CsvTable table;
};
/// Whether DIR is a sweep's folder: it holds sweep.csv and no summary.json.
bool is_sweep_folder(const std::filesystem::path& dir);
/// Reads DIR/sweep.csv; throws std::invalid_argument naming the folder when there is none.
SweepData load_sweep(const std::filesystem::path& dir);

/// A margins folder read back: margins.json and margins_map.csv, as `visforce margins` wrote them.
struct MarginsData {
  std::filesystem::path dir;
  std::string folder;       ///< the folder's name, e.g. paper_l2_gain_a
  nlohmann::json margins;   ///< margins.json
  CsvTable map;             ///< margins_map.csv: camera_rate [Hz], latency [s], rho (empty: not computed)
};
/// Whether DIR is a margins folder: it holds margins.json.
bool is_margins_folder(const std::filesystem::path& dir);
/// Reads DIR/margins.json and DIR/margins_map.csv; throws std::invalid_argument naming the folder
/// and the missing file.
MarginsData load_margins(const std::filesystem::path& dir);

/// A tune folder read back: tune.json and tradeoff.csv, as `visforce tune` wrote them with `sensing`.
struct TuneData {
  std::filesystem::path dir;
  std::string folder;
  nlohmann::json tune;  ///< tune.json
  CsvTable tradeoff;    ///< tradeoff.csv: gains, gamma, rho, delay_margin [s] (empty: none), frontier (0/1)
};
/// Whether DIR is a tune folder: it holds tradeoff.csv.
bool is_tune_folder(const std::filesystem::path& dir);
/// Reads DIR/tune.json and DIR/tradeoff.csv; throws std::invalid_argument naming the folder when
/// either is missing.
TuneData load_tune(const std::filesystem::path& dir);

/// Draws the figures for `runs`, `sweeps` and `margins`; returns the files written (figures, scripts and data).
/// A figure whose data is missing (gamma_map without a certified run, sampling_map without a sweep,
/// stability_map without a margins folder, a time series without a run) is skipped when `figures` is empty and an error
/// (std::invalid_argument) when it is asked for.
std::vector<std::filesystem::path> plot_runs(const std::vector<RunData>& runs, const PlotOptions& options,
                                             const std::vector<SweepData>& sweeps = {},
                                             const std::vector<MarginsData>& margins = {},
                                             const std::vector<TuneData>& tunes = {});
/// plot_runs of folders as `visforce plot` reads them: a tune folder (tradeoff.csv), a margins folder
/// (margins.json), a sweep folder (sweep.csv, no summary.json), else a run folder.
std::vector<std::filesystem::path> plot_folders(const std::vector<std::filesystem::path>& folders,
                                                const PlotOptions& options);

}  // namespace visforce
