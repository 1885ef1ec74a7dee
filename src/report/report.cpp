#include "visforce/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/format.hpp"
#include "report/plot_detail.hpp"
#include "report/report_doc.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/run_data.hpp"
#include "visforce/version.hpp"

namespace visforce {
namespace {

using report_detail::Block;
using report_detail::Sources;
using report_detail::camera_of;
using report_detail::camera_text;
using report_detail::margins_folders;
using report_detail::margins_rows;
using report_detail::sampled_runs;
using Json = nlohmann::json;


std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// The section "Where the paper and the physics disagree, and other loose ends" of paper-notes.md,
/// verbatim (without its heading), or "" when the file or the section is missing.
std::string loose_ends(const std::filesystem::path& notes) {
  const std::string s = slurp(notes);
  const std::string heading = "## Where the paper and the physics disagree";
  const auto a = s.find(heading);
  if (a == std::string::npos) return "";
  const auto body = s.find('\n', a);
  auto b = s.find("\n## ", body);
  std::string text = s.substr(body + 1, b == std::string::npos ? std::string::npos : b - body - 1);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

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
    value = "`" + node.get<std::string>() + "`";
  } else {
    value = "`" + node.dump() + "`";
  }
  rows.push_back({"`" + key + "`", value,
                  !paper                ? "the scenario or a visforce default"
                  : from_paper(key, l2) ? "the paper"
                                        : "visforce default or choice"});
}

/// "(a, b)" of a pair; the numbers are recorded in reading order (the operands of + are not
/// evaluated in a fixed order, so each is taken in its own statement).
std::string pair(Sources& src, const Json& doc, const std::string& file, const std::string& pointer) {
  const std::string a = src.number(doc, file, pointer + "/0", 2);
  const std::string b = src.number(doc, file, pointer + "/1", 2);
  return "(" + a + ", " + b + ")";
}

struct Figure {
  const char* file;
  const char* paper_caption;  ///< when every run it draws is one of the paper's
  const char* caption;        ///< otherwise; {runs} stands for the scenarios it draws
};

const Figure kFigures[] = {
    {"fig4_xi", "Fig. 4 of the paper: ξ(t) = q̇ − u_d (20) for paper_stability. ξ(0) is not 0 (loose end 3): "
                "u_d = K_p J_pᵀ K_Fc s (26) is large while s(0) ≠ 0.",
     "ξ(t) = q̇ − u_d (20) for {runs}."},
    {"fig5_s", "Fig. 5 of the paper: the visual force error s = (F_ex, c_ey) (13)–(14) for paper_stability, "
               "which converges to 0 (Theorem 1).",
     "The visual force error s = (F_ex, c_ey) (13)–(14) for {runs}; Theorem 1 says it converges to 0."},
    {"fig6_z", "Fig. 6 of the paper: ‖z(t)‖ for Gain A (top) and Gain B (bottom), each with the target velocity "
               "known to the controller (the loop the paper analyses) and unknown (the implementable law), on a log "
               "scale. Sampled runs (a 1 kHz controller and a camera), when drawn, are the thinner curves, labelled "
               "with their rates and latency.",
     "‖z(t)‖, the output of Theorem 2, for {runs}, one panel per scenario and a curve per loop and plant, on a log "
     "scale."},
    {"passivity", "Lemma 1 and Theorem 1 for paper_stability: V(t) − V(0) and ∫uᵀν lie on each other (the integral "
                  "here is the trapezoidal rule on the output samples; summary.json has the one integrated with the "
                  "state), and V(t) decreases to the integrator's tolerance.",
     "Lemma 1 and Theorem 1 for {runs}: V(t) − V(0) against ∫uᵀν (the trapezoidal rule on the output samples; "
     "summary.json has the one integrated with the state), and V(t)."},
    {"torques", "The joint torques τ(t) of (19) for paper_stability: the paper's stability gains command a large "
                "transient (loose end 10).",
     "The joint torques τ(t) of (19) for {runs}."},
    {"image_plane", "The target's path in the virtual image plane c = R(θ) f (7); the image border is drawn when the "
                    "scenario sets camera.image_size.",
     "The target's path in the virtual image plane c = R(θ) f (7) for {runs}; the image border is drawn when the "
     "scenario sets camera.image_size."},
    {"gamma_map", "γ_min(q), the smallest γ with P(q) ⪰ 0 (28), over each certified region, for each gain set and "
                  "loop, with the run's path and the region's worst point. Points without a γ would be grey, points "
                  "left out for |det J_p| < min_det dark grey; the legend counts them.",
     "γ_min(q), the smallest γ with P(q) ⪰ 0 (28), over each certified region of {runs}, for each loop, with the "
     "run's path and the region's worst point. Points without a γ would be grey, points left out for |det J_p| < "
     "min_det dark grey; the legend counts them."},
    {"arm_strobe", "The arm, the wall (x < x0) and the end-effector's path: poses equally spaced along the path, "
                   "for paper_stability and paper_l2_gain_a.",
     "The arm, the wall (x < x0) and the end-effector's path: poses equally spaced along the path, for {runs}."},
    {"arm", "Animation (real time, 25 frames per second): the arm, the wall, the camera's footprint (of a nominal "
            "640 × 480 px image when the scenario sets none) and the target, over paper_stability, then "
            "paper_l2_gain_a.",
     "Animation (real time, 25 frames per second): the arm, the wall, the camera's footprint (of a nominal 640 × 480 "
     "px image when the scenario sets none) and the target, over {runs}."},
};

/// "`a`", "`a` and `b`", "`a`, `b` and `c`".
std::string names_text(const std::vector<std::string>& names) {
  std::string t;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) t += i + 1 == names.size() ? " and " : ", ";
    t += "`" + names[i] + "`";
  }
  return t.empty() ? "the runs of this folder" : t;
}

