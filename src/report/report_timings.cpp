// The report's section "Time each step took": the timings `make reproduce` measured, tabulated and
// kept as report_data/timings.json.
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "report/report_doc.hpp"
#include "visforce/io/output.hpp"
#include "visforce/report/report.hpp"

namespace visforce::report_detail {
namespace {

/// The "step<TAB>seconds" lines of `tsv` ("" when it cannot be read), in their order; a line without
/// a tab, a step or a finite number of seconds is left out.
nlohmann::ordered_json read_timings(const std::filesystem::path& tsv) {
  nlohmann::ordered_json timings = nlohmann::ordered_json::object();
  std::istringstream is(slurp(tsv));
  std::string line;
  while (std::getline(is, line)) {
    const auto tab = line.find('\t');
    if (tab == std::string::npos) continue;
    const std::string step = line.substr(0, tab);
    char* end = nullptr;
    const double v = std::strtod(line.c_str() + tab + 1, &end);
    if (!std::isfinite(v) || step.empty()) continue;
    timings[step] = v;
  }
  return timings;
}

}  // namespace

void timings_section(const std::filesystem::path& tsv, const std::filesystem::path& data, std::vector<Block>& doc,
                     Sources& src) {
  add_heading(doc, 2, "Time each step took");
  const nlohmann::ordered_json timings = read_timings(tsv);
  if (timings.empty()) {
    add_paragraph(doc, "No timings were recorded (`make reproduce` measures each step and writes them to "
                       "`report_data/timings.tsv`).");
    return;
  }
  write_file_atomically(data / "timings.json", timings.dump(2) + "\n");
  const std::string file = std::string(kReportDataFolder) + "/timings.json";
  std::vector<std::vector<std::string>> rows = {{"step", "wall-clock time [s]"}};
  for (auto it = timings.begin(); it != timings.end(); ++it) {
    rows.push_back({"`" + it.key() + "`", src.number(timings, file, "/" + it.key(), 3)});
  }
  add_paragraph(doc, "Measured by `make reproduce` around each command (wall-clock, on the machine that made this "
                     "report).");
  add_table(doc, std::move(rows));
}

}  // namespace visforce::report_detail
