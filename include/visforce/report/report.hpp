#pragma once
// `visforce report`: report.md and report.html for a folder of runs and figures.
#include <filesystem>
#include <string>
#include <vector>

namespace visforce {

struct ReportOptions {
  std::filesystem::path dir;          ///< the folder with the run folders and the figures
  std::filesystem::path paper_notes;  ///< docs/paper-notes.md, whose loose ends the report lists
  std::filesystem::path timings;      ///< timings.tsv: "step<TAB>seconds" lines; optional
};

/// Writes DIR/report.md, DIR/report.html and DIR/report_sources.json; returns their paths.
std::vector<std::filesystem::path> write_report(const ReportOptions& options);

}  // namespace visforce
