// The report's section "Parameters of each scenario, defaults included": each run's resolved
// scenario, key by key in the file's order, with who gives each value (the paper, or visforce).
#include <set>

#include "report/report_doc.hpp"

namespace visforce::report_detail {
namespace {

/// Where the paper itself gives a parameter; everything else is a visforce default or choice.
bool from_paper(const std::string& key, bool l2_experiment) {
  // ε_ξ, ε_s and γ are given for the L2-gain experiments (Sec. IV-B) only.
  if (key.rfind("analysis.eps", 0) == 0) return l2_experiment;
  static const std::set<std::string> paper = {
      "wall.stiffness",        "controller.desired_force", "controller.desired_image", "controller.K_xi",
      "controller.K_p",        "controller.K_Fc",          "initial.q",                "initial.dq",
      "analysis.eps_xi",       "analysis.eps_s",           "analysis.gamma",           "target.velocity"};
  return paper.count(key) > 0;
}

/// The resolved scenario as rows "key | value | given by", every number through `src`.
void parameter_rows(const nlohmann::ordered_json& doc, const std::string& file, const nlohmann::ordered_json& node,
                    const std::string& key, const std::string& pointer, bool l2, bool paper, Sources& src,
                    std::vector<std::vector<std::string>>& rows) {
  if (node.is_object()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (it.key() == "name") continue;
      parameter_rows(doc, file, it.value(), key.empty() ? it.key() : key + "." + it.key(), pointer + "/" + it.key(), l2,
                     paper, src, rows);
    }
    return;
  }
  std::string value;
  if (node.is_array()) {
    value = "[";
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (i) value += ", ";
      value += node[i].is_number() ? src.number(doc, file, pointer + "/" + std::to_string(i), 6)
                                   : "`" + node[i].dump() + "`";
    }
    value += "]";
  } else if (node.is_number()) {
    value = src.number(doc, file, pointer, 6);
  } else if (node.is_string()) {
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "`" + std::string.
    value = "`";
    value += node.get<std::string>();
    value += "`";
  } else {
    value = "`" + node.dump() + "`";
  }
  rows.push_back({"`" + key + "`", value,
                  !paper                ? "the scenario or a visforce default"
                  : from_paper(key, l2) ? "the paper"
                                        : "visforce default or choice"});
}

}  // namespace

void parameters_section(const std::vector<RunData>& runs, bool any_paper, std::vector<Block>& doc, Sources& src) {
  add_heading(doc, 2, "Parameters of each scenario, defaults included");
  add_paragraph(doc, any_paper ? "The resolved scenario of each run (`summary.json` resolved_scenario): every key, "
                                 "with the defaults visforce fills in where the paper is silent."
                               : "The resolved scenario of each run (`summary.json` resolved_scenario): every key, "
                                 "the defaults included.");
  for (const RunData& r : runs) {
    add_heading(doc, 3, "`" + r.folder + "`");
    std::vector<std::vector<std::string>> rows = {{"key", "value", "given by"}};
    // In the file's own order (the order of the scenario format), not sorted.
    const auto summary = nlohmann::ordered_json::parse(slurp(r.dir / "summary.json"));
    const auto& resolved = summary.at("resolved_scenario");
    const bool l2 = resolved.contains("analysis") && resolved["analysis"].contains("gamma");
    parameter_rows(summary, r.folder + "/summary.json", resolved, "", "/resolved_scenario", l2,
                   paper_run(r), src, rows);
    add_table(doc, std::move(rows));
  }
}

}  // namespace visforce::report_detail