/// The scenarios a figure draws, in the order of `runs`: those whose folder names one of its data
/// files (gnuplot/NAME__<folder>.dat or NAME__<folder>__*.dat), else those its script names.
std::vector<std::string> figure_scenarios(const std::filesystem::path& dir, const std::string& name,
                                          const std::vector<const RunData*>& runs) {
  const std::filesystem::path gp = dir / "gnuplot";
  std::vector<std::string> found;
  auto add = [&](const std::string& scenario) {
    if (std::find(found.begin(), found.end(), scenario) == found.end()) found.push_back(scenario);
  };
  std::set<std::string> data;
  if (std::filesystem::is_directory(gp)) {
    for (const auto& e : std::filesystem::directory_iterator(gp)) data.insert(e.path().filename().string());
  }
  for (const RunData* r : runs) {
    const std::string stem = name + "__" + plot_detail::safe_file_name(r->folder);
    const auto next = data.lower_bound(stem + "__");
    if (data.count(stem + ".dat") || (next != data.end() && next->rfind(stem + "__", 0) == 0)) add(r->scenario);
  }
  if (!found.empty()) return found;
  const std::string script = slurp(gp / (name + ".gp"));
  for (const RunData* r : runs) {
    // As the script quotes a title: gnuplot's enhanced text escapes '_' as "\\_" in the file.
    std::string escaped;
    for (const char ch : r->folder) escaped += ch == '_' ? std::string("\\\\_") : std::string(1, ch);
    if (script.find("\"" + escaped + "\"") != std::string::npos || script.find("\"" + escaped + ":") != std::string::npos) {
      add(r->scenario);
    }
  }
  return found;
}

std::string caption_of(const Figure& f, const std::vector<std::string>& scenarios) {
  const bool paper = !scenarios.empty() && std::all_of(scenarios.begin(), scenarios.end(), report_detail::paper_scenario);
  if (paper) return f.paper_caption;
  std::string c = f.caption;
  const auto at = c.find("{runs}");
  return c.replace(at, 6, names_text(scenarios));
}

}  // namespace

