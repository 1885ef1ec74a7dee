#include "visforce/analysis/tune.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <nlopt.hpp>

#include "analysis/tune_sampled.hpp"
#include "visforce/analysis/certificate.hpp"
#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/analysis/chain_margins.hpp"
#include "visforce/chain/chain_certify.hpp"
#include "visforce/chain/chain_scenario.hpp"
#endif

namespace visforce {
namespace {

using tune_detail::margin_length;

struct Gains {
  Eigen::VectorXd K_xi, K_p;  ///< one entry per joint
  Vec2 K_Fc;
};

// What the search asks of the arm, the closed-form two-link arm's here and a URDF arm's below: the
// scenario with given gains, the region's certificate at them and the sampled loop's linearisation.
struct TwoLinkTuning {
  TwoLinkTuning(const Scenario& scenario, TargetVelocity l) : sc(&scenario), loop(l), arm(scenario.controller.arm) {}
  const Scenario* sc;
  TargetVelocity loop;
  TwoLinkArm arm;

  int dof() const { return 2; }
  Gains given() const { return {Eigen::VectorXd(sc->controller.K_xi), Eigen::VectorXd(sc->controller.K_p), sc->controller.K_Fc}; }
  Scenario with(const Gains& g) const {
    Scenario s = *sc;
    s.controller.K_xi = Vec2(g.K_xi);
    s.controller.K_p = Vec2(g.K_p);
    s.controller.K_Fc = g.K_Fc;
    s.controller.target_velocity = loop;
    return s;
  }
  ConfigurationScan scan(const Gains& g) const {
    ControllerParameters c = sc->controller;
    c.K_xi = Vec2(g.K_xi);
    c.K_p = Vec2(g.K_p);
    c.K_Fc = g.K_Fc;
    return scan_region(DissipationModel::from(c, sc->weights, loop), arm, sc->region, std::nullopt);
  }
  SampledLinearisation linearise(const Gains& g) const { return linearise_sampled_loop(with(g)); }
};

#if VISFORCE_HAS_URDF
// On a URDF arm the region is certify's seeded sample of analysis.region.joints, whose arm terms
// are computed once: only the gains change from one evaluation to the next.
struct ChainTuning {
  ChainTuning(const Scenario& scenario, TargetVelocity l) : sc(&scenario), loop(l) {
    const UrdfArm& u = *scenario.urdf_arm;
    const PlanarChain arm(RobotModel::from_urdf(u.robot));
    terms = chain_configuration_terms(arm, box_samples(u.region_lower, u.region_upper, u.region_samples, kChainRegionSeed),
                                      scenario.region.min_det);
  }
  const Scenario* sc;
  TargetVelocity loop;
  ChainConfigurationTerms terms;

  int dof() const { return sc->urdf_arm->dof; }
  Gains given() const { return {sc->urdf_arm->K_xi, sc->urdf_arm->K_p, sc->controller.K_Fc}; }
  Scenario with(const Gains& g) const {
    Scenario s = *sc;
    s.urdf_arm->K_xi = g.K_xi;
    s.urdf_arm->K_p = g.K_p;
    s.controller.K_Fc = g.K_Fc;
    s.controller.target_velocity = loop;
    return s;
  }
  ChainScan scan(const Gains& g) const {
    return scan_chain_configurations(chain_dissipation_model(with(g), loop), terms, std::nullopt);
  }
  ChainSampledLinearisation linearise(const Gains& g) const { return linearise_chain_sampled_loop(with(g)); }
};
#endif

template <class Tuning>
struct Objective {
  Objective(const Scenario& scenario, const TuneOptions& options)
      : sc(&scenario), o(&options), arm(scenario, options.loop) {}
  const Scenario* sc;
  const TuneOptions* o;
  Tuning arm;
  double max_latency = 0.5;  ///< analysis.margins.max_latency
  /// With sensing, the bound on ρ at the scenario's rates and latency: none (infinity) in the gamma
  /// objective's first pass, ρ < 1 in the delay_margin objective's, analysis.rho_max in a second pass.
  double rho_limit = INFINITY;
  bool strict = false;          ///< ρ < rho_limit (stability itself) rather than ρ <= rho_limit
  double target_latency = 0;    ///< delay_margin's surrogate
  int evaluations = 0;
  std::size_t planned = 0;  ///< for the progress: the evaluations of the searches begun so far, at most
  // Certified points seen, for the trade-off: the gains, γ, ρ and the score the search saw.
  std::vector<TunePoint> seen;
  std::vector<double> seen_score;

