#include "visforce/chain/chain_certify.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/format.hpp"
#include "visforce/chain/chain_scenario.hpp"
#include "visforce/chain/chain_sampled_simulation.hpp"
#include "visforce/chain/chain_simulation.hpp"

namespace visforce {
namespace {

ChainLoopCertificate certify_loop(const Scenario& sc, const PlanarChain& arm, TargetVelocity loop,
                                  const std::vector<Eigen::VectorXd>& region) {
  const UrdfArm& u = *sc.urdf_arm;
  ChainLoopCertificate c;
  c.loop = loop;
  c.K_min_eig = std::min(u.K_xi.minCoeff(), u.K_p.minCoeff());
  const ChainClosedLoop closed = make_chain_loop(sc, arm, loop);
  const ChainSimulationResult r = simulate(closed, chain_initial_state(sc, closed), sc.simulation);
  const int n = arm.dof();
  c.run_status = r.status;
  c.z_energy = r.final_state[static_cast<std::size_t>(2 * n + 1)];
  c.w_energy = r.final_state[static_cast<std::size_t>(2 * n + 2)];
  c.V_initial = r.samples.empty() ? 0.0 : r.samples.front().V;
  if (c.w_energy > 0) c.empirical_l2_gain = std::sqrt(c.z_energy / c.w_energy);
  // The controller's model of the arm is the plant's (the scenario's one URDF).
  const ChainDissipationModel m = chain_dissipation_model(sc, loop);
  std::vector<Eigen::VectorXd> along;
  along.reserve(r.samples.size());
  for (const ChainSample& s : r.samples) along.push_back(s.q);
  // As for the two-link arm: analysis.region.min_det excludes both sets' near-singular configurations.
  c.trajectory = scan_chain_configurations(m, arm, along, sc.region.min_det, sc.gamma);
  c.region = scan_chain_configurations(m, arm, region, sc.region.min_det, sc.gamma);
  return c;
}

// The continuous estimated loop (image: frame, ẑ_wo = z_wo) and its two-channel certificate at γ_w,
// as certify_estimated does on the two-link arm.
ChainEstimatedCertificate certify_estimated(const Scenario& base, const PlanarChain& arm, const ChainLoopCertificate& known,
                                            const std::vector<Eigen::VectorXd>& region, std::optional<double> gamma_w) {
  ChainEstimatedCertificate c;
  const Scenario sc = estimated_certificate_run(base, c.not_covered);
  const ChainClosedLoop closed = make_chain_loop(sc, arm, TargetVelocity::estimated);
  const ChainSimulationResult r = simulate_observed(closed, chain_initial_state(sc, closed), sc.simulation);
  const int n = arm.dof();
  c.run_status = r.status;
  c.z_energy = r.final_state[static_cast<std::size_t>(2 * n + 1)];
  c.w_energy = r.final_state[static_cast<std::size_t>(2 * n + 2)];
  if (r.observer) {
    c.e_energy = r.observer->velocity_error_energy_y;
    c.velocity_error_energy = r.observer->velocity_error_energy;
  }
  if (!r.samples.empty()) {
    c.V_initial = r.samples.front().V;
    c.V_final = r.samples.back().V;
  }
  if (c.w_energy > 0) c.empirical_l2_gain = std::sqrt(c.z_energy / c.w_energy);

  c.gamma_w_given = gamma_w.has_value();
  if (gamma_w) {
    c.gamma_w = gamma_w;
  } else if (const auto g = known.region.gamma_min()) {
    c.gamma_w = 1.01 * *g;  // just above the known loop's γ: A' ≻ 0 over the region, γ_e finite
  }
  if (!c.gamma_w) return c;
  const ChainDissipationModel m = chain_dissipation_model(sc, TargetVelocity::estimated);
  std::vector<Eigen::VectorXd> along;
  along.reserve(r.samples.size());
  for (const ChainSample& s : r.samples) along.push_back(s.q);
  c.trajectory = scan_chain_two_channel(m, arm, along, sc.region.min_det, *c.gamma_w);
  c.region = scan_chain_two_channel(m, arm, region, sc.region.min_det, *c.gamma_w);
  return c;
}

}  // namespace

ChainCertificate certify_chain(const Scenario& sc, const ChainCertifyOptions& o) {
  if (o.gamma_w && !(std::isfinite(*o.gamma_w) && *o.gamma_w > 0)) {
    throw std::invalid_argument("gamma_w = " + format_shortest(*o.gamma_w) + ": must be finite and > 0");
  }
  const std::uint64_t seed = o.seed;
  if (!sc.urdf_arm) throw std::invalid_argument("certify_chain: the scenario's arm is not arm.urdf");
  require_analytic_plant(sc, "certify");
  const PlanarChain arm(RobotModel::from_urdf(sc.urdf_arm->robot));
  ChainCertificate c;
  c.scenario = sc.name;
  c.gamma = sc.gamma;
  const UrdfArm& u = *sc.urdf_arm;
  c.region_lower = u.region_lower;
  c.region_upper = u.region_upper;
  c.region_samples = u.region_samples;
  c.region_seed = seed;
  c.min_manipulability = sc.region.min_det;
  const std::vector<Eigen::VectorXd> region = box_samples(u.region_lower, u.region_upper, u.region_samples, seed);
  c.known = certify_loop(sc, arm, TargetVelocity::known, region);
  c.unknown = certify_loop(sc, arm, TargetVelocity::unknown, region);
  if (o.estimated) c.estimated = certify_estimated(sc, arm, c.known, region, o.gamma_w);
  return c;
}

bool chain_certificate_holds(const ChainCertificate& c) {
  const ChainLoopCertificate& k = c.known;
  if (!(k.K_min_eig > 0)) return false;
  if (c.gamma) return k.trajectory.holds() && k.region.holds();
  return k.trajectory.gamma_min().has_value() && k.region.gamma_min().has_value();
}

}  // namespace visforce
