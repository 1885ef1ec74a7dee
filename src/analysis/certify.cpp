#include "visforce/analysis/certify.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "core/format.hpp"
#include "visforce/core/storage.hpp"

namespace visforce {
namespace {

using J = nlohmann::ordered_json;

LoopCertificate certify_loop(const Scenario& base, TargetVelocity loop, bool worst_case) {
  Scenario sc = base;
  sc.controller.target_velocity = loop;
  LoopCertificate c;
  c.loop = loop;
  const ClosedLoop closed = make_closed_loop(sc);
  const SimulationResult run = simulate(closed, initial_state(sc), sc.simulation);
  c.run_status = run.status;
  c.z_energy = run.final_state[kZEnergy];
  c.w_energy = run.final_state[kWEnergy];
  c.V_initial = run.samples.empty() ? 0.0 : run.samples.front().V;
  if (c.w_energy > 0) c.empirical_l2_gain = std::sqrt(c.z_energy / c.w_energy);
  c.K_min_eig = gain_matrix(sc.controller.K_xi, sc.controller.K_p).diagonal().minCoeff();

  const DissipationModel m = DissipationModel::from(sc.controller, sc.weights, loop);
  const TwoLinkArm& arm = closed.controller().arm();
  std::vector<Vec2> qs;
  qs.reserve(run.samples.size());
  for (const LoopSample& s : run.samples) qs.push_back(s.q);
  c.trajectory = scan_configurations(m, arm, qs, sc.region.min_det, sc.gamma);
  c.region = scan_region(m, arm, sc.region, sc.gamma);
  if (worst_case) c.worst_case = worst_case_search(sc, loop, sc.worst_case);
  return c;
}

J opt(const std::optional<double>& v) { return v ? J(*v) : J(); }
J vec(const Vec2& q) { return {q[0], q[1]}; }

J scan_json(const ConfigurationScan& s, const std::optional<double>& gamma, const std::string& suffix, J& j) {
  j["gamma_min_" + suffix] = opt(s.gamma_min());
  j["gamma_min_certifiable_" + suffix] = opt(s.gamma_min_certifiable);
  j["P_min_eig_" + suffix] = opt(s.P_min_eig);
  j["P_min_q_" + suffix] = s.P_min_eig ? vec(s.P_min_q) : J();
  j["holds_" + suffix] = gamma ? J(s.holds()) : J();
  j["min_abs_det_J_" + suffix] = s.min_abs_det_J;
  return j;
}

J loop_json(const LoopCertificate& c, const std::optional<double>& gamma) {
  J j;
  j["run_status"] = to_string(c.run_status);
  j["K_positive_definite"] = c.K_min_eig > 0;
  scan_json(c.trajectory, gamma, "trajectory", j);
  j["gamma_worst_q_trajectory"] = c.trajectory.gamma_min_certifiable ? vec(c.trajectory.gamma_worst_q) : J();
  scan_json(c.region, gamma, "region", j);
  j["worst_q_region"] = c.region.worst_uncertifiable_q ? vec(*c.region.worst_uncertifiable_q)
                        : c.region.gamma_min_certifiable ? vec(c.region.gamma_worst_q)
                                                         : J();
  j["region_points_used"] = c.region.used;
  j["region_points_excluded"] = c.region.excluded;
  j["region_points_not_certifiable"] = c.region.not_certifiable;
  j["trajectory_points_not_certifiable"] = c.trajectory.not_certifiable;
  j["empirical_l2_gain"] = opt(c.empirical_l2_gain);
  j["z_energy"] = c.z_energy;
  j["w_energy"] = c.w_energy;
  j["V_initial"] = c.V_initial;
  // (32): ∫‖z‖² ≤ γ² ∫‖w‖² + 2 V(x(0)), at the scenario's γ or else the region's certified γ.
  const std::optional<double> g = gamma ? gamma : c.region.gamma_min();
  if (g) {
    const double rhs = (*g) * (*g) * c.w_energy + 2.0 * c.V_initial;
    j["inequality_32"] = {{"gamma", *g}, {"lhs", c.z_energy}, {"rhs", rhs}, {"holds", c.z_energy <= rhs}};
  } else {
    j["inequality_32"] = J();
  }
  const bool searched = !c.worst_case.probes.empty();
  j["worst_case_lower_bound"] = searched ? J(c.worst_case.lower_bound) : J();
  j["worst_case_frequency"] = searched ? J(c.worst_case.frequency) : J();
  j["worst_case_channel"] = searched ? J(c.worst_case.channel) : J();
  j["band"] = searched ? J::array({c.worst_case.lower_bound, opt(c.region.gamma_min())}) : J();
  J probes = J::array();
  for (const WorstCaseProbe& p : c.worst_case.probes) {
    probes.push_back({{"frequency", p.frequency}, {"channel", p.channel}, {"gain", p.gain},
                      {"status", to_string(p.status)}});
  }
  j["worst_case_probes"] = probes;
  return j;
}

std::string num(const std::optional<double>& v) { return v ? format_short(*v, 4) : "none"; }
std::string q_str(const Vec2& q) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "(%.3f, %.3f)", q[0], q[1]);
  return buf;
}
std::string verdict(const ConfigurationScan& s, const std::optional<double>& gamma) {
  if (!gamma) return "-";
  return s.holds() ? "yes" : "NO";
}

}  // namespace

