// The verdicts a report opens with: each claim of the paper (and of the sampled loop's analysis) on
// each run it covers, held or failed, with the two numbers it compares. Only what summary.json,
// certificate.json and margins.json already hold is read; the tolerances are computed here.
#include <algorithm>
#include <cmath>

#include "core/format.hpp"
#include "report/report_doc.hpp"
#include "visforce/io/output.hpp"
#include "visforce/report/report.hpp"

namespace visforce::report_detail {
namespace {


/// A tolerance computed by the report (not a file's number): printed, not recorded.
std::string computed(double v) { return format_short(v, 3); }

/// Lemma 1 and Theorem 1 on a continuous run of the analytic model without disturbance (w = 0): with
/// w ≠ 0 the supply ∫uᵀν leaves out the disturbance's, and the MuJoCo plant integrates another model.
void storage_verdicts(const RunData& r, std::string& out, Sources& src) {
  const Json& s = r.summary;
  const std::string f = r.folder + "/summary.json";
  // The integrator's relative tolerance: ∫uᵀν and V are integrated to about 10 rtol of their size
  // (tests/paper/test_lemma1.cpp, test_theorem1.cpp measure it so).
  const double rtol = r.resolved().value("simulation", Json::object()).value("rtol", 1e-9);
  const double V0 = number_or(s, "V_initial", NAN), supply = number_or(s, "supply_integral", NAN);
  // summary.json: passivity_residual = V_final − V_initial − supply_integral.
  const double residual = number_or(s, "passivity_residual", NAN);
  const double tol1 = 10 * rtol * std::max(std::abs(V0), std::abs(supply));
  const std::string res = src.number(s, f, "/passivity_residual", 3);
  out += "**Lemma 1** (eq. (25), V(T) − V(0) = ∫uᵀν), `" + r.folder + "`: " + held(std::abs(residual) <= tol1) +
         ": V(T) − V(0) − ∫uᵀν = " + res + " J against the tolerance " + computed(tol1) +
         " J (10 rtol · max(V(0), |∫uᵀν|); `summary.json` passivity_residual)\n";
  // summary.json: V_max_increase, the largest rise of V between consecutive output samples.
  const double rise = number_or(s, "V_max_increase", NAN);
  const double tol2 = 10 * rtol * std::abs(V0);
  const std::string rise_text = src.number(s, f, "/V_max_increase", 3);
  out += "**Theorem 1** (V non-increasing), `" + r.folder + "`: " + held(rise <= tol2) +
         ": the largest rise of V between samples " + rise_text + " J against the tolerance " + computed(tol2) +
         " J (10 rtol · V(0); `summary.json` V_max_increase)\n";
}

/// Theorem 2 on certify's runs: the measured L2 gain of each loop against the γ certified along it.
void gain_verdicts(const RunData& r, std::string& out, Sources& src) {
  const Json& c = *r.certificate;
  const std::string f = r.folder + "/certificate.json";
  const Json loops = c.value("loops", Json::object());
  for (const char* loop : {"known", "unknown"}) {
    if (!loops.contains(loop)) continue;
    const Json& l = loops[loop];
    // certificate.json: loops.<loop>.gamma_min_trajectory (the least γ with P ⪰ 0 along the run) and
    // loops.<loop>.empirical_l2_gain (√(∫‖z‖²/∫‖w‖²) of certify's run).
    const std::string p = std::string("/loops/") + loop;
    const bool has_gamma = l.contains("gamma_min_trajectory") && l["gamma_min_trajectory"].is_number();
    const bool has_gain = l.contains("empirical_l2_gain") && l["empirical_l2_gain"].is_number();
    const std::string gain = src.number(c, f, p + "/empirical_l2_gain", 4);
    const std::string gamma = src.number(c, f, p + "/gamma_min_trajectory", 4);
    const bool ok = has_gamma && has_gain && l["empirical_l2_gain"].get<double>() <= l["gamma_min_trajectory"].get<double>();
    out += "**Theorem 2** (L2 gain ≤ γ), `" + r.folder + "`, target velocity " + loop + ": " + held(ok) +
           ": the measured L2 gain " + gain + " against the certified γ " + gamma +
           (has_gamma ? "" : " (no γ certifies the run)") +
           " (`certificate.json` loops." + loop + ".empirical_l2_gain, gamma_min_trajectory)\n";
  }
  if (c.contains("estimated") && c["estimated"].contains("bound")) {
    // certificate.json: estimated.bound.lhs (∫‖z‖²) and .rhs (γ_w² ∫‖w‖² + γ_e² ∫e² + the storage term).
    const Json& b = c["estimated"]["bound"];
    const std::string lhs = src.number(c, f, "/estimated/bound/lhs", 4);
    const std::string rhs = src.number(c, f, "/estimated/bound/rhs", 4);
    const bool ok = b.contains("lhs") && b.contains("rhs") && b["lhs"].is_number() && b["rhs"].is_number() &&
                    b["lhs"].get<double>() <= b["rhs"].get<double>();
    out += "**Theorem 2 with the estimation error as an input**, `" + r.folder + "`, target velocity estimated: " +
           held(ok) + ": ∫‖z‖² = " + lhs + " against the bound " + rhs +
           " (`certificate.json` estimated.bound.lhs, rhs)\n";
  }
}

/// The sampled loop at its camera, from one margins folder: ρ < 1, and the latency within the margin.
void margins_verdicts(const std::filesystem::path& d, std::string& out, Sources& src) {
  const Json m = read_json(d / "margins.json");
  const std::string folder = std::string(kMarginsFolder) + "/" + d.filename().string();
  const std::string f = folder + "/margins.json";
  // margins.json: rho, the spectral radius of the monodromy at the scenario's rates and latency.
  const double rho = number_or(m, "rho", NAN);
  const std::string rho_text = src.number(m, f, "/rho", 4);
  out += "**The sampled loop is stable at its camera** (ρ < 1), `" + folder + "`: " + held(rho < 1) + ": ρ = " +
         rho_text + " against 1 (`margins.json` rho)\n";
  // margins.json: camera.latency against camera.delay_margin (null with camera.reason).
  const Json cam = m.value("camera", Json::object());
  const std::string latency = src.number(m, f, "/camera/latency", 3, 1000);
  std::string line = "**The camera's latency is within the delay margin**, `" + folder + "`: ";
  if (cam.contains("delay_margin") && cam["delay_margin"].is_number()) {
    const bool ok = number_or(cam, "latency", NAN) <= cam["delay_margin"].get<double>();
    const std::string margin = src.number(m, f, "/camera/delay_margin", 3, 1000);
    line += std::string(held(ok)) + ": the latency " + latency + " ms against the margin " + margin + " ms";
  } else {
    // No margin: stable up to max_latency (held) or unstable without latency (failed).
    const std::string reason = cam.value("reason", std::string("no reason given"));
    const bool ok = reason.rfind("stable", 0) == 0;
    line += std::string(held(ok)) + ": the latency " + latency + " ms, no margin (`" + reason + "`)";
  }
  out += line + " (`margins.json` camera.latency, camera.delay_margin)\n";
}

}  // namespace

void verdicts_section(const std::filesystem::path& dir, const std::vector<RunData>& runs, std::vector<Block>& doc,
                      Sources& src) {
  src.section("verdicts");
  std::string lines;
  for (const RunData& r : runs) {
    const bool continuous = !r.resolved().contains("sensing");
    if (continuous && r.plant == RunPlant::analytic && number_or(r.summary, "w_energy", 0.0) == 0.0) {
      storage_verdicts(r, lines, src);
    }
    if (r.certificate) gain_verdicts(r, lines, src);
  }
  for (const auto& d : margins_folders(dir)) margins_verdicts(d, lines, src);
  src.section("");
  doc.push_back({Block::heading, 2, "Verdicts", {}, "", ""});
  if (lines.empty()) {
    doc.push_back({Block::paragraph, 0,
                   "No run here is one a claim covers (a continuous run without disturbance, a certificate, or a "
                   "margins folder).",
                   {}, "", ""});
    return;
  }
  lines.pop_back();
  doc.push_back({Block::list, 0, lines, {}, "", ""});
  std::string closing =
      "Each line compares two numbers of the files named (docs/report.md says how). Lemma 1 and Theorem 1 are checked "
      "on the continuous runs of the analytic model without disturbance, Theorem 2 on `visforce certify`'s runs, the "
      "sampled loop's stability and delay margin on `visforce margins`' folders.";
  if (std::any_of(runs.begin(), runs.end(), [](const RunData& r) { return r.urdf_arm; })) {
    closing += " On a URDF arm the claims are the same with the task Jacobian J_y in place of J_p "
               "(docs/planar-chain.md), and its analytic model is the arm's rigid-body model.";
  }
  doc.push_back({Block::paragraph, 0, closing, {}, "", ""});
}

}  // namespace visforce::report_detail
