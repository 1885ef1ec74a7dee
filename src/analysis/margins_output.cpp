// margins.json and margins_map.csv.
#include <cmath>

#include "core/format.hpp"
#include "visforce/analysis/margins.hpp"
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

}  // namespace

nlohmann::ordered_json margins_json(const Scenario& sc, const MarginsReport& r, const nlohmann::ordered_json& resolved) {
  const SensingOptions& s = *sc.sensing;
  const Monodromy& m = r.at_operating_point;
  J j;
  j["scenario"] = sc.name;
  j["visforce_version"] = kVersion;
  const Equilibrium& e = r.linearisation.x_star;
  j["equilibrium"] = {{"q", {e.q[0], e.q[1]}}, {"p_wc", {e.p_wc[0], e.p_wc[1]}}, {"p_wo", {e.p_wo[0], e.p_wo[1]}},
                      {"tau", {e.tau[0], e.tau[1]}}};
  j["period"] = m.period.period;
  j["period_ticks"] = m.period.ticks;
  j["period_frames"] = m.period.frames;
  j["state_dimension"] = m.Phi.rows();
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
  j["resolved_scenario"] = resolved;
  return j;
}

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
