#pragma once
// `visforce report`: report.md and report.html for a folder of runs and figures.
#include <filesystem>
#include <string>
#include <vector>

namespace visforce {

/// The subfolder of a report's folder for what the report is checked against rather than read:
/// report_sources.json, the timings (timings.tsv in, timings.json out).
inline constexpr const char* kReportDataFolder = "report_data";
/// The subfolder of a report's folder whose run folders hold sampled runs (a `sensing` section):
/// the section "On a real camera" tabulates them beside the continuous runs of their scenario.
inline constexpr const char* kSampledFolder = "sampled";
/// The subfolder of a report's folder whose folders hold what `visforce margins` wrote (margins.json,
/// margins_map.csv): the section "On a real camera" tabulates each one's margins beside the
/// figure stability_map.
inline constexpr const char* kMarginsFolder = "margins";

/// The subfolder of a report's folder whose run folders are the observer's table
/// (scripts/observer-runs.sh: `<target>_<loop>_<case>[_mujoco]`): the section "Estimating the target".
inline constexpr const char* kObserverFolder = "observer";

/// The subfolder of a report's folder whose run folders are the rendered camera's (vision_30hz with
/// camera.source rendered and model) and whose figures are theirs (image_plane_camera): the section
/// "The rendered camera".
inline constexpr const char* kVisionFolder = "vision";

/// The subfolder of a report's folder whose folders hold what `visforce tune` wrote with `sensing`
/// (tune.json, tradeoff.csv): the section "Tuning the gains", beside the figure tradeoff.
inline constexpr const char* kTuneFolder = "tune";

struct ReportOptions {
  std::filesystem::path dir;          ///< the folder with the run folders and the figures
  std::filesystem::path paper_notes;  ///< docs/paper-notes.md, whose loose ends the report lists
  std::filesystem::path timings;      ///< "step<TAB>seconds" lines (DIR/report_data/timings.tsv); optional
};

/// Writes DIR/report.md, DIR/report.html and DIR/report_data/report_sources.json (with
/// DIR/report_data/timings.json when there are timings); returns the paths of the first three.
std::vector<std::filesystem::path> write_report(const ReportOptions& options);

}  // namespace visforce