Certificate certify(const Scenario& sc, bool worst_case) {
  require_analytic_plant(sc, "certify");
  Certificate c;
  c.scenario = sc.name;
  c.gamma = sc.gamma;
  c.known = certify_loop(sc, TargetVelocity::known, worst_case);
  c.unknown = certify_loop(sc, TargetVelocity::unknown, worst_case);
  return c;
}

nlohmann::ordered_json certificate_json(const Certificate& c) {
  J j;
  j["scenario"] = c.scenario;
  j["gamma"] = opt(c.gamma);
  j["loops"] = {{"known", loop_json(c.known, c.gamma)}, {"unknown", loop_json(c.unknown, c.gamma)}};
  return j;
}

std::string certificate_table(const Certificate& c) {
  std::ostringstream os;
  char line[256];
  auto row = [&](const char* label, const std::string& a, const std::string& b) {
    std::snprintf(line, sizeof line, "  %-34s %-22s %-22s\n", label, a.c_str(), b.c_str());
    os << line;
  };
  os << c.scenario << ": gamma = " << num(c.gamma) << "\n";
  row("", "known (paper, (21))", "unknown (implementable)");
  const LoopCertificate& k = c.known;
  const LoopCertificate& u = c.unknown;
  row("min |det J_p| run / region", num(k.trajectory.min_abs_det_J) + " / " + num(k.region.min_abs_det_J),
      num(u.trajectory.min_abs_det_J) + " / " + num(u.region.min_abs_det_J));
  row("gamma_min along the run", num(k.trajectory.gamma_min()), num(u.trajectory.gamma_min()));
  row("gamma_min over the region", num(k.region.gamma_min()), num(u.region.gamma_min()));
  auto worst = [](const ConfigurationScan& s) {
    if (s.worst_uncertifiable_q) return "no gamma at " + q_str(*s.worst_uncertifiable_q);
    return s.gamma_min_certifiable ? "worst at " + q_str(s.gamma_worst_q) : std::string("-");
  };
  row("  region verdict", worst(k.region), worst(u.region));
  row("  points used / excluded / no gamma",
      std::to_string(k.region.used) + " / " + std::to_string(k.region.excluded) + " / " +
          std::to_string(k.region.not_certifiable),
      std::to_string(u.region.used) + " / " + std::to_string(u.region.excluded) + " / " +
          std::to_string(u.region.not_certifiable));
  if (c.gamma) {
    row("min eig P(gamma) run / region", num(k.trajectory.P_min_eig) + " / " + num(k.region.P_min_eig),
        num(u.trajectory.P_min_eig) + " / " + num(u.region.P_min_eig));
    row("P(gamma) >= 0 run / region", verdict(k.trajectory, c.gamma) + " / " + verdict(k.region, c.gamma),
        verdict(u.trajectory, c.gamma) + " / " + verdict(u.region, c.gamma));
  }
  row("empirical L2 gain of the run", num(k.empirical_l2_gain), num(u.empirical_l2_gain));
  if (!k.worst_case.probes.empty()) {
    auto lb = [](const LoopCertificate& l) {
      return num(l.worst_case.lower_bound) + " (" + l.worst_case.channel + ", " + num(l.worst_case.frequency) + " Hz)";
    };
    row("worst case found (lower bound)", lb(k), lb(u));
    auto band = [](const LoopCertificate& l) {
      return std::string("[") + num(l.worst_case.lower_bound) + ", " + num(l.region.gamma_min()) + "]";
    };
    row("band [lower bound, certified]", band(k), band(u));
  }
  return os.str();
}

}  // namespace visforce
