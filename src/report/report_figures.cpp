// The report's section "Figures": each figure `visforce plot` drew into DIR, with a caption that
// names the runs it draws (the paper's wording when they are all the paper's).
#include <algorithm>
#include <set>

#include "report/plot_detail.hpp"
#include "report/report_doc.hpp"
#include "visforce/report/report.hpp"

namespace visforce::report_detail {
namespace {

/// A figure the report shows when DIR has it: FILE.png (arm.gif for the animation), with FILE.svg.
struct Figure {
  const char* file;
  const char* paper_caption;  ///< when every run it draws is one of the paper's (none: the other)
  const char* caption;        ///< otherwise; {runs} stands for the scenarios it draws
  bool per_joint = false;     ///< a panel per joint (as many as the arm with the most joints has)
};

const Figure kFigures[] = {
    {"fig4_xi", "Fig. 4 of the paper: ξ(t) = q̇ − u_d (20) for paper_stability. ξ(0) is not 0 (loose end 3): "
                "u_d = K_p J_pᵀ K_Fc s (26) is large while s(0) ≠ 0.",
     "ξ(t) = q̇ − u_d (20) for {runs}.", true},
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
     "The joint torques τ(t) of (19) for {runs}.", true},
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

/// The observer's estimate, when the report has no section "Estimating the target" to show it in.
const Figure kObserverFigure = {
    "observer", nullptr,
    "The estimate against the truth for {runs}: ṗ̂_wo,y against the target's ẏ_wo, and the position error of the "
    "estimate predicted to each sample (log scale)."};

/// The runs a figure draws, in the order of `runs`: those whose folder names one of its data files
/// (gnuplot/NAME__<folder>.dat or NAME__<folder>__*.dat), else those its script names.
std::vector<const RunData*> figure_runs(const std::filesystem::path& dir, const std::string& name,
                                        const std::vector<const RunData*>& runs) {
  const std::filesystem::path gp = dir / "gnuplot";
  std::vector<const RunData*> found;
  auto add = [&](const RunData* r) { found.push_back(r); };
  std::set<std::string> data;
  if (std::filesystem::is_directory(gp)) {
    for (const auto& e : std::filesystem::directory_iterator(gp)) data.insert(e.path().filename().string());
  }
  for (const RunData* r : runs) {
    const std::string stem = name + "__" + plot_detail::safe_file_name(r->folder);
    const auto next = data.lower_bound(stem + "__");
    if (data.count(stem + ".dat") || (next != data.end() && next->rfind(stem + "__", 0) == 0)) add(r);
  }
  if (!found.empty()) return found;
  const std::string script = slurp(gp / (name + ".gp"));
  for (const RunData* r : runs) {
    // As the script quotes a title: gnuplot's enhanced text escapes '_' as "\\_" in the file.
    std::string escaped;
    for (const char ch : r->folder) escaped += ch == '_' ? std::string("\\\\_") : std::string(1, ch);
    if (script.find("\"" + escaped + "\"") != std::string::npos || script.find("\"" + escaped + ":") != std::string::npos) {
      add(r);
    }
  }
  return found;
}

/// The caption of `f` for the `runs` it draws; a URDF arm's are named with their arm.
std::string caption_of(const Figure& f, const std::vector<const RunData*>& runs) {
  const bool paper = !runs.empty() && std::all_of(runs.begin(), runs.end(), [](const RunData* r) { return paper_run(*r); });
  if (paper && f.paper_caption) return f.paper_caption;
  std::vector<std::string> scenarios;
  for (const RunData* r : runs) {
    if (std::find(scenarios.begin(), scenarios.end(), r->scenario) == scenarios.end()) scenarios.push_back(r->scenario);
  }
  std::string c = f.caption;
  const auto at = c.find("{runs}");
  c.replace(at, 6, names_text(scenarios));
  const char* panels = f.per_joint ? ", a panel per joint (as many as the arm with the most joints has)." : ".";
  const auto arms = scenarios_by_arm(runs, true);
  for (const auto& [arm, names] : arms) {
    // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on " " + std::string.
    if (arms.size() == 1 && names.size() == scenarios.size()) {
      c += " On ";
    } else {
      c += " ";
      c += names_text(names);
      c += names.size() > 1 ? " run on " : " runs on ";
    }
    c += arm;
    c += panels;
  }
  return c;
}

}  // namespace

void figures_section(const std::filesystem::path& dir, const std::vector<RunData>& runs,
                     const std::vector<RunData>& sampled, std::vector<Block>& doc) {
  add_heading(doc, 2, "Figures");
  std::vector<const RunData*> drawn;
  for (const RunData& r : runs) drawn.push_back(&r);
  for (const RunData& r : sampled) drawn.push_back(&r);
  auto show = [&](const Figure& f) {
    const std::string file = f.file;
    const std::string image = file == "arm" ? "arm.gif" : file + ".png";
    if (!std::filesystem::exists(dir / image)) return;
    const std::string svg = std::filesystem::exists(dir / (file + ".svg")) ? file + ".svg" : "";
    doc.push_back({Block::figure, 0, caption_of(f, figure_runs(dir, file, drawn)), {}, image, svg});
  };
  for (const Figure& f : kFigures) show(f);
  // `visforce plot` draws the observer's figure for a URDF arm's run of the estimated loop; the section
  // "Estimating the target" shows it with DIR/observer/'s runs, and this one without them. (Only for
  // a URDF arm's: a two-link report is as it was.)
  const auto observed = figure_runs(dir, kObserverFigure.file, drawn);
  if (folders_with(dir / kObserverFolder, "summary.json").empty() &&
      std::any_of(observed.begin(), observed.end(), [](const RunData* r) { return r->urdf_arm; })) {
    show(kObserverFigure);
  }
  // certify writes gamma_map_<loop>.csv for the two-link arm's (q1, q2) grid only.
  const bool urdf_certified = std::any_of(runs.begin(), runs.end(), [](const RunData& r) {
    return r.urdf_arm && r.certificate && !r.gamma_map("known") && !r.gamma_map("unknown");
  });
  if (urdf_certified) {
    add_paragraph(doc, "No map of γ_min(q) is drawn for a URDF arm: its certified region is a seeded sample of an "
                       "n-dimensional box (`certificate.json` region), not a grid over (q1, q2), and `visforce "
                       "certify` writes no gamma_map_<loop>.csv for it; the table above gives its γ over the run and "
                       "over the sample.");
  }
}

}  // namespace visforce::report_detail
