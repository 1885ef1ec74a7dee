// tune.json, the file `visforce tune` writes (and visforce.tune returns).
#include "visforce/analysis/tune.hpp"

#include <vector>

#include "visforce/config.hpp"
#if VISFORCE_HAS_URDF
#include "visforce/chain/chain_certify.hpp"
#endif

namespace visforce {
namespace {

using J = nlohmann::ordered_json;

J entries(const Eigen::VectorXd& v) { return J(std::vector<double>(v.begin(), v.end())); }

J gains(const Eigen::VectorXd& K_xi, const Eigen::VectorXd& K_p, const std::optional<double>& gamma) {
  return {{"K_xi", entries(K_xi)}, {"K_p", entries(K_p)}, {"gamma_region", gamma ? J(*gamma) : J()}};
}

J margin_json(const Margin& m) {
  if (m.value) return *m.value;
  return nullptr;
}

// The sampled loop's side of a set of gains: K_Fc, ρ at the scenario's rates and latency, the margin.
void add_sampled(J& j, const Vec2& K_Fc, const std::optional<double>& rho, const std::optional<Margin>& margin) {
  j["K_Fc"] = {K_Fc[0], K_Fc[1]};
  if (rho) j["rho"] = *rho;
  if (margin) {
    j["camera_delay_margin"] = margin_json(*margin);
    if (!margin->value) j["camera_delay_margin_reason"] = margin->reason;
  }
}

}  // namespace

J tune_json(const Scenario& sc, const TuneOptions& t, const TuneResult& r) {
  // The continuous loop's tune.json keeps its keys; the sampled loop's are added beside them.
  const bool sampled = sc.sensing.has_value();
  J j;
  j["scenario"] = sc.name;
  j["loop"] = to_string(t.loop);
  j["bounds"] = {{"K_xi", t.K_xi_bounds}, {"K_p", t.K_p_bounds}};
#if VISFORCE_HAS_URDF
  if (sc.urdf_arm) {
    // A URDF arm's region is certify's seeded sample of the box, told as certificate.json tells it
    // (the two-link arm's is the grid of analysis.region).
    const UrdfArm& u = *sc.urdf_arm;
    J box = J::array();
    for (Eigen::Index i = 0; i < u.region_lower.size(); ++i) box.push_back({u.region_lower[i], u.region_upper[i]});
    j["region"] = {{"kind", "seeded uniform sample of the box analysis.region.joints"},
                   {"joints", box},
                   {"samples", u.region_samples},
                   {"seed", kChainRegionSeed},
                   {"min_manipulability", sc.region.min_det}};
  }
#endif
  j["before"] = gains(r.K_xi_before, r.K_p_before, r.gamma_before);
  j["after"] = gains(r.K_xi, r.K_p, r.gamma_after);
  j["evaluations"] = r.evaluations;
  if (sampled || t.objective != TuneObjective::gamma) {
    j["objective"] = t.objective == TuneObjective::gamma ? "gamma" : "delay_margin";
    j["bounds"]["K_Fc"] = t.tune_K_Fc ? J(t.K_Fc_bounds) : J("fixed");
    j["certificate"] = "Theorem 2 over analysis.region for the continuous loop";
    if (sc.gamma) j["gamma_bound"] = *sc.gamma;
    add_sampled(j["before"], r.K_Fc_before, r.rho_before, r.margin_before);
    add_sampled(j["after"], r.K_Fc, r.rho_after, r.margin_after);
    if (t.objective == TuneObjective::delay_margin) j["target_latency"] = r.target_latency;
    j["feasible"] = r.feasible;
    if (sampled) {
      j["rho_max"] = r.rho_max;
      // What the margin ρ <= rho_max cost: the objective without it and with it; the ratio is
      // with / without (gamma: >= 1, the factor γ rose by; delay_margin: <= 1, the share kept).
      const auto value = [](const std::optional<double>& v) { return v ? J(*v) : J(); };
      const bool ratio = r.objective_unconstrained && r.objective_after && *r.objective_unconstrained > 0;
      j["margin_cost"] = {{"objective", t.objective == TuneObjective::gamma ? "gamma_region" : "camera_delay_margin"},
                          {"without_rho_max", value(r.objective_unconstrained)},
                          {"with_rho_max", value(r.objective_after)},
                          {"ratio", ratio ? J(*r.objective_after / *r.objective_unconstrained) : J()}};
    }
    j["continuous_optimum_cut"] = r.continuous_optimum_cut;
    if (r.continuous_optimum_cut) {
      j["continuous_optimum"] = {{"K_xi", entries(r.K_xi_continuous)},
                                 {"K_p", entries(r.K_p_continuous)},
                                 {"K_Fc", {r.K_Fc_continuous[0], r.K_Fc_continuous[1]}},
                                 {"rho", r.rho_continuous}};
    }
  }
  return j;
}

}  // namespace visforce
