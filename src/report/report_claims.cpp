// The report's section "The paper states, visforce measures" ("The theorems state, the runs measure"
// for a user's scenario): per run, what the theory claims beside what summary.json and
// certificate.json measure.
#include "report/report_doc.hpp"

namespace visforce::report_detail {
namespace {

using Rows = std::vector<std::vector<std::string>>;

/// The rows of a run's summary.json: the final s and ξ, and the passivity residual of a run without
/// disturbance or else the empirical L2 gain.
void summary_rows(const RunData& r, Sources& src, Rows& rows) {
  const std::string f = r.folder + "/summary.json";
  const Json& s = r.summary;
  rows.push_back({"final s = (F_ex [N], c_ey [px])", "`" + r.folder + "`", "s → 0", src.pair(s, f, "/final/s", 2),
                  "`summary.json` final.s"});
  rows.push_back({"final ξ [rad/s]", "`" + r.folder + "`", "ξ → 0", src.pair(s, f, "/final/xi", 2),
                  "`summary.json` final.xi"});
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
/// and over the region, the empirical gain and the worst-case lower bound.
void certificate_rows(const RunData& r, Sources& src, Rows& rows) {
  if (!r.certificate) return;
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

}  // namespace

void claims_section(const std::vector<RunData>& runs, bool any_paper, std::vector<Block>& doc, Sources& src) {
  add_heading(doc, 2, any_paper ? "The paper states, visforce measures" : "The theorems state, the runs measure");
  Rows rows = {
      {"quantity", "run folder", any_paper ? "the paper states" : "the theorems state", "visforce measures", "from"}};
  for (const RunData& r : runs) {
    summary_rows(r, src, rows);
    certificate_rows(r, src, rows);
  }
  add_table(doc, std::move(rows));
  add_paragraph(doc, std::string("A “—” is a value the file does not hold (e.g. no worst-case search was run, or no γ "
                                 "works over the region).") +
                         (any_paper ? " The stated γ of the paper could not be recovered from (28) for visforce's arm "
                                      "(loose end 9): the table puts what (28) gives for this arm next to it."
                                    : " The stated γ is the scenario's analysis.gamma."));
}

}  // namespace visforce::report_detail
