// The report's section "Figures": each figure `visforce plot` drew into DIR, with a caption that
// names the runs it draws (the paper's wording when they are all the paper's).
#include <algorithm>
#include <set>

#include "report/plot_detail.hpp"
#include "report/report_doc.hpp"

namespace visforce::report_detail {
namespace {

/// A figure the report shows when DIR has it: FILE.png (arm.gif for the animation), with FILE.svg.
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

/// The caption of `f` for the `scenarios` it draws.
std::string caption_of(const Figure& f, const std::vector<std::string>& scenarios) {
  const bool paper = !scenarios.empty() && std::all_of(scenarios.begin(), scenarios.end(), paper_scenario);
  if (paper) return f.paper_caption;
  std::string c = f.caption;
  const auto at = c.find("{runs}");
  return c.replace(at, 6, names_text(scenarios));
}

}  // namespace

void figures_section(const std::filesystem::path& dir, const std::vector<RunData>& runs,
                     const std::vector<RunData>& sampled, std::vector<Block>& doc) {
  add_heading(doc, 2, "Figures");
  std::vector<const RunData*> drawn;
  for (const RunData& r : runs) drawn.push_back(&r);
  for (const RunData& r : sampled) drawn.push_back(&r);
  for (const Figure& f : kFigures) {
    const std::string file = f.file;
    const std::string image = file == "arm" ? "arm.gif" : file + ".png";
    if (!std::filesystem::exists(dir / image)) continue;
    const std::string svg = std::filesystem::exists(dir / (file + ".svg")) ? file + ".svg" : "";
    doc.push_back({Block::figure, 0, caption_of(f, figure_scenarios(dir, file, drawn)), {}, image, svg});
  }
}

}  // namespace visforce::report_detail
