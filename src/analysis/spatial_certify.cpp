#include "visforce/analysis/spatial_certify.hpp"

#if VISFORCE_HAS_URDF
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "core/format.hpp"
#include "visforce/core/l2_gain.hpp"
#include "visforce/spatial/spatial_dissipation.hpp"

namespace visforce {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

SpatialScenario with_loop(const SpatialScenario& sc, TargetVelocity loop) {
  SpatialScenario s = sc;
  s.controller.target_velocity = loop;
  s.controller.image = ImageSource::frame;  // the known and unknown loops have no prediction
  return s;
}

// Along the run: Lemma 1's residual and uᵀν, γ_min(q(t)), λ_min(P(q(t); γ)), the energies.
SpatialLoopCertificate along_the_run(const SpatialClosedLoop& loop, const SpatialSimulationResult& r,
                                     const SpatialOutputWeights& weights, const std::optional<double>& gamma) {
  SpatialLoopCertificate c;
  c.loop = loop.controller().parameters().target_velocity;
  c.run_status = r.status;
  c.samples = r.samples.size();
  const SpatialDissipationModel m = SpatialDissipationModel::from(loop.controller(), weights);
  const WallTask& task = loop.controller().task();
  WallTaskData d = task.make_data();
  RobotData robot = task.model().make_data();
  Eigen::MatrixXd M;
  c.gamma_min = 0.0;
  c.P_min_eig = kInfinity;
  c.max_uv = -kInfinity;
  if (r.samples.empty()) return c;
  const SpatialSample& first = r.samples.front();
  c.V_initial = first.V;
  for (const SpatialSample& s : r.samples) {
    c.lemma1_residual = std::max(c.lemma1_residual, std::abs(s.V - c.V_initial - s.uv_integral - s.supply_w_integral));
    c.max_uv = std::max(c.max_uv, s.uv);
    task.evaluate(s.q, s.dq, s.p_o, d);
    M = task.model().mass_matrix(s.q, robot);
    const auto J_tv = d.J_tool.topRows<3>();
    const std::optional<double> g = spatial_gamma_min(m, d.J_y, J_tv, M);
    if (!g) {
      c.gamma_min.reset();
    } else if (c.gamma_min && *g > *c.gamma_min) {
      c.gamma_min = *g;
      c.gamma_min_t = s.t;
      c.gamma_min_q = s.q;
    }
    c.P_min_eig = std::min(c.P_min_eig, smallest_eigenvalue(spatial_theorem2_P(m, d.J_y, J_tv, M, gamma.value_or(kInfinity))));
  }
  if (c.gamma_min && c.gamma_min_q.size() == 0) c.gamma_min_q = first.q;
  const SpatialSample& last = r.samples.back();
  c.z_energy = last.z_energy;
  c.w_energy = last.w_energy;
  c.V_final = last.V;
  if (gamma) c.l2_bound_holds = c.z_energy <= *gamma * *gamma * c.w_energy + 2.0 * (c.V_initial - c.V_final);
  return c;
}

nlohmann::ordered_json vector_json(const Eigen::VectorXd& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

nlohmann::ordered_json number_or_null(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(); }

}  // namespace

bool SpatialLoopCertificate::holds(const std::optional<double>& gamma) const {
  if (run_status != RunStatus::ok || samples == 0 || !gamma_min) return false;
  if (!gamma) return P_min_eig > 0 && region.min_eigenvalue > 0;
  return *gamma_min <= *gamma && P_min_eig >= 0 && !region.found_violation() &&
         l2_bound_holds.value_or(false);
}

SpatialCertificate certify_spatial(const SpatialScenario& sc) {
  SpatialCertificate cert;
  cert.scenario = sc.name;
  cert.gamma = sc.gamma;
  std::array<SpatialSimulationResult, 2> runs;
  std::array<std::optional<SpatialClosedLoop>, 2> loops;
  const std::array<TargetVelocity, 2> kinds{TargetVelocity::known, TargetVelocity::unknown};
  for (std::size_t k = 0; k < 2; ++k) {
    const SpatialScenario s = with_loop(sc, kinds[k]);
    loops[k].emplace(make_spatial_loop(s));
    runs[k] = simulate(s, *loops[k]);
  }
  // The box: the scenario's, or the runs' joint ranges widened, within the URDF's limits.
  const RobotModel& arm = loops[0]->plant().model();
  const int n = arm.dof();
  if (sc.region_lower) {
    cert.region_lower = *sc.region_lower;
    cert.region_upper = *sc.region_upper;
  } else {
    cert.region_lower = Eigen::VectorXd::Constant(n, kInfinity);
    cert.region_upper = Eigen::VectorXd::Constant(n, -kInfinity);
    for (const SpatialSimulationResult& r : runs) {
      for (const SpatialSample& s : r.samples) {
        cert.region_lower = cert.region_lower.cwiseMin(s.q);
        cert.region_upper = cert.region_upper.cwiseMax(s.q);
      }
    }
    if (!cert.region_lower.allFinite()) cert.region_lower = cert.region_upper = sc.q0;
    for (int i = 0; i < n; ++i) {
      const JointLimits& l = arm.limits()[static_cast<std::size_t>(i)];
      cert.region_lower[i] = std::max(cert.region_lower[i] - kSpatialRegionMargin, l.lower);
      cert.region_upper[i] = std::min(cert.region_upper[i] + kSpatialRegionMargin, l.upper);
    }
  }
  cert.search.lower = cert.region_lower;
  cert.search.upper = cert.region_upper;
  cert.search.starts = sc.region_starts;
  for (std::size_t k = 0; k < 2; ++k) {
    SpatialLoopCertificate c = along_the_run(*loops[k], runs[k], sc.weights, sc.gamma);
    const SpatialDissipationModel m = SpatialDissipationModel::from(loops[k]->controller(), sc.weights);
    c.region = search_spatial_region(m, loops[k]->controller().task(), sc.gamma.value_or(kInfinity), cert.search);
    cert.loops[k] = std::move(c);
  }
  return cert;
}

nlohmann::ordered_json spatial_certificate_json(const SpatialCertificate& c) {
  using J = nlohmann::ordered_json;
  J j;
  j["scenario"] = c.scenario;
  j["gamma"] = c.gamma ? J(*c.gamma) : J();
  j["holds"] = c.holds();
  j["region"] = {{"lower", vector_json(c.region_lower)},
                 {"upper", vector_json(c.region_upper)},
                 {"starts", c.search.starts},
                 {"evaluations_per_start", c.search.evaluations_per_start},
                 {"seed", c.search.seed}};
  J loops;
  for (const SpatialLoopCertificate& l : c.loops) {
    J o;
    o["holds"] = l.holds(c.gamma);
    o["run_status"] = to_string(l.run_status);
    o["samples"] = l.samples;
    o["lemma1_residual"] = l.lemma1_residual;
    o["max_uv"] = number_or_null(l.max_uv);
    o["gamma_min_run"] = l.gamma_min ? J(*l.gamma_min) : J();
    o["gamma_min_run_t"] = l.gamma_min ? J(l.gamma_min_t) : J();
    o["gamma_min_run_q"] = l.gamma_min ? vector_json(l.gamma_min_q) : J();
    o["P_min_eig_run"] = number_or_null(l.P_min_eig);
    o["z_energy"] = l.z_energy;
    o["w_energy"] = l.w_energy;
    o["empirical_l2_gain"] = l.w_energy > 0 ? J(std::sqrt(l.z_energy / l.w_energy)) : J();
    o["l2_bound_holds"] = l.l2_bound_holds ? J(*l.l2_bound_holds) : J();
    o["region_P_min_eig"] = number_or_null(l.region.min_eigenvalue);
    o["region_worst_q"] = vector_json(l.region.worst_q);
    o["region_violating_starts"] = l.region.violating_starts;
    o["region_evaluations"] = l.region.evaluations;
    loops[to_string(l.loop)] = o;
  }
  j["loops"] = loops;
  return j;
}

std::string spatial_certificate_table(const SpatialCertificate& c) {
  std::ostringstream os;
  char line[256];
  const auto row = [&](const char* label, const std::string& a, const std::string& b) {
    std::snprintf(line, sizeof line, "  %-42s %-20s %-20s\n", label, a.c_str(), b.c_str());
    os << line;
  };
  const auto num = [](double v) { return std::isfinite(v) ? format_short(v) : std::string("-"); };
  const SpatialLoopCertificate& k = c.loops[0];
  const SpatialLoopCertificate& u = c.loops[1];
  os << c.scenario << ": three-dimensional loop, gamma = " << (c.gamma ? format_short(*c.gamma) : "none") << "\n";
  row("", "known", "unknown");
  row("run", to_string(k.run_status), to_string(u.run_status));
  row("Lemma 1 residual (max over the run)", num(k.lemma1_residual), num(u.lemma1_residual));
  row("max u^T nu (<= 0)", num(k.max_uv), num(u.max_uv));
  row("gamma_min along the run", k.gamma_min ? num(*k.gamma_min) : "none", u.gamma_min ? num(*u.gamma_min) : "none");
  row(c.gamma ? "min eig P(gamma) along the run" : "min eig Q - eps^T eps/2 along the run", num(k.P_min_eig),
      num(u.P_min_eig));
  const auto bound = [](const SpatialLoopCertificate& l) {
    return l.l2_bound_holds ? (*l.l2_bound_holds ? "yes" : "no") : "-";
  };
  row("int|z|^2 <= g^2 int|w|^2 + 2(V(0) - V(T))", bound(k), bound(u));
  row("sqrt(int|z|^2 / int|w|^2)", k.w_energy > 0 ? num(std::sqrt(k.z_energy / k.w_energy)) : "-",
      u.w_energy > 0 ? num(std::sqrt(u.z_energy / u.w_energy)) : "-");
  row(c.gamma ? "min eig P(gamma) found in the box" : "min eig Q - eps^T eps/2 found in the box",
      num(k.region.min_eigenvalue), num(u.region.min_eigenvalue));
  row("holds", k.holds(c.gamma) ? "yes" : "no", u.holds(c.gamma) ? "yes" : "no");
  return os.str();
}

}  // namespace visforce
#endif
