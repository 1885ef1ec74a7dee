// The report's section "Tuning the gains": what `visforce tune` wrote into DIR/tune/*/ (tune.json,
// tradeoff.csv), a table per folder and the trade-off figure.
#include <string>

#include "report/report_doc.hpp"
#include "visforce/io/output.hpp"
#include "visforce/report/report.hpp"

namespace visforce::report_detail {
namespace {

std::string text(const Json& t, const char* key) {
  return t.contains(key) && t[key].is_string() ? t[key].get<std::string>() : std::string("?");
}

}  // namespace

void tune_section(const std::filesystem::path& dir, std::vector<Block>& doc, Sources& src) {
  const std::vector<std::filesystem::path> folders = folders_with(dir / kTuneFolder, "tune.json");
  const bool figure = std::filesystem::exists(dir / "tradeoff.png");
  if (folders.empty() && !figure) return;
  doc.push_back({Block::heading, 2, "Tuning the gains", {}, "", ""});
  doc.push_back({Block::paragraph, 0,
                 "`visforce tune` chooses K_ξ and K_p (K_Fc fixed unless asked) to minimise the certified γ over the "
                 "scenario's region (objective gamma), or to maximise the sampled loop's exact camera delay margin "
                 "keeping that γ within analysis.gamma (objective delay_margin). Every candidate keeps the sampled "
                 "loop's ρ ≤ analysis.rho_max at the scenario's rates and latency (docs/margins.md); “without the "
                 "margin” is the objective at the optimum found without that bound (for gamma the continuous "
                 "optimum), “with it” at the result.",
                 {}, "", ""});
  std::vector<std::string> names;
  for (const auto& d : folders) {
    const std::string folder = std::string(kTuneFolder) + "/" + d.filename().string();
    const std::string f = folder + "/tune.json";
    const Json t = read_json(d / "tune.json");
    const bool gamma = text(t, "objective") != "delay_margin";
    names.push_back("`" + text(t, "scenario") + "` (" + text(t, "objective") + ", target velocity " + text(t, "loop") +
                    ")");
    doc.push_back({Block::heading, 3,
                   "`" + d.filename().string() + "`: `" + text(t, "scenario") + "`, objective " + text(t, "objective") +
                       ", target velocity " + text(t, "loop"),
                   {}, "", ""});
    std::vector<std::vector<std::string>> rows = {{"quantity", "given gains", "tuned gains", "from `tune.json`"}};
    auto row = [&](const std::string& name, const std::string& key, int digits, double scale) {
      const std::string before = src.number(t, f, "/before/" + key, digits, scale);
      const std::string after = src.number(t, f, "/after/" + key, digits, scale);
      rows.push_back({name, before, after, "before." + key + ", after." + key});
    };
    // One entry per joint: two on the two-link arm, n in a URDF arm's tune.json (a list that is not
    // one is refused by the entries' reading, naming them).
    auto gains = [&](const std::string& name, const std::string& key) {
      const auto where = Json::json_pointer("/before/" + key);
      const std::size_t n = t.contains(where) && t.at(where).is_array() ? t.at(where).size() : 2;
      const std::string before = src.list(t, f, "/before/" + key, n, 4);
      const std::string after = src.list(t, f, "/after/" + key, n, 4);
      rows.push_back({name, before, after, "before." + key + ", after." + key});
    };
    gains("K_ξ", "K_xi");
    gains("K_p", "K_p");
    row("certified γ over the region (Theorem 2, the continuous loop)", "gamma_region", 4, 1);
    row("ρ at the scenario's rates and latency", "rho", 4, 1);
    row("camera delay margin [ms]", "camera_delay_margin", 4, 1000);
    {
      const double scale = gamma ? 1 : 1000;
      const std::string bound = src.number(t, f, "/rho_max", 4);
      const std::string without = src.number(t, f, "/margin_cost/without_rho_max", 4, scale);
      const std::string with = src.number(t, f, "/margin_cost/with_rho_max", 4, scale);
      const std::string ratio = src.number(t, f, "/margin_cost/ratio", 4);
      rows.push_back({"analysis.rho_max, the bound on ρ of every candidate", "—", bound, "rho_max"});
      rows.push_back({std::string(gamma ? "γ" : "delay margin [ms]") + " without the margin, with it (ratio)", without,
                      with + " (" + ratio + ")", "margin_cost.without_rho_max, with_rho_max, ratio"});
    }
    doc.push_back({Block::table, 0, "", std::move(rows), "", ""});
  }
  if (figure) {
    std::string runs;
    for (std::size_t i = 0; i < names.size(); ++i) runs += (i ? (i + 1 == names.size() ? " and " : ", ") : "") + names[i];
    const std::string svg = std::filesystem::exists(dir / "tradeoff.svg") ? "tradeoff.svg" : "";
    doc.push_back({Block::figure, 0,
                   "The trade-off between the certified γ (Theorem 2, the continuous loop) and the sampled loop's exact "
                   "camera delay margin over the points `visforce tune` evaluated" +
                       (runs.empty() ? std::string() : " for " + runs) +
                       ": the frontier joined, the given and the tuned gains marked, the bound analysis.gamma drawn.",
                   {}, "tradeoff.png", svg});
  }
}

}  // namespace visforce::report_detail
