// The report's section "In three dimensions" (docs/three-d.md): the verdicts of the theorems' checks
// on each three-dimensional run folder, from its summary.json and (when certify wrote one into it)
// certificate.json, and a table of the runs.
#include <algorithm>
#include <cmath>

#include "core/format.hpp"
#include "report/report_doc.hpp"

namespace visforce::report_detail {
namespace {


// The largest |τ_i| / limit_i over the joints that have a limit, and that joint (1-based; 0: none).
std::pair<double, std::size_t> torque_ratio(const Json& s) {
  const Json tau = s.value("max_abs_tau", Json::array());
  const Json lim = s.value("arm", Json::object()).value("effort_limits", Json::array());
  std::pair<double, std::size_t> worst{0.0, 0};
  for (std::size_t i = 0; i < std::min(tau.size(), lim.size()); ++i) {
    if (!tau[i].is_number() || !lim[i].is_number()) continue;
    const double r = tau[i].get<double>() / lim[i].get<double>();
    if (r > worst.first) worst = {r, i + 1};
  }
  return worst;
}

}  // namespace

void spatial_section(const std::vector<RunData>& runs, std::vector<Block>& doc, Sources& src) {
  if (runs.empty()) return;
  add_heading(doc, 2, "In three dimensions");
  add_paragraph(doc,
                "Runs of the three-dimensional task (docs/three-d.md): the tool presses on a wall of any "
                "orientation, the flange camera keeps the target centred in the virtual image of a camera aligned "
                "with the wall, and the camera's orientation is held, s = (s_F, s_c, e_R) in R⁶.");
  std::string out;
  src.section("three-d");
  for (const RunData& r : runs) {
    const Json& s = r.summary;
    const std::string f = r.folder + "/summary.json";
    // Lemma 1 in three dimensions: V(T) − V(0) = ∫uᵀν + ∫xᵀBw, to 10 rtol of the storage's scale, as
    // the planar verdict (the integrals are the ODE's own).
    const double rtol = r.resolved().value("simulation", Json::object()).value("rtol", 1e-9);
    const double V0 = number_or(s, "V_initial", NAN), supply = number_or(s, "supply_integral", NAN);
    const double tol = 10 * rtol * std::max(std::abs(V0), std::abs(supply));
    const double residual = number_or(s, "passivity_residual", NAN);
    const bool contact = s.value("status", "") == "ok";
    const std::string res = src.number(s, f, "/passivity_residual", 3);
    out += "**Lemma 1** (V(T) − V(0) = ∫uᵀν + ∫xᵀBw), `" + r.folder + "`: " +
           held(contact && std::abs(residual) <= tol) + ": the residual " + res + " J against the tolerance " +
           format_short(tol, 3) + " J (10 rtol · max(V(0), |∫uᵀν|))" +
           (contact ? "" : "; the run broke an assumption (its events), where the storage does not hold") + "\n";
    const auto [ratio, joint] = torque_ratio(s);
    if (joint) {
      const std::string tau = src.number(s, f, "/max_abs_tau/" + std::to_string(joint - 1), 3);
      const std::string lim = src.number(s, f, "/arm/effort_limits/" + std::to_string(joint - 1), 3);
      out += "**Torque limits**, `" + r.folder + "`: " + held(ratio <= 1) + ": the largest |τ| against its limit is " +
             tau + " N m of " + lim + " N m, on joint " + std::to_string(joint) + "\n";
    }
    if (r.certificate) {
      const Json& c = *r.certificate;
      const std::string cf = r.folder + "/certificate.json";
      const bool holds = c.value("holds", false);
      const std::string g = src.number(c, cf, "/gamma", 4);
      const std::string gmin = src.number(c, cf, "/loops/known/gamma_min_run", 4);
      const std::string box = src.number(c, cf, "/loops/known/region_P_min_eig", 3);
      out += "**Theorem 2** (P(γ) ⪰ 0, known loop), `" + r.folder + "`: " + held(holds) + ": γ = " + g +
             " against γ_min " + gmin + " along the run, and the least λ_min(P(γ)) the search of the joint box found " +
             box + " (a search, not a proof: docs/three-d.md)\n";
    }
  }
  src.section("");
  doc.push_back({Block::list, 0, out, {}, "", ""});
  std::vector<std::vector<std::string>> rows = {
      {"run folder", "scenario", "arm", "status", "V(0) [J]", "V(T) [J]", "final s_F [N]", "final s_c [px]",
       "final e_R", "min normal force [N]"}};
  for (const RunData& r : runs) {
    const Json& s = r.summary;
    const std::string f = r.folder + "/summary.json";
    // In the row's order: each number recorded as it is printed.
    const std::string dof = src.number(s, f, "/arm/dof", 2);
    const std::string V0 = src.number(s, f, "/V_initial", 3);
    const std::string VT = src.number(s, f, "/V_final", 3);
    const std::string sF = src.number(s, f, "/final/s/0", 3);
    std::string sc_text = "(" + src.number(s, f, "/final/s/1", 3) + ", " + src.number(s, f, "/final/s/2", 3) + ")";
    std::string eR = "(" + src.number(s, f, "/final/s/3", 3) + ", " + src.number(s, f, "/final/s/4", 3) + ", " +
                     src.number(s, f, "/final/s/5", 3) + ")";
    const std::string Fmin = src.number(s, f, "/min_normal_force", 3);
    rows.push_back({"`" + r.folder + "`", "`" + r.scenario + "`", dof + " joints", s.value("status", "?"), V0, VT, sF,
                    sc_text, eR, Fmin});
  }
  add_table(doc, std::move(rows));
}

}  // namespace visforce::report_detail
