// The report's section "The runs": what the report is about, and a row per run folder of DIR.
#include <algorithm>

#include "report/report_doc.hpp"
#include "visforce/version.hpp"

namespace visforce::report_detail {

void runs_section(const std::vector<RunData>& runs, const std::vector<std::string>& paper_names,
                  std::vector<Block>& doc, Sources& src) {
  add_heading(doc, 2, "The runs");
  std::vector<const RunData*> all;
  for (const RunData& r : runs) all.push_back(&r);
  const bool urdf = std::any_of(runs.begin(), runs.end(), [](const RunData& r) { return r.urdf_arm; });
  const auto arms = scenarios_by_arm(all, false);
  std::string intro = "Passivity-based visual force feedback control of a two-link planar arm";
  if (urdf) {
    // A URDF arm: the paper's loop with its task Jacobian J_y in place of J_p (docs/planar-chain.md).
    intro = "Passivity-based visual force feedback control of a planar arm (docs/planar-chain.md: a URDF arm's loop "
            "is the paper's with the task Jacobian J_y in place of J_p)";
  }
  intro += " with an eye-in-hand camera pushing on a compliant wall";
  if (urdf) {
    intro += ": ";
    for (std::size_t i = 0; i < arms.size(); ++i) {
      if (i) intro += i + 1 == arms.size() ? " and " : ", ";
      intro += arms[i].first + " (" + names_text(arms[i].second) + ")";
    }
  }
  intro +=
      ". Every number below is read from the `summary.json` and `certificate.json` files in this "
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
  // The arm's column only where a URDF arm's run makes it tell runs apart.
  if (urdf) rows[0].insert(rows[0].begin() + 2, "arm");
  for (const RunData& r : runs) {
    // In the row's order: the arm's number of joints before the loop's rates.
    const std::string arm = urdf ? arm_text(r, r.folder + "/summary.json", src) : "";
    const std::string loop = loop_text(r, r.folder + "/summary.json", src);
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "`" + std::string.
    std::string version = "`";
    version += r.summary.value("visforce_version", std::string(kVersion));
    version += "`";
    rows.push_back({"`" + r.folder + "`", "`" + r.scenario + "`", r.plant_name(), loop, r.target_velocity, version,
                    r.summary.value("status", "?")});
    if (urdf) rows.back().insert(rows.back().begin() + 2, arm);
  }
  add_table(doc, std::move(rows));
}

}  // namespace visforce::report_detail
