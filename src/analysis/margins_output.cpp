// margins.json and margins_map.csv.
#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Eigenvalues>

#include "analysis/monodromy_of.hpp"
#include "core/format.hpp"
#include "visforce/analysis/chain_margins.hpp"
#include "visforce/analysis/margins.hpp"
#include "visforce/analysis/spatial_margins.hpp"
#include "visforce/version.hpp"

namespace visforce {
namespace {

using J = nlohmann::ordered_json;

J complex_list(const std::vector<std::complex<double>>& v) {
  J out = J::array();
  for (const auto& z : v) out.push_back({z.real(), z.imag()});
  return out;
}

J margin_value(const Margin& m) { return m.value ? J(*m.value) : J(); }

J vector_list(const Eigen::VectorXd& v) {
  J out = J::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

// The estimated loop's observer as the monodromy uses it: its steady state at the camera's rate.
template <class ObserverLin>
J observer_json(const ObserverLin& o, double rate) {
  const TargetObserver filter(o.parameters, *o.parameters.measurement_noise);
  const SteadyStateObserver ss = steady_state_observer(filter, 1.0 / rate);
  const Eigen::Index n = o.parameters.model == MotionModel::ca ? 3 : 2;
  const Eigen::MatrixXd A = ss.posterior_map.topLeftCorner(n, n);
  J j;
  j["model"] = to_string(o.parameters.model);
  j["image"] = to_string(o.image);
  j["measurement_noise"] = *o.parameters.measurement_noise;
  j["process_noise"] = filter.process_noise();
  j["depth"] = o.parameters.depth ? J(*o.parameters.depth) : J();
  j["frame_period"] = 1.0 / rate;
  j["gain"] = vector_list(ss.gain.head(n));
  j["gain_frames"] = ss.iterations;
  j["posterior_std"] = vector_list(ss.covariance.diagonal().head(n).cwiseSqrt());
  j["posterior_map_eigenvalues"] = complex_list(analysis_detail::by_modulus(A));
  j["p_hat"] = o.p_hat;
  j["C_m"] = vector_list(o.C_m.transpose());
  j["G_p"] = vector_list(o.G_p);
  j["G_v"] = vector_list(o.G_v);
  return j;
}

// margins.json's keys in order: `equilibrium` the arm's, `after_dimension` adds a chain's own.
template <class Sc, class Report, class Extra>
J margins_json_of(const Sc& sc, const Report& r, const J& resolved, J equilibrium, const Extra& after_dimension) {
  const SensingOptions& s = *sc.sensing;
  const Monodromy& m = r.at_operating_point;
  J j;
  j["scenario"] = sc.name;
  j["visforce_version"] = kVersion;
  j["equilibrium"] = std::move(equilibrium);
  j["period"] = m.period.period;
  j["period_ticks"] = m.period.ticks;
  j["period_frames"] = m.period.frames;
  j["state_dimension"] = m.Phi.rows();
  after_dimension(j);
  j["rho"] = m.rho;
  j["stable"] = m.rho < 1.0;
  j["decay_rate"] = m.decay_rate;
  j["eigenvalues"] = complex_list(m.eigenvalues);
  j["continuous_eigenvalues"] = complex_list(r.continuous);
  J camera = {{"rate", s.camera.rate}, {"latency", s.camera.latency}, {"delay_margin", margin_value(r.camera)}};
  camera["delay_margin_frames"] = r.camera.value ? J(*r.camera.value * s.camera.rate) : J();
  if (!r.camera.value) camera["reason"] = r.camera.reason;
  j["camera"] = camera;
  J force = {{"latency", s.force_sensor.latency}, {"delay_margin", margin_value(r.force_sensor)}};
  if (!r.force_sensor.value) force["reason"] = r.force_sensor.reason;
  j["force_sensor"] = force;
  j["control_rate"] = s.control_rate;
  j["control_rate_margin"] = margin_value(r.control_rate);
  if (!r.control_rate.value) j["control_rate_reason"] = r.control_rate.reason;
  if (const auto& o = r.linearisation.observer) j["observer"] = observer_json(*o, s.camera.rate);
  j["resolved_scenario"] = resolved;
  return j;
}

J pair_json(const Vec2& v) { return {v[0], v[1]}; }

// margins.json's `self_motion` of an arm with one: its dimension and basis, |Φ V − V| and the rest's.
auto self_motion_json(const Eigen::MatrixXd& self_motion, const Monodromy& m) {
  return [&self_motion, &m](J& j) {
    J basis = J::array();
    for (Eigen::Index c = 0; c < self_motion.cols(); ++c) basis.push_back(vector_list(self_motion.col(c)));
    j["self_motion"] = {{"dimension", self_motion.cols()},
                        {"basis", basis},
                        {"residual", m.self_motion_residual},
                        {"transversal_dimension", m.Phi.rows() - self_motion.cols()}};
  };
}

}  // namespace

nlohmann::ordered_json margins_json(const Scenario& sc, const MarginsReport& r, const nlohmann::ordered_json& resolved) {
  const Equilibrium& e = r.linearisation.x_star;
  J equilibrium = {{"q", pair_json(e.q)}, {"p_wc", pair_json(e.p_wc)}, {"p_wo", pair_json(e.p_wo)}, {"tau", pair_json(e.tau)}};
  return margins_json_of(sc, r, resolved, std::move(equilibrium), [](J&) {});
}

#if VISFORCE_HAS_URDF
nlohmann::ordered_json margins_json(const Scenario& sc, const ChainMarginsReport& r, const nlohmann::ordered_json& resolved) {
  const ChainEquilibrium& e = r.linearisation.x_star;
  J equilibrium = {{"q", vector_list(e.q)},   {"p_tool", pair_json(e.p_tool)},
                   {"p_cam", pair_json(e.p_cam)},  {"p_wo", pair_json(e.p_wo)},
                   {"tau", vector_list(e.tau)}, {"manipulability", e.manipulability},
                   {"residual", e.residual},  {"gauss_newton_steps", e.iterations}};
  return margins_json_of(sc, r, resolved, std::move(equilibrium), self_motion_json(e.self_motion, r.at_operating_point));
}

nlohmann::ordered_json margins_json(const SpatialScenario& sc, const SpatialMarginsReport& r,
                                    const nlohmann::ordered_json& resolved) {
  const SpatialEquilibrium& e = r.linearisation.x_star;
  J equilibrium = {{"q", vector_list(e.q)},         {"p_tool", vector_list(e.p_tool)},
                   {"p_cam", vector_list(e.p_cam)}, {"p_o", vector_list(e.p_o)},
                   {"tau", vector_list(e.tau)},     {"manipulability", e.manipulability},
                   {"residual", e.residual},        {"gauss_newton_steps", e.iterations}};
  return margins_json_of(sc, r, resolved, std::move(equilibrium), self_motion_json(e.self_motion, r.at_operating_point));
}
#endif

std::string margins_map_csv(const MarginsMap& map) {
  std::string out = "camera_rate,latency,rho\n";
  const std::size_t nl = map.latencies.size();
  for (std::size_t i = 0; i < map.rho.size(); ++i) {
    append_exact(out, map.rates[i / nl]);
    out += ',';
    append_exact(out, map.latencies[i % nl]);
    out += ',';
    if (std::isfinite(map.rho[i])) append_exact(out, map.rho[i]);
    out += '\n';
  }
  return out;
}

}  // namespace visforce
