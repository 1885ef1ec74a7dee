// The report's section "The runs": what the report is about, and a row per run folder of DIR.
#include "report/report_doc.hpp"
#include "visforce/version.hpp"

namespace visforce::report_detail {

void runs_section(const std::vector<RunData>& runs, const std::vector<std::string>& paper_names,
                  std::vector<Block>& doc, Sources& src) {
  add_heading(doc, 2, "The runs");
  std::string intro =
      "Passivity-based visual force feedback control of a two-link planar arm with an eye-in-hand camera pushing on "
      "a compliant wall. Every number below is read from the `summary.json` and `certificate.json` files in this "
      "folder (`report_data/report_sources.json` lists where each one comes from); the figures are drawn by "
      "`visforce plot` from the same files, and each one's gnuplot script and data are in `gnuplot/`.";
  if (!paper_names.empty()) {
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on " " + std::string.
    intro += " ";
    intro += names_text(paper_names);
    intro += paper_names.size() > 1 ? " are" : " is";
    intro += " the paper's (Sec. IV); the paper's labels (Fig. 4, Gain A, ...) are theirs alone.";
  }
  add_paragraph(doc, std::move(intro));
  std::vector<std::vector<std::string>> rows = {
      {"run folder", "scenario", "plant", "loop", "target velocity", "visforce version", "status"}};
  for (const RunData& r : runs) {
    const std::string loop = loop_text(r, r.folder + "/summary.json", src);
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "`" + std::string.
    std::string version = "`";
    version += r.summary.value("visforce_version", std::string(kVersion));
    version += "`";
    rows.push_back({"`" + r.folder + "`", "`" + r.scenario + "`", r.plant_name(), loop, r.target_velocity, version,
                    r.summary.value("status", "?")});
  }
  add_table(doc, std::move(rows));
}

}  // namespace visforce::report_detail
