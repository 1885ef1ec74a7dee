// What the report calls a run: whether its scenario is the paper's, its arm, the loop it closed, and
// a list of scenarios in a sentence.
#include <algorithm>
#include <array>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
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

bool paper_run(const RunData& r) { return !r.urdf_arm && paper_scenario(r.scenario); }

namespace {

/// A value of summary.json in a message: its JSON text, or "missing".
std::string value_text(const Json& s, const std::string& pointer) {
  const Json::json_pointer p(pointer);
  if (!s.contains(p)) return "missing";
  const std::string text = s.at(p).dump();
  return text.size() > 80 ? text.substr(0, 77) + "..." : text;
}

/// Whether `s`[`pointer`] is a list of `count` numbers (null: a number that was not finite, as
/// visforce writes one; the report prints it "—").
bool numbers(const Json& s, const std::string& pointer, std::size_t count) {
  const Json::json_pointer p(pointer);
  if (!s.contains(p) || !s.at(p).is_array() || s.at(p).size() != count) return false;
  for (const Json& v : s.at(p)) {
    if (!v.is_number() && !v.is_null()) return false;
  }
  return true;
}

}  // namespace

void check_urdf_summary(const RunData& r) {
  if (!r.urdf_arm) return;
  const Json& s = r.summary;
  const std::string file = (r.dir / "summary.json").string();
  const auto bad = [&](const std::string& key, const std::string& pointer, const std::string& rule) {
    throw std::invalid_argument(file + ": " + key + " is " + value_text(s, pointer) + ": " + rule +
                                " (a URDF arm's run, as visforce run writes it)");
  };
  if (!s.contains("arm") || !s["arm"].is_object() || !s["arm"].contains("urdf") || !s["arm"]["urdf"].is_string() ||
      s["arm"]["urdf"].get<std::string>().empty()) {
    bad("arm.urdf", "/arm/urdf", "it must name the arm's URDF file");
  }
  const Json& dof = s["arm"].contains("dof") ? s["arm"]["dof"] : Json();
  if (!dof.is_number_integer() || dof.get<long long>() < 2) {
    bad("arm.dof", "/arm/dof", "it must be the arm's number of joints, an integer of at least 2");
  }
  const auto n = static_cast<std::size_t>(dof.get<long long>());
  for (const char* key : {"q", "xi"}) {
    if (!numbers(s, std::string("/final/") + key, n)) {
      bad(std::string("final.") + key, std::string("/final/") + key,
          "it must be a list of arm.dof = " + std::to_string(n) + " numbers, one per joint");
    }
  }
  if (!numbers(s, "/final/s", 2)) bad("final.s", "/final/s", "it must be a list of 2 numbers, (F_ex, c_ey)");
}

std::size_t joint_count(const RunData& r) {
  return r.urdf_arm ? r.summary.at("arm").at("dof").get<std::size_t>() : 2;
}

namespace {

std::string urdf_file(const RunData& r) {
  std::string urdf = std::filesystem::path(r.summary.at("arm").at("urdf").get<std::string>()).filename().string();
  std::replace(urdf.begin(), urdf.end(), '`', '\'');  // inside a code span
  return urdf;
}

}  // namespace

std::string arm_text(const RunData& r) {
  if (!r.urdf_arm) return "the two-link arm";
  return "the URDF arm `" + urdf_file(r) + "`, " + std::to_string(joint_count(r)) + " joints";
}

std::string arm_text(const RunData& r, const std::string& file, Sources& src) {
  if (!r.urdf_arm) return "the two-link arm";
  return "the URDF arm `" + urdf_file(r) + "`, " + src.number(r.summary, file, "/arm/dof", 6) + " joints";
}

std::vector<std::pair<std::string, std::vector<std::string>>> scenarios_by_arm(const std::vector<const RunData*>& runs,
                                                                               bool urdf_only) {
  std::vector<std::pair<std::string, std::vector<std::string>>> arms;
  for (const RunData* r : runs) {
    if (urdf_only && !r->urdf_arm) continue;
    const std::string arm = arm_text(*r);
    auto it = std::find_if(arms.begin(), arms.end(), [&](const auto& a) { return a.first == arm; });
    if (it == arms.end()) it = arms.insert(arms.end(), {arm, {}});
    if (std::find(it->second.begin(), it->second.end(), r->scenario) == it->second.end()) it->second.push_back(r->scenario);
  }
  return arms;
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
