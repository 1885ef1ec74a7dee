#include "visforce/analysis/certify.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "core/format.hpp"
#include "visforce/core/storage.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace visforce {
namespace {

using J = nlohmann::ordered_json;

LoopCertificate certify_loop(const Scenario& base, TargetVelocity loop, bool worst_case, const ProgressCallback& progress) {
  Scenario sc = base;
  sc.controller.target_velocity = loop;
  sc.controller.image = ImageSource::frame;  // predicted needs the estimated loop's observer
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
  if (worst_case) c.worst_case = worst_case_search(sc, loop, sc.worst_case, progress);
  return c;
}

// The continuous estimated loop (image: frame, ẑ_wo = z_wo) and its two-channel certificate at γ_w.
EstimatedLoopCertificate certify_estimated(const Scenario& base, const LoopCertificate& known,
                                           const CertifyOptions& o) {
  EstimatedLoopCertificate c;
  const Scenario sc = estimated_certificate_run(base, c.not_covered);
  const ClosedLoop closed = make_closed_loop(sc);
  const SimulationResult run = simulate(sc, closed);
  c.run_status = run.status;
  c.z_energy = run.final_state[kZEnergy];
  c.w_energy = run.final_state[kWEnergy];
  if (run.observer) {
    c.e_energy = run.observer->velocity_error_energy_y;
    c.velocity_error_energy = run.observer->velocity_error_energy;
  }
  if (!run.samples.empty()) {
    c.V_initial = run.samples.front().V;
    c.V_final = run.samples.back().V;
  }
  if (c.w_energy > 0) c.empirical_l2_gain = std::sqrt(c.z_energy / c.w_energy);

  c.gamma_w_given = o.gamma_w.has_value();
  if (o.gamma_w) {
    c.gamma_w = o.gamma_w;
  } else if (const auto g = known.region.gamma_min()) {
    c.gamma_w = 1.01 * *g;  // just above the known loop's γ: A' ≻ 0 over the region, γ_e finite
  }
  if (!c.gamma_w) return c;
  const DissipationModel m = DissipationModel::from(sc.controller, sc.weights, TargetVelocity::estimated);
  const TwoLinkArm& arm = closed.controller().arm();
  std::vector<Vec2> qs;
  qs.reserve(run.samples.size());
  for (const LoopSample& s : run.samples) qs.push_back(s.q);
  c.trajectory = scan_two_channel(m, arm, qs, sc.region.min_det, *c.gamma_w);
  c.region = scan_two_channel(m, arm, sc.region, *c.gamma_w);
  return c;
}

J opt(const std::optional<double>& v) { return v ? J(*v) : J(); }
J vec(const Vec2& q) { return {q[0], q[1]}; }

// ∫‖z‖² ≤ 2(V(0) − V(T)) + γ_w² ∫‖w‖² + γ_e² ∫e_v,y², at the region's γ_e; and with V(T) >= 0 dropped.
struct EstimatedBound {
  double gamma_w, gamma_e, storage, w_term, e_term, rhs, rhs_without_V_final;
};
std::optional<EstimatedBound> estimated_bound(const EstimatedLoopCertificate& c) {
  const std::optional<double> ge = c.region.gamma_e();
  if (!c.gamma_w || !ge) return std::nullopt;
  EstimatedBound b{*c.gamma_w, *ge, 2.0 * (c.V_initial - c.V_final), (*c.gamma_w) * (*c.gamma_w) * c.w_energy,
                   (*ge) * (*ge) * c.e_energy, 0, 0};
  b.rhs = b.storage + b.w_term + b.e_term;
  b.rhs_without_V_final = 2.0 * c.V_initial + b.w_term + b.e_term;
  return b;
}

// P(γ_w, γ_e) ⪰ 0 at every output sample of the run at the region's γ_e (P grows with γ_e), so the
// bound is the certificate's for this run and not only for runs inside the region.
bool covers_run(const EstimatedLoopCertificate& c) {
  const auto r = c.region.gamma_e(), t = c.trajectory.gamma_e();
  return r && t && *t <= *r && c.trajectory.excluded == 0;
}

J estimated_json(const EstimatedLoopCertificate& c) {
  J j;
  j["certificate"] = "the continuous loop with the estimation error e_v,y as an input; not the sampled loop";
  j["not_covered"] = c.not_covered;
  j["gamma_w"] = opt(c.gamma_w);
  j["gamma_w_source"] = c.gamma_w_given ? "given" : "1.01 x the known loop's gamma_min_region";
  j["gamma_e_region"] = opt(c.region.gamma_e());
  j["gamma_e_certifiable_region"] = opt(c.region.gamma_e_certifiable);
  j["worst_q_region"] = c.region.worst_uncertifiable_q ? vec(*c.region.worst_uncertifiable_q)
                        : c.region.gamma_e_certifiable ? vec(c.region.gamma_e_worst_q)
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
  if (const auto b = estimated_bound(c)) {
    j["bound"] = {{"gamma_w", b->gamma_w}, {"gamma_e", b->gamma_e}, {"lhs", c.z_energy},
                  {"storage_term", b->storage}, {"w_term", b->w_term}, {"e_term", b->e_term},
                  {"rhs", b->rhs}, {"rhs_without_V_final", b->rhs_without_V_final},
                  {"holds", c.z_energy <= b->rhs}, {"covers_run", covers_run(c)}};
  } else {
    j["bound"] = J();
  }
  return j;
}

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

Certificate certify(const Scenario& sc, const CertifyOptions& o) {
  require_analytic_plant(sc, "certify");
  if (o.gamma_w && !(std::isfinite(*o.gamma_w) && *o.gamma_w > 0)) {
    throw std::invalid_argument("gamma_w = " + format_shortest(*o.gamma_w) + ": must be finite and > 0");
  }
  Certificate c;
  c.scenario = sc.name;
  c.gamma = sc.gamma;
  // One count over both searches: the unknown loop's probes follow the known loop's.
  const std::size_t probes = 3 * worst_case_frequencies(sc.worst_case).size();
  const auto part = [&](std::size_t before) -> ProgressCallback {
    if (!o.progress) return {};
    return [&o, before, probes](const WorkProgress& p) { o.progress(WorkProgress{before + p.done, 2 * probes}); };
  };
  c.known = certify_loop(sc, TargetVelocity::known, o.worst_case, part(0));
  c.unknown = certify_loop(sc, TargetVelocity::unknown, o.worst_case, part(probes));
  if (o.estimated) c.estimated = certify_estimated(sc, c.known, o);
  return c;
}

Certificate certify(const Scenario& sc, bool worst_case) {
  CertifyOptions o;
  o.worst_case = worst_case;
  return certify(sc, o);
}

bool certificate_holds(const Certificate& c) {
  const LoopCertificate& k = c.known;
  if (!(k.K_min_eig > 0)) return false;
  if (c.gamma) return k.trajectory.holds() && k.region.holds();
  return k.trajectory.gamma_min().has_value() && k.region.gamma_min().has_value();
}

nlohmann::ordered_json certificate_json(const Certificate& c) {
  J j;
  j["scenario"] = c.scenario;
  j["gamma"] = opt(c.gamma);
  j["loops"] = {{"known", loop_json(c.known, c.gamma)}, {"unknown", loop_json(c.unknown, c.gamma)}};
  if (c.estimated) j["estimated"] = estimated_json(*c.estimated);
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
  if (!c.estimated) return os.str();
  const EstimatedLoopCertificate& e = *c.estimated;
  auto line2 = [&](const char* label, const std::string& a) {
    std::snprintf(line, sizeof line, "  %-34s %s\n", label, a.c_str());
    os << line;
  };
  os << "  estimated loop: continuous, image: frame, with the estimation error e_v,y as an input\n";
  line2(e.gamma_w_given ? "gamma_w (given)" : "gamma_w (1.01 x known, region)", num(e.gamma_w));
  line2("gamma_e over the region / the run", num(e.region.gamma_e()) + " / " + num(e.trajectory.gamma_e()));
  if (e.region.not_certifiable > 0 && e.region.worst_uncertifiable_q) {
    line2("  region verdict", "no gamma_e at " + std::to_string(e.region.not_certifiable) +
                                   " points, worst " + q_str(*e.region.worst_uncertifiable_q));
  }
  line2("int e_vy^2 (int |e_v|^2) of the run", num(e.e_energy) + " (" + num(e.velocity_error_energy) + ")");
  if (const auto b = estimated_bound(e)) {
    line2("int |z|^2 measured <= bound", num(e.z_energy) + " <= " + num(b->rhs) +
                                             (e.z_energy <= b->rhs ? " (holds)" : " (BROKEN)"));
    line2("  2(V(0)-V(T)) + gw^2 W + ge^2 E", num(b->storage) + " + " + num(b->w_term) + " + " + num(b->e_term));
    line2("  P(gw, ge) >= 0 along the run", covers_run(e) ? "yes" : "NO");
  } else {
    line2("int |z|^2 measured", num(e.z_energy) + " (no bound: no gamma_e over the region)");
  }
  for (const std::string& n : e.not_covered) line2("  not covered", n);
  return os.str();
}

}  // namespace visforce
