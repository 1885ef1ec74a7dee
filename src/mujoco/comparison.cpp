// The MuJoCo run against the analytic plant's, and its summary.json.
#include <algorithm>
#include <cmath>

#include <mujoco/mujoco.h>

#include "mujoco/comparison_parts.hpp"
#include "visforce/io/output.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace visforce {

PlantDifference compare_runs(const SimulationResult& a, const SimulationResult& b) {
  return mujoco_detail::compare_samples(a.samples, b.samples, [](const LoopSample& s) { return s.p_wc; });
}

double first_contact_lost(const SimulationResult& r) { return mujoco_detail::first_contact_lost(r.events); }

nlohmann::ordered_json mujoco_detail::mujoco_settings(const Scenario& sc, const MujocoScene& P,
                                                      const MujocoWarningReport& info) {
  return mujoco_settings(sc.mujoco, sc.plant.wall.contact, P, info);
}

nlohmann::ordered_json mujoco_detail::mujoco_settings(const MujocoOptions& options, ContactModel scenario_contact,
                                                      const MujocoScene& P, const MujocoWarningReport& info) {
  using J = nlohmann::ordered_json;
  J mj;
  mj["version"] = mj_versionString();
  mj["timestep"] = options.timestep;
  mj["integrator"] = to_string(options.integrator);
  mj["contact"] = to_string(ContactModel::unilateral);  // MuJoCo's contact only pushes
  mj["scenario_wall_contact"] = to_string(scenario_contact);
  mj["tip_radius"] = kMujocoTipRadius;
  mj["solimp_d"] = kMujocoImpedance;
  mj["solref"] = {-P.solref_stiffness(), 0.0};
  mj["body_invweight0_tip"] = P.inverse_weight();
  J warnings = J::object();
  for (const auto& [text, count] : info.warnings) warnings[text] = count;
  mj["warnings"] = warnings;
  mj["state_reset"] = info.state_reset;
  return mj;
}

nlohmann::ordered_json mujoco_detail::with_mujoco_sections(const nlohmann::ordered_json& j, nlohmann::ordered_json mj,
                                                           nlohmann::ordered_json cmp) {
  nlohmann::ordered_json out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "resolved_scenario") {
      out["plant"] = to_string(SimulationPlant::mujoco);
      out["mujoco"] = std::move(mj);
      out["comparison_with_analytic"] = std::move(cmp);
    }
    out[it.key()] = it.value();
  }
  return out;
}

nlohmann::ordered_json mujoco_run_summary(const Scenario& sc, const MujocoModel& P, const SimulationResult& r,
                                          const MujocoRunInfo& info, const SimulationResult& analytic) {
  using J = nlohmann::ordered_json;
  auto pair = [](const Vec2& v) { return J{v[0], v[1]}; };
  const ClosedLoop loop = make_closed_loop(sc);
  J j = run_summary(sc, loop, r);
  // run_summary evaluates the final state on the analytic model; a MuJoCo run's final values are
  // MuJoCo's own.
  const LoopSample& f = info.final_sample;
  j["final"] = {{"t", r.final_time}, {"q", pair(f.q)}, {"s", pair(f.s)}, {"xi", pair(f.xi)}};
  const double V0 = r.samples.empty() ? f.V : r.samples.front().V;
  j["V_final"] = f.V;
  j["passivity_residual"] = f.V - V0 - r.final_state[kSupplyIntegral];
  j["rhs_evaluations"] = r.rhs_evaluations;

  const PlantDifference dif = compare_runs(r, analytic);
  J cmp = mujoco_detail::comparison(sc, dif, r, analytic);
  return mujoco_detail::with_mujoco_sections(j, mujoco_detail::mujoco_settings(sc, P, info), std::move(cmp));
}

MujocoRun run_on_mujoco(const Scenario& sc, FrameSource* source, FrameSource* analytic_source) {
  MujocoRun run;
  MujocoModel plant(sc);
  const PassivityController controller(sc.controller);
  MujocoRunInfo info;
  run.result = simulate_mujoco(sc, plant, controller, &info, source);
  const ClosedLoop loop = make_closed_loop(sc);
  // The same loop on the analytic plant: sampled when the scenario has `sensing`.
  run.analytic = simulate(sc, loop, analytic_source);
  run.summary = mujoco_run_summary(sc, plant, run.result, info, run.analytic);
  return run;
}

}  // namespace visforce