namespace {

std::vector<std::filesystem::path> write_report_unchecked(const ReportOptions& o) {
  std::vector<RunData> runs;
  std::vector<std::filesystem::path> dirs;
  for (const auto& e : std::filesystem::directory_iterator(o.dir)) {
    if (e.is_directory() && std::filesystem::exists(e.path() / "summary.json")) dirs.push_back(e.path());
  }
  std::sort(dirs.begin(), dirs.end());
  for (const auto& d : dirs) runs.push_back(load_run(d));
  if (runs.empty()) throw std::invalid_argument(o.dir.string() + ": no run folder (with summary.json) in it");

  Sources src;
  std::vector<Block> doc;
  auto heading = [&](int level, const std::string& t) { doc.push_back({Block::heading, level, t, {}, "", ""}); };
  auto para = [&](const std::string& t) { doc.push_back({Block::paragraph, 0, t, {}, "", ""}); };
  auto table = [&](std::vector<std::vector<std::string>> rows) { doc.push_back({Block::table, 0, "", std::move(rows), "", ""}); };

  // The report is about its runs: the title names their scenarios, the paper's labels only its own.
  std::vector<std::string> scenario_names, paper_names;
  for (const RunData& r : runs) {
    if (std::find(scenario_names.begin(), scenario_names.end(), r.scenario) != scenario_names.end()) continue;
    scenario_names.push_back(r.scenario);
    if (report_detail::paper_scenario(r.scenario)) paper_names.push_back(r.scenario);
  }
  const bool any_paper = !paper_names.empty();
  std::string title = "visforce report: ";
  for (std::size_t i = 0; i < scenario_names.size(); ++i) title += (i ? ", " : "") + scenario_names[i];
  heading(1, title);
  report_detail::verdicts_section(o.dir, runs, doc, src);
  heading(2, "The runs");
  para("Passivity-based visual force feedback control of a two-link planar arm with an eye-in-hand camera pushing on "
       "a compliant wall. Every number below is read from the `summary.json` and `certificate.json` files in this "
       "folder (`report_data/report_sources.json` lists where each one comes from); the figures are drawn by "
       "`visforce plot` from the same files, and each one's gnuplot script and data are in `gnuplot/`." +
       (any_paper ? " " + names_text(paper_names) + (paper_names.size() > 1 ? " are" : " is") +
                        " the paper's (Sec. IV); the paper's labels (Fig. 4, Gain A, ...) are theirs alone."
                  : std::string()));
  table({{"run folder", "scenario", "plant", "loop", "target velocity", "visforce version", "status"}});
  for (const RunData& r : runs) {
    const std::string file = r.folder + "/summary.json";
    const std::string loop = report_detail::loop_text(r, file, src);
    doc.back().rows.push_back({"`" + r.folder + "`", "`" + r.scenario + "`", r.plant_name(), loop, r.target_velocity,
                               "`" + r.summary.value("visforce_version", std::string(kVersion)) + "`",
                               r.summary.value("status", "?")});
  }

  // What the paper (for a user's scenario: the theorems) states, and what the runs measure.
  heading(2, any_paper ? "The paper states, visforce measures" : "The theorems state, the runs measure");
  std::vector<std::vector<std::string>> rows = {
      {"quantity", "run folder", any_paper ? "the paper states" : "the theorems state", "visforce measures", "from"}};
  for (const RunData& r : runs) {
    const std::string f = r.folder + "/summary.json";
    const Json& s = r.summary;
    rows.push_back({"final s = (F_ex [N], c_ey [px])", "`" + r.folder + "`", "s → 0",
                    pair(src, s, f, "/final/s"),
                    "`summary.json` final.s"});
    rows.push_back({"final ξ [rad/s]", "`" + r.folder + "`", "ξ → 0",
                    pair(src, s, f, "/final/xi"),
                    "`summary.json` final.xi"});
    if (s.value("w_energy", 0.0) == 0.0) {
      const std::string residual = src.number(s, f, "/passivity_residual", 2);
      const std::string V0 = src.number(s, f, "/V_initial", 4);
      rows.push_back({"V(T) − V(0) − ∫uᵀν (Lemma 1) [J]", "`" + r.folder + "`", "0, eq. (25)",
                      residual + ", with `V_initial` = " + V0,
                      "`summary.json` passivity_residual"});
    } else {
      rows.push_back({"empirical L2 gain √(∫‖z‖²/∫‖w‖²)", "`" + r.folder + "`",
                      r.resolved().contains("sensing")     ? "— (a sampled loop, which the paper does not analyse)"
                      : r.target_velocity == "known" ? "below γ"
                                                     : "— (a loop the paper does not analyse)",
                      src.number(s, f, "/empirical_l2_gain"), "`summary.json` empirical_l2_gain"});
    }
    if (!r.certificate) continue;
    const Json& c = *r.certificate;
    const std::string cf = r.folder + "/certificate.json";
    for (const std::string loop : {"known", "unknown"}) {
      const std::string p = "/loops/" + loop;
      const std::string stated = src.number(c, cf, "/gamma", 4);
      rows.push_back({"certified γ over the run, loop " + loop, "`" + r.folder + "`", "γ = " + stated,
                      src.number(c, cf, p + "/gamma_min_trajectory"), "`certificate.json` gamma_min_trajectory"});
      rows.push_back({"certified γ over the region, loop " + loop, "`" + r.folder + "`", "—",
                      src.number(c, cf, p + "/gamma_min_region"), "`certificate.json` gamma_min_region"});
      rows.push_back({"empirical L2 gain, loop " + loop, "`" + r.folder + "`", "—",
                      src.number(c, cf, p + "/empirical_l2_gain"), "`certificate.json` empirical_l2_gain"});
      const std::string bound = src.number(c, cf, p + "/worst_case_lower_bound");
      const std::string frequency = src.number(c, cf, p + "/worst_case_frequency", 3);
      rows.push_back({"worst-case lower bound on the L2 gain, loop " + loop, "`" + r.folder + "`", "—",
                      bound + (frequency == "—" ? "" : " (at " + frequency + " Hz)"),
                      "`certificate.json` worst_case_lower_bound"});
    }
  }
  table(rows);
  para(std::string("A “—” is a value the file does not hold (e.g. no worst-case search was run, or no γ works over the "
                   "region).") +
       (any_paper ? " The stated γ of the paper could not be recovered from (28) for visforce's arm (loose end 9): the "
                    "table puts what (28) gives for this arm next to it."
                  : " The stated γ is the scenario's analysis.gamma."));

  heading(2, "Figures");
  const std::vector<RunData> sampled = sampled_runs(o.dir);
  std::vector<const RunData*> drawn;
  for (const RunData& r : runs) drawn.push_back(&r);
  for (const RunData& r : sampled) drawn.push_back(&r);
  for (const Figure& f : kFigures) {
    const std::string file = f.file;
    const std::string image = file == "arm" ? "arm.gif" : file + ".png";
    if (!std::filesystem::exists(o.dir / image)) continue;
    const std::string svg = std::filesystem::exists(o.dir / (file + ".svg")) ? file + ".svg" : "";
    doc.push_back({Block::figure, 0, caption_of(f, figure_scenarios(o.dir, file, drawn)), {}, image, svg});
  }

  // On a real camera: the sampled runs of DIR/sampled/ next to the continuous runs of their scenario.
  const bool map = std::filesystem::exists(o.dir / "sampling_map.png");
  const std::vector<std::filesystem::path> margins = margins_folders(o.dir);
  const bool stability_map = std::filesystem::exists(o.dir / "stability_map.png");
  if (!sampled.empty() || map || !margins.empty() || stability_map) {
    heading(2, "On a real camera");
    para("The paper's controller acts continuously on an image known at once. On hardware it runs at a fixed rate "
         "and holds its torque between ticks, and the camera delivers frames at its own rate, each late by its "
         "latency (a scenario's `sensing` section, docs/scenario-format.md). The table gives the "
         "empirical L2 gain √(∫‖z‖²/∫‖w‖²) of the continuous loop and of the sampled ones: without latency the "
         "frame in use is up to one frame period old, with one frame of latency (1/rate) between one and two. A "
         "run that diverged (a joint rate above `sensing.divergence_rate`) stopped with status `failed`; its gain "
         "up to then is not shown.");
    std::set<std::string> scenarios;
    for (const RunData& r : sampled) scenarios.insert(r.scenario);
    for (const std::string& sc : scenarios) {
      // The rows: the continuous loop, then each camera by rate (fastest first) and latency.
      std::vector<std::pair<double, double>> cameras;
      const RunData* first = nullptr;
      for (const RunData& r : sampled) {
        if (r.scenario != sc) continue;
        first = first ? first : &r;
        if (std::find(cameras.begin(), cameras.end(), camera_of(r)) == cameras.end()) cameras.push_back(camera_of(r));
      }
      std::sort(cameras.begin(), cameras.end(), [](const auto& a, const auto& b) {
        return a.first != b.first ? a.first > b.first : a.second < b.second;
      });
      heading(3, "`" + sc + "`");
      para("Controller at " + format_short(first->resolved().at("sensing").value("control_rate", 0.0), 4) +
           " Hz. The sampled runs are in `" + std::string(kSampledFolder) + "/`, the continuous ones beside them.");
      std::vector<std::vector<std::string>> rows = {{"loop", "target velocity known: empirical L2 gain", "status",
                                                     "target velocity unknown: empirical L2 gain", "status", "run folders"}};
      auto cells = [&](std::vector<std::string>& row, const RunData* r, const std::string& file) {
        if (!r) {
          row.push_back("—");
          row.push_back("not run");
          return;
        }
        const std::string status = r->summary.value("status", "?");
        row.push_back(status == "failed" ? "— (diverged)" : src.number(r->summary, file, "/empirical_l2_gain"));
        row.push_back(status);
      };
      auto continuous = [&](const std::string& loop) -> const RunData* {
        for (const RunData& r : runs) {
          if (r.scenario == sc && r.target_velocity == loop && r.plant == RunPlant::analytic &&
              !r.resolved().contains("sensing")) {
            return &r;
          }
        }
        return nullptr;
      };
      {
        std::vector<std::string> row = {"continuous loop"};
        std::string folders;
        for (const std::string loop : {"known", "unknown"}) {
          const RunData* r = continuous(loop);
          cells(row, r, r ? r->folder + "/summary.json" : "");
          if (r) folders += (folders.empty() ? "`" : ", `") + r->folder + "`";
        }
        row.push_back(folders.empty() ? "—" : folders);
        rows.push_back(row);
      }
      for (const auto& cam : cameras) {
        std::vector<std::string> row = {camera_text(cam.first, cam.second)};
        std::string folders;
        for (const std::string loop : {"known", "unknown"}) {
          const RunData* r = nullptr;
          for (const RunData& s : sampled) {
            if (s.scenario == sc && s.target_velocity == loop && camera_of(s) == cam) r = r ? r : &s;
          }
          const std::string file = r ? std::string(kSampledFolder) + "/" + r->folder + "/summary.json" : "";
          cells(row, r, file);
          if (r) folders += (folders.empty() ? "`" : ", `") + r->folder + "`";
        }
        row.push_back(folders.empty() ? "—" : folders);
        rows.push_back(row);
      }
      table(rows);
    }
    if (map) {
      const std::string svg = std::filesystem::exists(o.dir / "sampling_map.svg") ? "sampling_map.svg" : "";
      doc.push_back({Block::figure, 0,
                     "A sweep of the camera (in `make reproduce`, `sweeps/camera_rate_latency.yaml`): the empirical L2 "
                     "gain over the camera's frame rate and latency (log colour scale), for each target velocity mode. Grey cells with a cross "
                     "diverged; the dashed line is a latency of one frame; the continuous loop's gain is marked on "
                     "the colour bar.",
                     {}, "sampling_map.png", svg});
    }
    if (!margins.empty() || stability_map) {
      heading(3, "Stability margins of the sampled loop");
      para("At the equilibrium (the target at rest, s = 0) the sampled loop is a linear periodic system; the "
           "monodromy Φ, its map over one period P of the sampling pattern (the least common multiple of the "
           "controller's and the camera's periods), decides local exponential stability: ρ = max |eig Φ| < 1. "
           "`visforce margins` computes it (in `" + std::string(kMarginsFolder) + "/`), with the delay margin (the "
           "largest latency L such that the loop is stable for every latency in [0, L]) of the camera and of the force "
           "sensor, and the lowest control rate at which it is still stable. A margin that does not exist is given "
           "with the reason `margins` states.");
    }
    if (stability_map) {
      const std::string svg = std::filesystem::exists(o.dir / "stability_map.svg") ? "stability_map.svg" : "";
      doc.push_back({Block::figure, 0,
                     "ρ over the camera's frame rate and latency (colour: blue stable, red unstable, white ρ = 1), with "
                     "the ρ = 1 contour, the operating point, the delay margin on the map's grid (for each rate the "
                     "largest latency of the grid up to which every cell is stable; the exact margin lies between it "
                     "and the next grid latency) and the exact one at the scenario's rate. Where the camera sweep of the "
                     "same scenario was given, each simulated cell of the same target velocity mode is marked: a circle "
                     "converged, a cross diverged. ρ is Φ's over one period P of the sampling pattern, and P differs "
                     "between rates (0.05 s at 20 Hz, 1 s at 19 Hz with a 1 kHz controller): the colours compare "
                     "within a column, the boundary ρ = 1 across them.",
                     {}, "stability_map.png", svg});
    }
    for (const auto& d : margins) {
      const std::string folder = d.filename().string();
      const std::string file = std::string(kMarginsFolder) + "/" + folder + "/margins.json";
      heading(4, "`" + folder + "`");
      table(margins_rows(read_json(d / "margins.json"), file, src));
    }
  }

  report_detail::observer_section(o.dir, doc, src);
  report_detail::vision_section(o.dir, doc, src);

  report_detail::tune_section(o.dir, doc, src);

  // The paper's loose ends are about its experiments: only with one of its scenarios.
  const std::string ends = any_paper ? loose_ends(o.paper_notes) : "";
  if (any_paper) heading(2, "Where the paper is loose, and what visforce does");
  if (!any_paper) {
  } else if (ends.empty()) {
    para("(docs/paper-notes.md was not found; its list of loose ends is not repeated here.)");
  } else {
    para("Quoted from `docs/paper-notes.md`:");
    doc.push_back({Block::markdown, 0, ends, {}, "", ""});
  }

  heading(2, "Parameters of each scenario, defaults included");
  para(any_paper ? "The resolved scenario of each run (`summary.json` resolved_scenario): every key, with the defaults "
                  "visforce fills in where the paper is silent."
                : "The resolved scenario of each run (`summary.json` resolved_scenario): every key, the defaults "
                  "included.");
  for (const RunData& r : runs) {
    heading(3, "`" + r.folder + "`");
    std::vector<std::vector<std::string>> p = {{"key", "value", "given by"}};
    // In the file's own order (the order of the scenario format), not sorted.
    const auto summary = nlohmann::ordered_json::parse(slurp(r.dir / "summary.json"));
    const auto& resolved = summary.at("resolved_scenario");
    const bool l2 = resolved.contains("analysis") && resolved["analysis"].contains("gamma");
    parameter_rows(summary, r.folder + "/summary.json", resolved, "", "/resolved_scenario", l2,
                   report_detail::paper_scenario(r.scenario), src, p);
    table(p);
  }

  heading(2, "Time each step took");
  nlohmann::ordered_json timings = nlohmann::ordered_json::object();
  std::vector<std::vector<std::string>> t = {{"step", "wall-clock time [s]"}};
  {
    std::istringstream is(slurp(o.timings));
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
  }
  const std::filesystem::path data = o.dir / kReportDataFolder;
  std::filesystem::create_directories(data);
  if (!timings.empty()) write_file_atomically(data / "timings.json", timings.dump(2) + "\n");
  const std::string timings_file = std::string(kReportDataFolder) + "/timings.json";
  for (auto it = timings.begin(); it != timings.end(); ++it) {
    t.push_back({"`" + it.key() + "`", src.number(timings, timings_file, "/" + it.key(), 3)});
  }
  if (timings.empty()) {
    para("No timings were recorded (`make reproduce` measures each step and writes them to `report_data/timings.tsv`).");
  } else {
    para("Measured by `make reproduce` around each command (wall-clock, on the machine that made this report).");
    table(t);
  }

  const std::string md = report_detail::render_markdown(doc);
  const std::string html = report_detail::render_html(doc, title);
  write_file_atomically(o.dir / "report.md", md);
  write_file_atomically(o.dir / "report.html", html);
  write_file_atomically(data / "report_sources.json", src.entries().dump(2) + "\n");
  return {o.dir / "report.md", o.dir / "report.html", data / "report_sources.json"};
}

}  // namespace

// The JSON files are read where each value is needed: one of the wrong type is bad input.
std::vector<std::filesystem::path> write_report(const ReportOptions& o) {
  try {
    return write_report_unchecked(o);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(o.dir.string() + ": a JSON file of its folders is not as visforce wrote it: " + e.what());
  }
}

}  // namespace visforce