  // x: the logarithms of K_ξ's n entries, K_p's n, and K_Fc's two when it is tuned.
  Gains gains(const std::vector<double>& x) const {
    const int n = arm.dof();
    Gains g{Eigen::VectorXd(n), Eigen::VectorXd(n), sc->controller.K_Fc};
    for (int i = 0; i < n; ++i) {
      g.K_xi[i] = std::pow(10.0, x[static_cast<std::size_t>(i)]);
      g.K_p[i] = std::pow(10.0, x[static_cast<std::size_t>(n + i)]);
    }
    if (x.size() == static_cast<std::size_t>(2 * n + 2)) {
      g.K_Fc = Vec2(std::pow(10.0, x[static_cast<std::size_t>(2 * n)]), std::pow(10.0, x[static_cast<std::size_t>(2 * n + 1)]));
    }
    return g;
  }

  auto scan(const Gains& g) const { return arm.scan(g); }

  double rho(const Gains& g) const { return monodromy(arm.linearise(g), *sc->sensing).rho; }

  Margin margin(const Gains& g) const { return camera_delay_margin(arm.linearise(g), *sc->sensing, max_latency); }

  bool within(double rho) const { return strict ? rho < rho_limit : rho <= rho_limit; }

  void record(const Gains& g, double gamma, double rho, double score) {
    TunePoint p;
    p.K_xi = g.K_xi;
    p.K_p = g.K_p;
    p.K_Fc = g.K_Fc;
    p.gamma = gamma;
    p.rho = rho;
    seen.push_back(p);
    seen_score.push_back(score);
  }

