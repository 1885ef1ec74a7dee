#include "visforce/io/chain_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "core/format.hpp"
#include "io/run_figures.hpp"
#include "visforce/io/output.hpp"
#include "visforce/io/scenario_file.hpp"
#include "visforce/version.hpp"

namespace visforce {
namespace {

nlohmann::ordered_json list(const Eigen::VectorXd& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

nlohmann::ordered_json list(const Vec2& v) { return {v[0], v[1]}; }

}  // namespace

std::vector<std::string> chain_trajectory_columns(int n, bool sampled, bool estimated) {
  std::vector<std::string> c{"t"};
  io_detail::joint_columns(c, "q", n);
  io_detail::joint_columns(c, "dq", n);
  for (const char* name : {"x", "y", "theta", "xo", "yo", "Fx", "Fy", "fx", "fy", "cx", "cy", "s1", "s2"}) c.push_back(name);
  io_detail::joint_columns(c, "xi", n);
  io_detail::joint_columns(c, "ud", n);
  io_detail::joint_columns(c, "tau", n);
  for (const char* name : {"V", "uv", "z", "xc", "yc"}) c.push_back(name);
  if (sampled) {
    for (const char* name : {"s1_used", "s2_used", "frame_age"}) c.push_back(name);
  }
  if (estimated) {
    for (const char* name : {"xo_hat", "yo_hat", "vxo_hat", "vyo_hat"}) c.push_back(name);
  }
  return c;
}

std::string chain_trajectory_csv(const ChainSimulationResult& r, int n) {
  std::string out;
  const bool sampled = r.sensing.has_value(), estimated = r.observer.has_value();
  const std::vector<std::string> columns = chain_trajectory_columns(n, sampled, estimated);
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  out += '\n';
  std::vector<double> row;
  row.reserve(columns.size());
  for (const ChainSample& s : r.samples) {
    chain_trajectory_row(s, row, sampled, estimated);
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) out += ',';
      append_exact(out, row[i]);
    }
    out += '\n';
  }
  return out;
}

void chain_trajectory_row(const ChainSample& s, std::vector<double>& row, bool sampled, bool estimated) {
  row.clear();
  const auto joints = [&](const Eigen::VectorXd& v) { row.insert(row.end(), v.data(), v.data() + v.size()); };
  row.push_back(s.t);
  joints(s.q);
  joints(s.dq);
  for (double v : {s.p_tool[0], s.p_tool[1], s.theta, s.p_wo[0], s.p_wo[1], s.F[0], s.F[1], s.f[0], s.f[1], s.c[0],
                   s.c[1], s.s[0], s.s[1]}) {
    row.push_back(v);
  }
  joints(s.xi);
  joints(s.u_d);
  joints(s.tau);
  for (double v : {s.V, s.uv, s.z_norm, s.p_cam[0], s.p_cam[1]}) row.push_back(v);
  if (sampled) {
    for (double v : {s.s_used[0], s.s_used[1], s.frame_age}) row.push_back(v);
  }
  if (estimated) {
    for (double v : {s.p_wo_hat[0], s.p_wo_hat[1], s.dp_wo_hat[0], s.dp_wo_hat[1]}) row.push_back(v);
  }
  for (double& v : row) v += 0.0;  // −0 as 0, as the two-link trajectory.csv prints it
}

nlohmann::ordered_json chain_run_summary(const Scenario& sc, const ChainClosedLoop& loop, const ChainSimulationResult& r) {
  using J = nlohmann::ordered_json;
  const int n = loop.dof();
  J j;
  io_detail::put_arm_run_head(j, sc.name, to_string(r.status), kVersion, loop.plant_arm().model());

  ChainLoopWorkspace w = loop.make_workspace();
  ChainSample fin;
  loop.evaluate(r.final_time, r.final_state, w, fin);
  j["final"] = {{"t", r.final_time}, {"q", list(fin.q)}, {"s", list(fin.s)}, {"xi", list(fin.xi)}};

  double max_dq = 0, max_tau = 0, min_m = INFINITY, min_Fx = INFINITY, max_rise = 0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    const ChainSample& s = r.samples[k];
    max_dq = std::max(max_dq, s.dq.cwiseAbs().maxCoeff());
    max_tau = std::max(max_tau, s.tau.cwiseAbs().maxCoeff());
    min_m = std::min(min_m, s.manipulability);
    min_Fx = std::min(min_Fx, s.F[0]);
    if (k) max_rise = std::max(max_rise, s.V - r.samples[k - 1].V);
  }
  const auto integral = [&](int k) { return r.final_state[static_cast<std::size_t>(2 * n + k)]; };
  io_detail::put_run_figures(j, {r.samples.empty(), max_dq, max_tau, "min_manipulability", min_m, min_Fx,
                                 r.samples.empty() ? fin.V : r.samples.front().V, fin.V, max_rise, integral(0),
                                 integral(1), integral(2), r.samples.size(), r.steps, r.rhs_evaluations});
  if (r.sensing) j["sensing"] = io_detail::sensing_summary(sc, *r.sensing);
  if (r.observer) j["observer"] = observer_summary(*r.observer);
  J events = J::array();
  for (const Event& e : r.events) events.push_back({{"t", e.t}, {"kind", to_string(e.kind)}, {"detail", e.detail}});
  j["events"] = events;
  j["resolved_scenario"] = scenario_to_json(sc);
  return j;
}

