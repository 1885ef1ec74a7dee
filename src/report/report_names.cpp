// What the report calls a run: whether its scenario is the paper's, the loop it closed, and a list
// of scenarios in a sentence.
#include <array>
#include <string>
#include <vector>

#include "report/report_doc.hpp"

namespace visforce::report_detail {

bool paper_scenario(const std::string& name) {
  static const std::array<const char*, 3> paper = {"paper_stability", "paper_l2_gain_a", "paper_l2_gain_b"};
  for (const char* p : paper) {
    if (name == p) return true;
  }
  return false;
}

std::string loop_text(const RunData& r, const std::string& file, Sources& src) {
  const std::string estimated = r.target_velocity == "estimated" ? ", target estimated" : "";
  if (!r.resolved().contains("sensing")) return "continuous" + estimated;
  // Each number in its own statement: recorded in reading order.
  const std::string control = src.number(r.summary, file, "/resolved_scenario/sensing/control_rate", 4);
  const std::string rate = src.number(r.summary, file, "/resolved_scenario/sensing/camera/rate", 4);
  const std::string latency = src.number(r.summary, file, "/resolved_scenario/sensing/camera/latency", 3, 1000);
  return "sampled: controller " + control + " Hz, camera " + rate + " Hz, latency " + latency + " ms" + estimated;
}

std::string names_text(const std::vector<std::string>& names) {
  std::string t;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) t += i + 1 == names.size() ? " and " : ", ";
    t += "`" + names[i] + "`";
  }
  return t.empty() ? "the runs of this folder" : t;
}

}  // namespace visforce::report_detail