  // Minimised. Infeasible points get penalties above every feasible value, ordered so that the
  // search is led back: not certifiable (1e6..2e6, by the share of such configurations) above
  // ρ over its bound at the operating point (1e5..1e6, by ln ρ) above γ over analysis.gamma (1e4..).
  double operator()(const std::vector<double>& x) {
    ++evaluations;
    if (o->progress) o->progress(WorkProgress{static_cast<std::size_t>(evaluations), std::max(planned, static_cast<std::size_t>(evaluations))});
    const Gains g = gains(x);
    const auto s = scan(g);
    const auto gamma = s.gamma_min();
    if (!gamma) {
      const double share = s.used ? static_cast<double>(s.not_certifiable) / static_cast<double>(s.used) : 1.0;
      return 1e6 * (1.0 + share);
    }
    if (o->objective == TuneObjective::gamma) {
      if (!sc->sensing) return *gamma;
      // Recorded for the trade-off in both passes; only the second bounds ρ.
      const double r = rho(g);
      record(g, *gamma, r, r);
      if (!within(r)) return 1e5 * (1.0 + std::clamp(std::log(r / rho_limit), 0.0, 9.0));
      return *gamma;
    }
    if (*gamma > *sc->gamma) return 1e4 * (1.0 + (*gamma - *sc->gamma) / *sc->gamma);
    const auto lin = arm.linearise(g);
    const double r = monodromy(lin, *sc->sensing).rho;
    const double w = tune_detail::worst_log_rho(lin, *sc->sensing, target_latency);
    record(g, *gamma, r, w);
    // Over the bound where the scenario runs: never an answer, whatever its margin elsewhere.
    return within(r) ? w : w + 100.0;
  }
};

template <class Tuning>
double call(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  return (*static_cast<Objective<Tuning>*>(data))(x);
}

void check_bounds(const std::array<double, 2>& b, const char* name) {
  if (!(std::isfinite(b[0]) && std::isfinite(b[1]) && b[0] > 0 && b[0] <= b[1])) {
    throw std::invalid_argument(std::string("--bounds ") + name + " = [" + std::to_string(b[0]) + ", " +
                                std::to_string(b[1]) + "]: must satisfy 0 < lo <= hi");
  }
}

void check_inputs(const Scenario& sc, const TuneOptions& o) {
  // The scenario reader refuses it too; a Scenario built in code comes here unchecked.
  if (sc.rho_max && !(*sc.rho_max > 0 && *sc.rho_max < 1)) {
    throw std::invalid_argument("analysis.rho_max = " + std::to_string(*sc.rho_max) + ": must be in (0, 1)");
  }
  if (o.loop == TargetVelocity::estimated) {
    // Its certificate has two weights (two_channel.hpp); one γ to minimise would be B_w's, the known loop's.
    throw std::invalid_argument("--loop = estimated: tune minimises one gamma, the estimated loop's certificate has "
                                "two (gamma_w, gamma_e: visforce certify); must be known or unknown");
  }
  check_bounds(o.K_xi_bounds, "K_xi");
  check_bounds(o.K_p_bounds, "K_p");
  if (o.tune_K_Fc) check_bounds(o.K_Fc_bounds, "K_Fc");
  if (o.objective != TuneObjective::delay_margin) return;
  if (!sc.sensing) {
    throw std::invalid_argument(
        "sensing: missing: --objective delay_margin maximises the sampled loop's camera delay margin (add a sensing section)");
  }
  if (!sc.gamma) {
    throw std::invalid_argument("analysis.gamma: missing: --objective delay_margin keeps the certified gamma at most analysis.gamma");
  }
  const double max_latency = sc.margins.value_or(MarginsOptions{}).max_latency;
  if (!(std::isfinite(o.target_latency) && o.target_latency > 0 && o.target_latency <= max_latency)) {
    throw std::invalid_argument("--target-latency = " + std::to_string(o.target_latency) +
                                ": must lie in (0, analysis.margins.max_latency = " + std::to_string(max_latency) + "]");
  }
}

template <class Tuning>
TuneResult tune_on(const Scenario& sc, const TuneOptions& o) {
  Objective<Tuning> f(sc, o);
  f.max_latency = sc.margins.value_or(MarginsOptions{}).max_latency;
  f.target_latency = o.target_latency;
  const bool sampled = sc.sensing.has_value();
  TuneResult r;
  r.objective = o.objective;
  r.rho_max = sc.rho_max.value_or(kDefaultRhoMax);
  const Gains before = f.arm.given();
  r.K_xi_before = before.K_xi;
  r.K_p_before = before.K_p;
  r.K_Fc_before = before.K_Fc;
  r.gamma_before = f.scan(before).gamma_min();
  if (sampled) {
    r.rho_before = f.rho(before);
    r.margin_before = f.margin(before);
  }

  // Gains span decades: search their logarithms.
  const auto joints = static_cast<std::size_t>(f.arm.dof());
  std::vector<double> lo(joints, std::log10(o.K_xi_bounds[0]));
  std::vector<double> hi(joints, std::log10(o.K_xi_bounds[1]));
  lo.insert(lo.end(), joints, std::log10(o.K_p_bounds[0]));
  hi.insert(hi.end(), joints, std::log10(o.K_p_bounds[1]));
  if (o.tune_K_Fc) {
    lo.insert(lo.end(), 2, std::log10(o.K_Fc_bounds[0]));
    hi.insert(hi.end(), 2, std::log10(o.K_Fc_bounds[1]));
  }
  const int n = static_cast<int>(lo.size());
  std::vector<double> x(lo.size());
  auto run = [&](nlopt::algorithm algorithm, int evaluations) {
    f.planned = std::max(f.planned, static_cast<std::size_t>(f.evaluations + evaluations));
    nlopt::opt opt(algorithm, n);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(call<Tuning>, &f);
    opt.set_maxeval(evaluations);
    opt.set_xtol_rel(1e-6);
    double best = 0;
    try {
      opt.optimize(x, best);
    } catch (const nlopt::roundoff_limited&) {
      // The optimum is known to round-off: x holds it.
    }
  };
  // The objective is a maximum over a grid: continuous, but not smooth where the worst
  // configuration changes. DIRECT-L needs no gradient and searches the whole box; Subplex then
  // polishes from its optimum without assuming smoothness.
  auto search = [&] {
    for (int i = 0; i < n; ++i) x[i] = 0.5 * (lo[i] + hi[i]);
    run(nlopt::GN_DIRECT_L, o.global_evaluations);
    run(nlopt::LN_SBPLX, o.local_evaluations);
  };
  // The search, then for delay_margin the rounds that raise the surrogate's target: the surrogate
  // sees latencies up to the target only, so while the optimum's exact margin reaches it, the target
  // is raised and the search polishes from there, keeping the longest exact margin found.
  auto optimise = [&] {
    f.target_latency = o.target_latency;
    search();
    Gains g = f.gains(x);
    if (o.objective != TuneObjective::delay_margin) return g;
    double best = margin_length(f.margin(g), f.max_latency);
    for (int round = 0; round < 4 && best >= f.target_latency - 1e-9 && f.target_latency < f.max_latency; ++round) {
      f.target_latency = std::min(f.max_latency, 1.5 * f.target_latency);
      run(nlopt::LN_SBPLX, o.local_evaluations);
      const Gains h = f.gains(x);
      const auto gamma = f.scan(h).gamma_min();
      const double m = margin_length(f.margin(h), f.max_latency);
      if (!gamma || *gamma > *sc.gamma || !f.within(f.rho(h)) || m <= best) break;
      g = h;
      best = m;
    }
    return g;
  };
  // What the search maximises or minimises, as tune reports it: γ, or the exact margin [s].
  auto objective_value = [&](const Gains& h) -> std::optional<double> {
    if (o.objective == TuneObjective::gamma) return f.scan(h).gamma_min();
    return margin_length(f.margin(h), f.max_latency);
  };
  // The first pass without the margin: the gamma objective's continuous optimum (no bound on ρ),
  // delay_margin's under ρ < 1. Only when its ρ exceeds rho_max, a second pass with ρ <= rho_max.
  if (sampled && o.objective == TuneObjective::delay_margin) {
    f.rho_limit = 1.0;
    f.strict = true;
  }
  Gains g = optimise();
  if (sampled) {
    const double rho = f.rho(g);
    r.objective_unconstrained = objective_value(g);
    if (rho > r.rho_max) {
      r.continuous_optimum_cut = true;
      r.K_xi_continuous = g.K_xi;
      r.K_p_continuous = g.K_p;
      r.K_Fc_continuous = g.K_Fc;
      r.rho_continuous = rho;
      f.rho_limit = r.rho_max;
      f.strict = false;
      g = optimise();
    }
  }
  r.target_latency = f.target_latency;
  r.evaluations = f.evaluations;
  if (o.progress) o.progress(WorkProgress{static_cast<std::size_t>(f.evaluations), static_cast<std::size_t>(f.evaluations)});
  r.K_xi = g.K_xi;
  r.K_p = g.K_p;
  r.K_Fc = g.K_Fc;
  r.gamma_after = f.scan(g).gamma_min();
  if (sampled) {
    r.rho_after = f.rho(g);
    r.margin_after = f.margin(g);
  }

  // Never hand back gains worse than those given.
  auto keep_before = [&] {
    r.K_xi = before.K_xi;
    r.K_p = before.K_p;
    r.K_Fc = before.K_Fc;
    r.gamma_after = r.gamma_before;
    r.rho_after = r.rho_before;
    r.margin_after = r.margin_before;
  };
  // Candidates keep the margin: ρ <= rho_max at the scenario's rates and latency.
  const bool before_stable = !sampled || *r.rho_before <= r.rho_max;
  const bool after_stable = !sampled || *r.rho_after <= r.rho_max;
  if (o.objective == TuneObjective::gamma) {
    r.feasible = (r.gamma_after && after_stable) || (r.gamma_before && before_stable);
    if (r.gamma_before && before_stable && (!r.gamma_after || !after_stable || *r.gamma_after > *r.gamma_before)) {
      keep_before();
    }
  } else {
    const bool before_ok = r.gamma_before && *r.gamma_before <= *sc.gamma && before_stable;
    const bool after_ok = r.gamma_after && *r.gamma_after <= *sc.gamma && after_stable;
    r.feasible = after_ok || before_ok;
    if (before_ok && (!after_ok || margin_length(*r.margin_after, f.max_latency) <
                                       margin_length(*r.margin_before, f.max_latency))) {
      keep_before();
    }
  }

  if (sampled) r.objective_after = objective_value(Gains{r.K_xi, r.K_p, r.K_Fc});

  if (sampled) {
    // The trade-off: the points best in (γ, the score the search saw), then the given and the
    // tuned gains, each with its exact margin.
    std::vector<double> gammas, scores;
    for (std::size_t i = 0; i < f.seen.size(); ++i) {
      gammas.push_back(f.seen[i].gamma);
      scores.push_back(f.seen_score[i]);
    }
    for (const std::size_t i : tune_detail::pareto(gammas, scores, 30)) r.tradeoff.push_back(f.seen[i]);
    auto add = [&](const Gains& h, const std::optional<double>& gamma, const std::optional<double>& rho) {
      if (!gamma) return;
      TunePoint p;
      p.K_xi = h.K_xi;
      p.K_p = h.K_p;
      p.K_Fc = h.K_Fc;
      p.gamma = *gamma;
      p.rho = *rho;
      r.tradeoff.push_back(p);
    };
    add(before, r.gamma_before, r.rho_before);
    add(Gains{r.K_xi, r.K_p, r.K_Fc}, r.gamma_after, r.rho_after);
    for (TunePoint& p : r.tradeoff) p.delay_margin = f.margin(Gains{p.K_xi, p.K_p, p.K_Fc});
    tune_detail::mark_frontier(r.tradeoff, f.max_latency);
  }

  r.tuned = f.arm.with(Gains{r.K_xi, r.K_p, r.K_Fc});
  r.tuned.name = sc.name + "_tuned";
  // The tuned γ, rounded up to 4 significant digits, so that certify confirms P(γ) ⪰ 0 with margin.
  if (r.gamma_after) {
    const double scale = std::pow(10.0, std::floor(std::log10(*r.gamma_after)) - 3);
    r.tuned.gamma = std::ceil(*r.gamma_after / scale * (1.0 + 1e-12)) * scale;
  }
  return r;
}

}  // namespace

TuneResult tune(const Scenario& sc, const TuneOptions& o) {
  check_inputs(sc, o);
  if (!sc.urdf_arm) return tune_on<TwoLinkTuning>(sc, o);
#if VISFORCE_HAS_URDF
  return tune_on<ChainTuning>(sc, o);
#else
  throw std::invalid_argument("arm.urdf: this visforce was built without the robot layer (VISFORCE_WITH_URDF)");
#endif
}

}  // namespace visforce