namespace {

nlohmann::ordered_json opt(const std::optional<double>& v) { return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(); }

void scan_json(const ChainScan& s, const std::optional<double>& gamma, const std::string& suffix,
               nlohmann::ordered_json& j) {
  using J = nlohmann::ordered_json;
  j["gamma_min_" + suffix] = opt(s.gamma_min());
  j["gamma_min_certifiable_" + suffix] = opt(s.gamma_min_certifiable);
  j["gamma_worst_q_" + suffix] = s.gamma_min_certifiable ? list(s.gamma_worst_q) : J();
  j["P_min_eig_" + suffix] = opt(s.P_min_eig);
  j["P_min_q_" + suffix] = s.P_min_eig ? list(s.P_min_q) : J();
  j["holds_" + suffix] = gamma ? J(s.holds()) : J();
  j["min_manipulability_" + suffix] = s.min_manipulability;
  j[suffix + "_points_used"] = s.used;
  j[suffix + "_points_excluded"] = s.excluded;
  j[suffix + "_points_not_certifiable"] = s.not_certifiable;
}

nlohmann::ordered_json loop_json(const ChainLoopCertificate& c, const std::optional<double>& gamma) {
  using J = nlohmann::ordered_json;
  J j;
  j["run_status"] = to_string(c.run_status);
  j["K_positive_definite"] = c.K_min_eig > 0;
  scan_json(c.trajectory, gamma, "trajectory", j);
  scan_json(c.region, gamma, "region", j);
  j["empirical_l2_gain"] = opt(c.empirical_l2_gain);
  j["z_energy"] = c.z_energy;
  j["w_energy"] = c.w_energy;
  j["V_initial"] = c.V_initial;
  // (32): ∫‖z‖² ≤ γ² ∫‖w‖² + 2 V(x(0)), at the scenario's γ or else the sample's certified γ.
  if (const std::optional<double> g = gamma ? gamma : c.region.gamma_min()) {
    const double rhs = (*g) * (*g) * c.w_energy + 2.0 * c.V_initial;
    j["inequality_32"] = {{"gamma", *g}, {"lhs", c.z_energy}, {"rhs", rhs}, {"holds", c.z_energy <= rhs}};
  } else {
    j["inequality_32"] = J();
  }
  // The worst-case search, as the two-link certificate.json gives it.
  const WorstCaseResult& w = c.worst_case;
  const bool searched = !w.probes.empty();
  j["worst_case_lower_bound"] = searched ? J(w.lower_bound) : J();
  j["worst_case_frequency"] = searched ? J(w.frequency) : J();
  j["worst_case_channel"] = searched ? J(w.channel) : J();
  j["band"] = searched ? J::array({w.lower_bound, opt(c.region.gamma_min())}) : J();
  J probes = J::array();
  for (const WorstCaseProbe& p : w.probes) {
    probes.push_back({{"frequency", p.frequency}, {"channel", p.channel}, {"gain", p.gain},
                      {"status", to_string(p.status)}});
  }
  j["worst_case_probes"] = probes;
  return j;
}

// The estimated loop's certificate, with the two-link certificate.json's `estimated` keys (lists of n
// for the configurations).
nlohmann::ordered_json estimated_json(const ChainEstimatedCertificate& c) {
  using J = nlohmann::ordered_json;
  J j;
  j["certificate"] = "the continuous loop with the estimation error e_v,y as an input; not the sampled loop";
  j["not_covered"] = c.not_covered;
  j["gamma_w"] = opt(c.gamma_w);
  j["gamma_w_source"] = c.gamma_w_given ? "given" : "1.01 x the known loop's gamma_min_region";
  j["gamma_e_region"] = opt(c.region.gamma_e());
  j["gamma_e_certifiable_region"] = opt(c.region.gamma_e_certifiable);
  j["worst_q_region"] = c.region.worst_uncertifiable_q ? list(*c.region.worst_uncertifiable_q)
                        : c.region.gamma_e_certifiable ? list(c.region.gamma_e_worst_q)
                                                       : J();
  j["region_points_used"] = c.region.used;
  j["region_points_excluded"] = c.region.excluded;
  j["region_points_not_certifiable"] = c.region.not_certifiable;
  j["gamma_e_trajectory"] = opt(c.trajectory.gamma_e());
  j["trajectory_points_not_certifiable"] = c.trajectory.not_certifiable;
  j["run_status"] = to_string(c.run_status);
  j["empirical_l2_gain"] = opt(c.empirical_l2_gain);
  j["z_energy"] = c.z_energy;
  j["w_energy"] = c.w_energy;
  j["e_energy"] = c.e_energy;
  j["velocity_error_energy"] = c.velocity_error_energy;
  j["V_initial"] = c.V_initial;
  j["V_final"] = c.V_final;
  // ∫‖z‖² ≤ 2(V(0) − V(T)) + γ_w² ∫‖w‖² + γ_e² ∫e_v,y² at the region's γ_e; covers_run: P(γ_w, γ_e) ⪰ 0
  // at every output sample of the run too (P grows with γ_e), none of them excluded.
  const std::optional<double> ge = c.region.gamma_e();
  if (c.gamma_w && ge) {
    const double storage = 2.0 * (c.V_initial - c.V_final), w_term = (*c.gamma_w) * (*c.gamma_w) * c.w_energy,
                 e_term = (*ge) * (*ge) * c.e_energy, rhs = storage + w_term + e_term;
    const auto t = c.trajectory.gamma_e();
    j["bound"] = {{"gamma_w", *c.gamma_w}, {"gamma_e", *ge}, {"lhs", c.z_energy},
                  {"storage_term", storage}, {"w_term", w_term}, {"e_term", e_term},
                  {"rhs", rhs}, {"rhs_without_V_final", 2.0 * c.V_initial + w_term + e_term},
                  {"holds", c.z_energy <= rhs}, {"covers_run", t && *t <= *ge && c.trajectory.excluded == 0}};
  } else {
    j["bound"] = J();
  }
  return j;
}

std::string short_number(const std::optional<double>& v) { return v ? format_short(*v, 4) : "none"; }

}  // namespace

