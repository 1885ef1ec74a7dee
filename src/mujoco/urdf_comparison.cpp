// A URDF arm's MuJoCo run against the analytic plant's, and its summary.json.
#include <utility>

#include "mujoco/comparison_parts.hpp"
#include "visforce/chain/chain_scenario.hpp"
#include "visforce/config.hpp"
#include "visforce/io/chain_output.hpp"
#include "visforce/mujoco/mujoco_chain_plant.hpp"

namespace visforce {
namespace {

nlohmann::ordered_json joint_list(const Eigen::VectorXd& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

}  // namespace

PlantDifference compare_runs(const ChainSimulationResult& a, const ChainSimulationResult& b) {
  return mujoco_detail::compare_samples(a.samples, b.samples, [](const ChainSample& s) { return s.p_tool; });
}

nlohmann::ordered_json mujoco_run_summary(const Scenario& sc, const MujocoChainModel& P, const ChainSimulationResult& r,
                                          const MujocoChainRunInfo& info, const ChainClosedLoop& loop,
                                          const ChainSimulationResult& analytic) {
  using J = nlohmann::ordered_json;
  J j = chain_run_summary(sc, loop, r);
  // chain_run_summary evaluates the final state on the analytic model; a MuJoCo run's final values
  // are MuJoCo's own.
  const ChainSample& f = info.final_sample;
  j["final"] = {{"t", r.final_time}, {"q", joint_list(f.q)}, {"s", J{f.s[0], f.s[1]}}, {"xi", joint_list(f.xi)}};
  const double V0 = r.samples.empty() ? f.V : r.samples.front().V;
  j["V_final"] = f.V;
  j["passivity_residual"] = f.V - V0 - r.final_state[static_cast<std::size_t>(2 * P.dof())];
  return mujoco_detail::with_mujoco_sections(j, mujoco_detail::mujoco_settings(sc, P, info),
                                             mujoco_detail::comparison(sc, compare_runs(r, analytic), r, analytic));
}

MujocoChainRun run_on_mujoco(const Scenario& sc, const ChainClosedLoop& loop, FrameSource* source,
                             FrameSource* analytic_source) {
  MujocoChainRun run;
  MujocoChainModel plant(sc);
  MujocoChainRunInfo info;
  run.result = simulate_mujoco(sc, plant, loop.controller(), &info, source);
  run.analytic = simulate(sc, loop, analytic_source);  // the same loop, sampled with `sensing`
  run.summary = mujoco_run_summary(sc, plant, run.result, info, loop, run.analytic);
  return run;
}

}  // namespace visforce
