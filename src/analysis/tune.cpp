#include "visforce/analysis/tune.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <nlopt.hpp>

#include "visforce/analysis/certificate.hpp"

namespace visforce {
namespace {

struct Objective {
  const Scenario* sc;
  TargetVelocity loop;
  TwoLinkArm arm;
  int evaluations = 0;

  ConfigurationScan scan(const Vec2& K_xi, const Vec2& K_p) const {
    ControllerParameters c = sc->controller;
    c.K_xi = K_xi;
    c.K_p = K_p;
    return scan_region(DissipationModel::from(c, sc->weights, loop), arm, sc->region, std::nullopt);
  }

  // The region's certified γ. Where some configuration has no γ, a penalty above any γ that grows
  // with the share of such configurations, so that the search is led towards certifiable gains.
  double operator()(const std::vector<double>& x) {
    ++evaluations;
    const ConfigurationScan s = scan(Vec2(std::pow(10.0, x[0]), std::pow(10.0, x[1])),
                                     Vec2(std::pow(10.0, x[2]), std::pow(10.0, x[3])));
    if (const auto g = s.gamma_min()) return *g;
    const double share = s.used ? static_cast<double>(s.not_certifiable) / static_cast<double>(s.used) : 1.0;
    return 1e6 * (1.0 + share);
  }
};

double call(const std::vector<double>& x, std::vector<double>& /*grad*/, void* data) {
  return (*static_cast<Objective*>(data))(x);
}

void check_bounds(const std::array<double, 2>& b, const char* name) {
  if (!(std::isfinite(b[0]) && std::isfinite(b[1]) && b[0] > 0 && b[0] <= b[1])) {
    throw std::invalid_argument(std::string("--bounds ") + name + " = [" + std::to_string(b[0]) + ", " +
                                std::to_string(b[1]) + "]: must satisfy 0 < lo <= hi");
  }
}

}  // namespace

TuneResult tune(const Scenario& sc, const TuneOptions& o) {
  check_bounds(o.K_xi_bounds, "K_xi");
  check_bounds(o.K_p_bounds, "K_p");
  Objective f{&sc, o.loop, TwoLinkArm(sc.controller.arm)};
  TuneResult r;
  r.K_xi_before = sc.controller.K_xi;
  r.K_p_before = sc.controller.K_p;
  r.gamma_before = f.scan(r.K_xi_before, r.K_p_before).gamma_min();

  // Gains span decades: search their logarithms.
  const std::vector<double> lo = {std::log10(o.K_xi_bounds[0]), std::log10(o.K_xi_bounds[0]),
                                  std::log10(o.K_p_bounds[0]), std::log10(o.K_p_bounds[0])};
  const std::vector<double> hi = {std::log10(o.K_xi_bounds[1]), std::log10(o.K_xi_bounds[1]),
                                  std::log10(o.K_p_bounds[1]), std::log10(o.K_p_bounds[1])};
  std::vector<double> x(4);
  for (int i = 0; i < 4; ++i) x[i] = 0.5 * (lo[i] + hi[i]);
  double best = 0;
  auto run = [&](nlopt::algorithm algorithm, int evaluations) {
    nlopt::opt opt(algorithm, 4);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_min_objective(call, &f);
    opt.set_maxeval(evaluations);
    opt.set_xtol_rel(1e-6);
    try {
      opt.optimize(x, best);
    } catch (const nlopt::roundoff_limited&) {
      // The optimum is known to round-off: x holds it.
    }
  };
  // The objective is a maximum over a grid: continuous, but not smooth where the worst
  // configuration changes. DIRECT-L needs no gradient and searches the whole box; Subplex then
  // polishes from its optimum without assuming smoothness.
  run(nlopt::GN_DIRECT_L, o.global_evaluations);
  run(nlopt::LN_SBPLX, o.local_evaluations);
  r.evaluations = f.evaluations;

  r.K_xi = Vec2(std::pow(10.0, x[0]), std::pow(10.0, x[1]));
  r.K_p = Vec2(std::pow(10.0, x[2]), std::pow(10.0, x[3]));
  r.gamma_after = f.scan(r.K_xi, r.K_p).gamma_min();
  // Never hand back gains worse than those given.
  if (r.gamma_before && (!r.gamma_after || *r.gamma_after > *r.gamma_before)) {
    r.K_xi = r.K_xi_before;
    r.K_p = r.K_p_before;
    r.gamma_after = r.gamma_before;
  }
  r.tuned = sc;
  r.tuned.name = sc.name + "_tuned";
  r.tuned.controller.K_xi = r.K_xi;
  r.tuned.controller.K_p = r.K_p;
  r.tuned.controller.target_velocity = o.loop;
  // The tuned γ, rounded up to 4 significant digits, so that certify confirms P(γ) ⪰ 0 with margin.
  if (r.gamma_after) {
    const double scale = std::pow(10.0, std::floor(std::log10(*r.gamma_after)) - 3);
    r.tuned.gamma = std::ceil(*r.gamma_after / scale * (1.0 + 1e-12)) * scale;
  }
  return r;
}

}  // namespace visforce