nlohmann::ordered_json chain_certificate_json(const ChainCertificate& c) {
  using J = nlohmann::ordered_json;
  J j;
  j["scenario"] = c.scenario;
  j["gamma"] = opt(c.gamma);
  J box = J::array();
  for (Eigen::Index i = 0; i < c.region_lower.size(); ++i) box.push_back({c.region_lower[i], c.region_upper[i]});
  j["region"] = {{"kind", "seeded uniform sample of the box analysis.region.joints"},
                 {"joints", box},
                 {"samples", c.region_samples},
                 {"seed", c.region_seed},
                 {"min_manipulability", c.min_manipulability}};
  j["loops"] = {{"known", loop_json(c.known, c.gamma)}, {"unknown", loop_json(c.unknown, c.gamma)}};
  if (c.estimated) j["estimated"] = estimated_json(*c.estimated);
  J not_covered = J::array();
  if (c.known.worst_case.probes.empty()) not_covered.push_back("the worst-case search (analysis.worst_case)");
  not_covered.push_back("a proof over the box: its configurations are sampled, not gridded or bounded");
  j["not_covered"] = not_covered;
  return j;
}

std::string chain_certificate_table(const ChainCertificate& c) {
  std::string out = "loop      gamma_min (run)  gamma_min (sample of " + std::to_string(c.region_samples) +
                    ")  measured L2 gain\n";
  for (const ChainLoopCertificate* l : {&c.known, &c.unknown}) {
    char line[160];
    std::snprintf(line, sizeof line, "%-9s %-16s %-22s %s\n", to_string(l->loop), short_number(l->trajectory.gamma_min()).c_str(),
                  short_number(l->region.gamma_min()).c_str(), short_number(l->empirical_l2_gain).c_str());
    out += line;
  }
  if (c.estimated && c.estimated->gamma_w) {
    const ChainEstimatedCertificate& e = *c.estimated;
    out += "estimated (continuous, image: frame): gamma_w " + short_number(e.gamma_w) + ", gamma_e " +
           short_number(e.region.gamma_e()) + " (sample), " + short_number(e.trajectory.gamma_e()) + " (run)\n";
  }
  return out;
}

}  // namespace visforce
