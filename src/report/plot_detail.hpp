#pragma once
// Helpers shared by the figure builders of src/report/plot*.cpp.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/format.hpp"
#include "report/gnuplot.hpp"
#include "visforce/report/plot.hpp"

namespace visforce::plot_detail {

/// A file name made only of letters, digits, '_', '-' and '.', for data files named after runs.
std::string safe_file_name(const std::string& text);

/// The columns `columns` of a run's trajectory, copied as written, as a whitespace-separated data
/// file with a "# name ..." header. Rows with a non-finite or empty cell are left out.
std::string trajectory_columns(const RunData& run, const std::vector<std::string>& columns);

/// Writes a data file for a figure into `dir`/gnuplot atomically and returns its name (the scripts
/// read it from there).
std::string write_data(const std::filesystem::path& dir, const std::string& name, const std::string& content,
                       std::vector<std::filesystem::path>& written);

/// The legend text of `run` among `group`: the parts (scenario, target velocity, plant) that vary
/// within the group, or the plant alone when nothing varies.
std::string run_label(const RunData& run, const std::vector<const RunData*>& group);

/// The line style of a run: solid for the analytic plant (blue: target velocity known, orange:
/// unknown), dashed for MuJoCo (green: known, purple: unknown).
int line_style(const RunData& run);
/// The gnuplot line style of a run among `group`: `ls line_style(run)` for the continuous loop; for
/// a sampled run (a `sensing` section) a colour of its own, dotted when the target velocity is unknown.
std::string line_spec(const RunData& run, const std::vector<const RunData*>& group);

/// The corners of a 2 half_w × 2 half_h rectangle turned by θ about its centre (x, y), the first
/// repeated to close it: (x, y) + R(θ) f over the image's corners f, as in eqs. (4) and (7).
std::array<std::array<double, 2>, 5> turned_rectangle(double x, double y, double theta, double half_w, double half_h);

/// "γ = 5.54" style text of a scenario's gains for panel titles.
std::string gains_text(const RunData& run);

/// Renders (render_figure) and appends what was written, the script first.
void render(const std::filesystem::path& dir, const std::string& name, const std::string& script,
            const std::vector<FigureFormat>& formats, std::vector<std::filesystem::path>& written);

/// "continuous loop", or "camera 30 Hz, 33 ms late" ("camera 30 Hz, no latency") for a run with a
/// `sensing` section (its resolved scenario's).
std::string sensing_label(const RunData& run);
/// "controller 1000 Hz" for a run with a `sensing` section, "" for the continuous loop.
std::string control_rate_label(const RunData& run);

/// The edges of the cells around sorted values: midpoints between neighbours (geometric on a log
/// axis), the outer edges as far out as the inner ones; a lone value spans `single_half_width`
/// either way (a factor on a log axis).
std::vector<double> cell_edges(const std::vector<double>& v, bool geometric, double single_half_width);

/// image_plane (plot_image_plane.cpp): the target's path in the virtual image plane c of every run.
void plot_image_plane(const std::vector<RunData>& runs, const PlotOptions& o, std::vector<std::filesystem::path>& w);
void plot_arm(const std::vector<const RunData*>& runs, const PlotOptions& o, std::vector<std::filesystem::path>& written);
void plot_gamma_map(const std::vector<const RunData*>& runs, const PlotOptions& o,
                    std::vector<std::filesystem::path>& written);
/// The sweep columns of the sampling and stability maps' axes and of their loop.
inline constexpr const char* kRate = "sensing.camera.rate";
inline constexpr const char* kLatency = "sensing.camera.latency";
inline constexpr const char* kMode = "controller.target_velocity";
void plot_sampling_map(const std::vector<const RunData*>& runs, const std::vector<SweepData>& sweeps,
                       const PlotOptions& o, std::vector<std::filesystem::path>& written);
void plot_stability_map(const std::vector<MarginsData>& margins, const std::vector<SweepData>& sweeps,
                        const PlotOptions& o, std::vector<std::filesystem::path>& written);

/// Whether a run's trajectory.csv has the observer's columns (xo_hat, yo_hat, vxo_hat, vyo_hat).
bool has_estimate(const RunData& run);
void plot_observer(const std::vector<const RunData*>& runs, const PlotOptions& o,
                   std::vector<std::filesystem::path>& written);

/// Whether a run has camera.csv (a rendered camera).
bool has_camera(const RunData& run);
/// "# cx cy" rows of the detected target in the virtual image plane, c = R(θ) f, one per found frame.
std::string detected_virtual_image(const RunData& run);
/// image_plane_camera: the detected f against the model's f over time, lost frames marked, and the
/// detection error, for each run with camera.csv. Throws std::invalid_argument when none has one.
void plot_image_plane_camera(const std::vector<const RunData*>& runs, const PlotOptions& o,
                             std::vector<std::filesystem::path>& written);

void plot_tradeoff(const std::vector<TuneData>& tunes, const PlotOptions& o, std::vector<std::filesystem::path>& written);

}  // namespace visforce::plot_detail
