// `visforce report`: the run folders of DIR, then each section in the report's order (each in its own
// file), rendered as report.md and report.html.
#include "visforce/report/report.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "report/report_doc.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/run_data.hpp"

namespace visforce {
namespace report_detail {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

namespace {

/// The run folders of `dir` (those with a summary.json), in name order; there must be one. The
/// three-dimensional ones go to `spatial`: their section is their own.
std::vector<RunData> load_runs(const std::filesystem::path& dir, std::vector<RunData>& spatial) {
  std::vector<std::filesystem::path> dirs;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_directory() && std::filesystem::exists(e.path() / "summary.json")) dirs.push_back(e.path());
  }
  std::sort(dirs.begin(), dirs.end());
  std::vector<RunData> runs;
  for (const auto& d : dirs) {
    RunData r = load_run(d);
    if (r.spatial) {
      spatial.push_back(std::move(r));
      continue;
    }
    runs.push_back(std::move(r));
    // A URDF arm's tables are per joint: what they read is checked before anything is written.
    check_urdf_summary(runs.back());
  }
  if (runs.empty() && spatial.empty()) throw std::invalid_argument(dir.string() + ": no run folder (with summary.json) in it");
  return runs;
}

/// write_report, but for turning a JSON file of the wrong shape into bad input.
std::vector<std::filesystem::path> write_report_unchecked(const ReportOptions& o) {
  std::vector<RunData> spatial;
  const std::vector<RunData> runs = load_runs(o.dir, spatial);
  Sources src;
  std::vector<Block> doc;

  // The report is about its runs: the title names their scenarios, the paper's labels only its own
  // (on the two-link arm: a URDF arm's run is none of the paper's experiments).
  std::vector<std::string> scenario_names, paper_names;
  const auto add = [](std::vector<std::string>& names, const std::string& name) {
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  };
  for (const RunData& r : runs) {
    add(scenario_names, r.scenario);
    if (paper_run(r)) add(paper_names, r.scenario);
  }
  for (const RunData& r : spatial) add(scenario_names, r.scenario);
  const bool any_paper = !paper_names.empty();
  std::string title = "visforce report: ";
  for (std::size_t i = 0; i < scenario_names.size(); ++i) title += (i ? ", " : "") + scenario_names[i];
  add_heading(doc, 1, title);

  if (!runs.empty()) verdicts_section(o.dir, runs, doc, src);
  spatial_section(spatial, doc, src);
  if (!runs.empty()) {
    runs_section(runs, paper_names, doc, src);
    claims_section(runs, any_paper, doc, src);
  }
  const std::vector<RunData> sampled = sampled_runs(o.dir);
  if (!runs.empty()) figures_section(o.dir, runs, sampled, doc);
  camera_section(o.dir, runs, sampled, doc, src);
  observer_section(o.dir, doc, src);
  vision_section(o.dir, doc, src);
  tune_section(o.dir, doc, src);
  // The paper's loose ends are about its experiments: only with one of its scenarios.
  if (any_paper) loose_ends_section(o.paper_notes, doc);
  if (!runs.empty()) parameters_section(runs, any_paper, doc, src);
  const std::filesystem::path data = o.dir / kReportDataFolder;
  std::filesystem::create_directories(data);
  timings_section(o.timings, data, doc, src);

  write_file_atomically(o.dir / "report.md", render_markdown(doc));
  write_file_atomically(o.dir / "report.html", render_html(doc, title));
  write_file_atomically(data / "report_sources.json", src.entries().dump(2) + "\n");
  return {o.dir / "report.md", o.dir / "report.html", data / "report_sources.json"};
}

}  // namespace
}  // namespace report_detail

// The JSON files are read where each value is needed: one of the wrong type is bad input.
std::vector<std::filesystem::path> write_report(const ReportOptions& o) {
  try {
    return report_detail::write_report_unchecked(o);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(o.dir.string() + ": a JSON file of its folders is not as visforce wrote it: " + e.what());
  }
}

}  // namespace visforce
