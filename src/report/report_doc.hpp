#pragma once
// The report as a list of blocks, rendered as Markdown and as HTML (src/report/report_render.cpp).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/format.hpp"
#include "visforce/io/run_data.hpp"

namespace visforce::report_detail {

struct Block {
  enum Kind { heading, paragraph, table, figure, markdown, list } kind = paragraph;
  int level = 2;                              ///< heading
  std::string text;                           ///< heading, paragraph, markdown; figure: the caption; list: one item a line
  std::vector<std::vector<std::string>> rows; ///< table: the header first
  std::string image, alternative;             ///< figure: the file shown and one linked (e.g. the SVG)
};

using Json = nlohmann::json;

/// Every number the report prints from a file, with where it came from, so that a reader (and the
/// test suite) can check it: report_data/report_sources.json.
class Sources {
 public:
  /// `doc`[`pointer`] (times `scale`, e.g. 1000 for s → ms) printed with `format` (printf); "—" and
  /// nothing recorded when it is not a number. A scale other than 1 is recorded beside the entry.
  template <class Doc>
  std::string number(const Doc& doc, const std::string& file, const std::string& pointer, int digits = 4,
                     double scale = 1) {
    const typename Doc::json_pointer p(pointer);
    if (!doc.contains(p) || !doc.at(p).is_number()) return "—";
    std::string text = format_short(doc.at(p).template get<double>() * scale, digits);
    if (text == "-0") text = "0";
    const std::string format = "%." + std::to_string(digits) + "g";
    entries_.push_back({{"text", text}, {"file", file}, {"pointer", pointer}, {"format", format}});
    if (scale != 1) entries_.back()["scale"] = scale;
    if (!section_.empty()) entries_.back()["section"] = section_;
    return text;
  }
  /// "(a, b)" of the pair `doc`[`pointer`], each number in its own statement (recorded in reading
  /// order: the operands of + are not evaluated in a fixed order).
  template <class Doc>
  std::string pair(const Doc& doc, const std::string& file, const std::string& pointer, int digits) {
    return list(doc, file, pointer, 2, digits);
  }
  /// "(a, b, ...)" of the first `count` numbers of the list `doc`[`pointer`] (a URDF arm's per joint),
  /// each recorded in order.
  template <class Doc>
  std::string list(const Doc& doc, const std::string& file, const std::string& pointer, std::size_t count,
                   int digits) {
    std::string out = "(";
    for (std::size_t i = 0; i < count; ++i) {
      if (i) out += ", ";
      out += number(doc, file, pointer + "/" + std::to_string(i), digits);
    }
    return out + ")";
  }
  /// Entries recorded from now on are marked with `section` (e.g. "verdicts": numbers outside the
  /// tables); "" for the tables'.
  void section(std::string name) { section_ = std::move(name); }
  const Json& entries() const { return entries_; }

