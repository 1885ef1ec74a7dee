// The MuJoCo run against the analytic plant's, and its summary.json.
#include <algorithm>
#include <cmath>

#include <mujoco/mujoco.h>

#include "visforce/io/output.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/sampled_simulation.hpp"

namespace visforce {

PlantDifference compare_runs(const SimulationResult& a, const SimulationResult& b) {
  PlantDifference out;
  out.samples = std::min(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < out.samples; ++i) {
    const LoopSample &x = a.samples[i], &y = b.samples[i];
    out.max_abs_dq = std::max(out.max_abs_dq, (x.q - y.q).cwiseAbs().maxCoeff());
    out.max_abs_ddq = std::max(out.max_abs_ddq, (x.dq - y.dq).cwiseAbs().maxCoeff());
    out.max_abs_ds = out.max_abs_ds.cwiseMax((x.s - y.s).cwiseAbs());
    out.max_abs_dp_wc = std::max(out.max_abs_dp_wc, (x.p_wc - y.p_wc).norm());
    out.max_dp_wo_hat = std::max(out.max_dp_wo_hat, (x.p_wo_hat - y.p_wo_hat).norm());
    out.max_ddp_wo_hat = std::max(out.max_ddp_wo_hat, (x.dp_wo_hat - y.dp_wo_hat).norm());
    if (i + 1 == out.samples) {
      out.final_abs_ds = (x.s - y.s).cwiseAbs();
      out.final_abs_dq = (x.q - y.q).cwiseAbs().maxCoeff();
    }
  }
  return out;
}

double first_contact_lost(const SimulationResult& r) {
  for (const Event& e : r.events) {
    if (e.kind == EventKind::contact_lost) return e.t;
  }
  return -1.0;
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

  J mj;
  mj["version"] = mj_versionString();
  mj["timestep"] = sc.mujoco.timestep;
  mj["integrator"] = to_string(sc.mujoco.integrator);
  mj["contact"] = to_string(ContactModel::unilateral);  // MuJoCo's contact only pushes
  mj["scenario_wall_contact"] = to_string(sc.plant.wall.contact);
  mj["tip_radius"] = kMujocoTipRadius;
  mj["solimp_d"] = kMujocoImpedance;
  mj["solref"] = {-P.solref_stiffness(), 0.0};
  mj["body_invweight0_tip"] = P.inverse_weight();
  J warnings = J::object();
  for (const auto& [text, count] : info.warnings) warnings[text] = count;
  mj["warnings"] = warnings;
  mj["state_reset"] = info.state_reset;

  const PlantDifference dif = compare_runs(r, analytic);
  J cmp;
  cmp["analytic_status"] = to_string(analytic.status);
  cmp["analytic_wall_contact"] = mj["scenario_wall_contact"];
  cmp["samples_compared"] = dif.samples;
  cmp["max_abs_dq"] = dif.max_abs_dq;
  cmp["max_abs_ddq"] = dif.max_abs_ddq;
  cmp["max_abs_ds"] = pair(dif.max_abs_ds);
  cmp["max_abs_dp_wc"] = dif.max_abs_dp_wc;
  cmp["final_abs_dq"] = dif.final_abs_dq;
  cmp["final_abs_ds"] = pair(dif.final_abs_ds);
  double min_Fx_analytic = INFINITY;
  for (const LoopSample& s : analytic.samples) min_Fx_analytic = std::min(min_Fx_analytic, s.F[0]);
  cmp["analytic_min_Fx"] = analytic.samples.empty() ? J() : J(min_Fx_analytic);
  const double lost_mj = first_contact_lost(r), lost_an = first_contact_lost(analytic);
  cmp["contact_lost_t"] = lost_mj >= 0 ? J(lost_mj) : J();
  cmp["analytic_contact_lost_t"] = lost_an >= 0 ? J(lost_an) : J();
  // The estimated loop: how far apart the two plants' estimates are, and the analytic observer's
  // report beside this run's `observer`.
  if (r.observer && analytic.observer) {
    cmp["max_dp_wo_hat"] = dif.max_dp_wo_hat;
    cmp["max_ddp_wo_hat"] = dif.max_ddp_wo_hat;
    cmp["analytic_observer"] = observer_summary(*analytic.observer);
  }

  // Insert after "events", before the resolved scenario, so the file reads top-down.
  J out;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() == "resolved_scenario") {
      out["plant"] = to_string(SimulationPlant::mujoco);
      out["mujoco"] = mj;
      out["comparison_with_analytic"] = cmp;
    }
    out[it.key()] = it.value();
  }
  return out;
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
