// The report's section "The paper states, visforce measures" ("The theorems state, the runs measure"
// for a user's scenario): per run, what the theory claims beside what summary.json and
// certificate.json measure.
#include "report/report_doc.hpp"

namespace visforce::report_detail {
namespace {

using Rows = std::vector<std::vector<std::string>>;

/// The rows of a run's summary.json: the final s and ξ, and the passivity residual of a run without
/// disturbance or else the empirical L2 gain. A URDF arm's run has ξ per joint, and its final q and
/// least manipulability too: the self-motion stops where the start sends it (docs/planar-chain.md).
void summary_rows(const RunData& r, Sources& src, Rows& rows) {
  const std::string f = r.folder + "/summary.json";
  const Json& s = r.summary;
  const std::size_t n = joint_count(r);
  rows.push_back({"final s = (F_ex [N], c_ey [px])", "`" + r.folder + "`", "s → 0", src.pair(s, f, "/final/s", 2),
                  "`summary.json` final.s"});
  if (r.urdf_arm) {
    rows.push_back({"final q [rad], one per joint", "`" + r.folder + "`", "—", src.list(s, f, "/final/q", n, 4),
                    "`summary.json` final.q"});
    rows.push_back({"final ξ [rad/s], one per joint", "`" + r.folder + "`", "ξ → 0", src.list(s, f, "/final/xi", n, 2),
                    "`summary.json` final.xi"});
    rows.push_back({"least manipulability √det(J_y J_yᵀ) along the run [m]", "`" + r.folder + "`", "—",
                    src.number(s, f, "/min_manipulability", 4), "`summary.json` min_manipulability"});
  } else {
    rows.push_back({"final ξ [rad/s]", "`" + r.folder + "`", "ξ → 0", src.pair(s, f, "/final/xi", 2),
                    "`summary.json` final.xi"});
  }
  if (s.value("w_energy", 0.0) == 0.0) {
    const std::string residual = src.number(s, f, "/passivity_residual", 2);
    const std::string V0 = src.number(s, f, "/V_initial", 4);
    rows.push_back({"V(T) − V(0) − ∫uᵀν (Lemma 1) [J]", "`" + r.folder + "`", "0, eq. (25)",
                    residual + ", with `V_initial` = " + V0, "`summary.json` passivity_residual"});
    return;
  }
  rows.push_back({"empirical L2 gain √(∫‖z‖²/∫‖w‖²)", "`" + r.folder + "`",
                  r.resolved().contains("sensing")  ? "— (a sampled loop, which the paper does not analyse)"
                  : r.target_velocity == "known" ? "below γ"
                                                 : "— (a loop the paper does not analyse)",
                  src.number(s, f, "/empirical_l2_gain"), "`summary.json` empirical_l2_gain"});
}

/// The rows of a run's certificate.json, when it has one, for each loop: the certified γ over the run
/// and over the region (a URDF arm's: a seeded sample of its box), the empirical gain and the
/// worst-case lower bound.
void certificate_rows(const RunData& r, Sources& src, Rows& rows) {
  if (!r.certificate) return;
  const Json& c = *r.certificate;
  const std::string cf = r.folder + "/certificate.json";
  const std::string region = r.urdf_arm ? "the region's sample" : "the region";
  for (const std::string loop : {"known", "unknown"}) {
    const std::string p = "/loops/" + loop;
    const std::string stated = src.number(c, cf, "/gamma", 4);
    rows.push_back({"certified γ over the run, loop " + loop, "`" + r.folder + "`", "γ = " + stated,
                    src.number(c, cf, p + "/gamma_min_trajectory"), "`certificate.json` gamma_min_trajectory"});
    rows.push_back({"certified γ over " + region + ", loop " + loop, "`" + r.folder + "`", "—",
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

}  // namespace

void claims_section(const std::vector<RunData>& runs, bool any_paper, std::vector<Block>& doc, Sources& src) {
  add_heading(doc, 2, any_paper ? "The paper states, visforce measures" : "The theorems state, the runs measure");
  std::vector<const RunData*> two_link, urdf;
  for (const RunData& r : runs) (r.urdf_arm ? urdf : two_link).push_back(&r);
  if (!two_link.empty()) {
    Rows rows = {
        {"quantity", "run folder", any_paper ? "the paper states" : "the theorems state", "visforce measures", "from"}};
    for (const RunData* r : two_link) {
      summary_rows(*r, src, rows);
      certificate_rows(*r, src, rows);
    }
    add_table(doc, std::move(rows));
    add_paragraph(doc, std::string("A “—” is a value the file does not hold (e.g. no worst-case search was run, or no "
                                   "γ works over the region).") +
                           (any_paper ? " The stated γ of the paper could not be recovered from (28) for visforce's "
                                        "arm (loose end 9): the table puts what (28) gives for this arm next to it."
                                      : " The stated γ is the scenario's analysis.gamma."));
  }
  if (urdf.empty()) return;
  // The paper's experiments are on its two-link arm: a URDF arm's runs are held against the theorems
  // as docs/planar-chain.md carries them over, in a table of their own.
  const auto arms = scenarios_by_arm(urdf, true);
  if (!two_link.empty()) add_heading(doc, 3, "Runs on a URDF arm: the theorems state, the runs measure");
  std::string intro = "The runs on ";
  for (std::size_t i = 0; i < arms.size(); ++i) intro += (i ? (i + 1 == arms.size() ? " and " : ", ") : "") + arms[i].first;
  intro += " are held against the theorems as docs/planar-chain.md carries them over, with the task Jacobian "
           "J_y = [e_xᵀ J_tool; e_yᵀ J_cam] in place of J_p: Lemma 1 and Theorems 1 and 2 hold on any planar arm "
           "(Theorem 1 where J_y has full row rank), but "
           "the paper's experiments are on its two-link arm, and none of these runs is one of them. q and ξ have one "
           "entry per joint, and the least manipulability √det(J_y J_yᵀ) takes the place of |det J_p|. With more "
           "joints than the task's two, the self-motion stops wherever the start sends it: the theorems state no "
           "final q.";
  add_paragraph(doc, std::move(intro));
  Rows rows = {{"quantity", "run folder", "the theorems state", "visforce measures", "from"}};
  for (const RunData* r : urdf) {
    summary_rows(*r, src, rows);
    certificate_rows(*r, src, rows);
  }
  add_table(doc, std::move(rows));
  add_paragraph(doc, "A “—” is a value the file does not hold, or one the theorems do not state. The stated γ is the "
                     "scenario's analysis.gamma; a URDF arm's region is a seeded sample of the box "
                     "analysis.region.joints (`certificate.json` region), not a grid.");
}

}  // namespace visforce::report_detail