 private:
  Json entries_ = Json::array();
  std::string section_;
};

/// A verdict's word: "**held**" or "**failed**".
inline const char* held(bool ok) { return ok ? "**held**" : "**failed**"; }
/// j[key] when it is a number, else `fallback`.
inline double number_or(const Json& j, const char* key, double fallback) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

/// Appends a heading, a paragraph or a table to `doc`.
inline void add_heading(std::vector<Block>& doc, int level, std::string text) {
  doc.push_back({Block::heading, level, std::move(text), {}, "", ""});
}
inline void add_paragraph(std::vector<Block>& doc, std::string text) {
  doc.push_back({Block::paragraph, 0, std::move(text), {}, "", ""});
}
inline void add_table(std::vector<Block>& doc, std::vector<std::vector<std::string>> rows) {
  doc.push_back({Block::table, 0, "", std::move(rows), "", ""});
}

/// The bytes of a file, or "" when it cannot be read.
std::string slurp(const std::filesystem::path& path);

/// Whether a scenario is one of the paper's (paper_stability, paper_l2_gain_a, paper_l2_gain_b; their
/// variants keep the name): only these get the paper's labels (Fig. 4, Gain A, ...).
bool paper_scenario(const std::string& name);

/// Whether a run is one of the paper's experiments: a paper scenario on the closed-form two-link arm
/// (a URDF arm's run is not, whatever its scenario's name).
bool paper_run(const RunData& run);

/// The arm of a run, as the report describes it: "the two-link arm", or "the URDF arm `FILE`, N
/// joints" (FILE the name of summary.json's arm.urdf; check_urdf_summary has read it).
std::string arm_text(const RunData& run);
/// The same for a table, N recorded through `src` from `file` (summary.json's arm.dof).
std::string arm_text(const RunData& run, const std::string& file, Sources& src);

/// The arms of `runs` (arm_text), each with the scenarios run on it, in the order of the runs; only
/// the URDF arms' with `urdf_only`.
std::vector<std::pair<std::string, std::vector<std::string>>> scenarios_by_arm(const std::vector<const RunData*>& runs,
                                                                               bool urdf_only);

/// The number of joints of a URDF arm's run (summary.json arm.dof; check_urdf_summary has read it).
std::size_t joint_count(const RunData& run);

/// A URDF arm's summary.json has what the report reads of it: arm.urdf a file name, arm.dof an
/// integer ≥ 2, final.q and final.xi lists of arm.dof numbers, final.s a list of 2. Throws
/// std::invalid_argument naming the file, the key, its value and the rule; does nothing for the
/// two-link arm's run.
void check_urdf_summary(const RunData& run);

/// The loop a run closed, for a table: "continuous", or "sampled: controller N Hz, camera N Hz,
/// latency L ms", with ", target estimated" for the observer's loop; numbers through `src`.
std::string loop_text(const RunData& run, const std::string& file, Sources& src);

/// "`a`", "`a` and `b`", "`a`, `b` and `c`"; "the runs of this folder" for none.
std::string names_text(const std::vector<std::string>& names);

/// The verdicts the report opens with (src/report/report_verdicts.cpp): one line per claim and run,
/// held or failed, with the two numbers it compares. `runs` are DIR's run folders.
void verdicts_section(const std::filesystem::path& dir, const std::vector<RunData>& runs, std::vector<Block>& doc,
                      Sources& src);

/// The section "In three dimensions" (src/report/report_spatial.cpp): the three-dimensional runs'
/// verdicts (Lemma 1, the torque limits, Theorem 2's certificate when certify wrote one into the
/// folder) and a row per run. Nothing for none.
void spatial_section(const std::vector<RunData>& runs, std::vector<Block>& doc, Sources& src);

/// The section "The runs" (src/report/report_runs.cpp): what the report is about and a row per run;
/// `paper_names` are the paper's scenarios among them.
void runs_section(const std::vector<RunData>& runs, const std::vector<std::string>& paper_names,
                  std::vector<Block>& doc, Sources& src);

/// The section "The paper states, visforce measures" (src/report/report_claims.cpp), "The theorems
/// state, the runs measure" without one of the paper's scenarios: each run's claims and measurements.
void claims_section(const std::vector<RunData>& runs, bool any_paper, std::vector<Block>& doc, Sources& src);

/// The section "Figures" (src/report/report_figures.cpp): each figure of DIR with its caption, which
/// names the runs and `sampled` runs it draws.
void figures_section(const std::filesystem::path& dir, const std::vector<RunData>& runs,
                     const std::vector<RunData>& sampled, std::vector<Block>& doc);

/// The subfolders of `parent` that hold `file`, in name order (none when `parent` is not a folder).
std::vector<std::filesystem::path> folders_with(const std::filesystem::path& parent, const char* file);

// The section "On a real camera" (src/report/report_camera.cpp).
/// The sampled runs of a report: DIR/sampled/*/ with a summary.json whose scenario has `sensing`.
std::vector<RunData> sampled_runs(const std::filesystem::path& dir);
/// The folders `visforce margins` wrote into DIR/margins/ (those with margins.json).
std::vector<std::filesystem::path> margins_folders(const std::filesystem::path& dir);
/// The table of one margins.json, every number through `src`; a null margin prints its reason.
std::vector<std::vector<std::string>> margins_rows(const Json& margins, const std::string& file, Sources& src);
/// The camera a sampled run had: (rate [Hz], latency [s]); and its name in a table row.
std::pair<double, double> camera_of(const RunData& run);
std::string camera_text(double rate, double latency);
/// The section itself, when DIR has sampled runs, margins folders or either map: the `sampled` runs
/// beside the continuous `runs` of their scenario, the sampling map, the stability map and margins.
void camera_section(const std::filesystem::path& dir, const std::vector<RunData>& runs,
                    const std::vector<RunData>& sampled, std::vector<Block>& doc, Sources& src);

/// The section "Estimating the target" (src/report/report_observer.cpp), when DIR/observer/ holds runs.
void observer_section(const std::filesystem::path& dir, std::vector<Block>& doc, Sources& src);

/// The section "The rendered camera" (src/report/report_vision.cpp), when DIR/vision/ holds runs.
void vision_section(const std::filesystem::path& dir, std::vector<Block>& doc, Sources& src);

/// The section "Tuning the gains" (src/report/report_tune.cpp), when DIR/tune/ holds what `visforce
/// tune` wrote: each folder's gains, γ, ρ and margins before and after, and the figure tradeoff.
void tune_section(const std::filesystem::path& dir, std::vector<Block>& doc, Sources& src);

/// The section "Where the paper is loose, and what visforce does" (src/report/report_loose_ends.cpp):
/// the loose ends of docs/paper-notes.md (`notes`), quoted.
void loose_ends_section(const std::filesystem::path& notes, std::vector<Block>& doc);

/// The section "Parameters of each scenario, defaults included" (src/report/report_parameters.cpp):
/// each run's resolved scenario, key by key, with who gives each value.
void parameters_section(const std::vector<RunData>& runs, bool any_paper, std::vector<Block>& doc, Sources& src);

/// The section "Time each step took" (src/report/report_timings.cpp): the "step<TAB>seconds" lines of
/// `tsv`, also written to `data`/timings.json when there are any.
void timings_section(const std::filesystem::path& tsv, const std::filesystem::path& data, std::vector<Block>& doc,
                     Sources& src);

std::string render_markdown(const std::vector<Block>& blocks);
std::string render_html(const std::vector<Block>& blocks, const std::string& title);

}  // namespace visforce::report_detail
