// A three-dimensional MuJoCo run against the analytic plant's, and its summary.json.
#include <algorithm>
#include <cmath>
#include <utility>

#include "mujoco/comparison_parts.hpp"
#include "visforce/io/spatial_output.hpp"
#include "visforce/mujoco/mujoco_spatial_plant.hpp"

#include "visforce/spatial/spatial_sampled_simulation.hpp"

namespace visforce {
namespace {

nlohmann::ordered_json list(const Eigen::Ref<const Eigen::VectorXd>& v) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

}  // namespace

SpatialPlantDifference compare_runs(const SpatialSimulationResult& a, const SpatialSimulationResult& b) {
  SpatialPlantDifference out;
  out.samples = std::min(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < out.samples; ++i) {
    const SpatialSample &x = a.samples[i], &y = b.samples[i];
    out.max_abs_dq = std::max(out.max_abs_dq, (x.q - y.q).cwiseAbs().maxCoeff());
    out.max_abs_ddq = std::max(out.max_abs_ddq, (x.dq - y.dq).cwiseAbs().maxCoeff());
    out.max_abs_ds = out.max_abs_ds.cwiseMax((x.s - y.s).cwiseAbs());
    out.max_abs_dp_tool = std::max(out.max_abs_dp_tool, (x.p_tool - y.p_tool).norm());
    out.max_abs_dtau = std::max(out.max_abs_dtau, (x.tau - y.tau).cwiseAbs().maxCoeff());
    if (i + 1 == out.samples) {
      out.final_abs_ds = (x.s - y.s).cwiseAbs();
      out.final_abs_dq = (x.q - y.q).cwiseAbs().maxCoeff();
    }
  }
  return out;
}

nlohmann::ordered_json mujoco_spatial_summary(const SpatialScenario& sc, const SpatialClosedLoop& loop,
                                              const MujocoSpatialModel& P, const SpatialSimulationResult& r,
                                              const MujocoSpatialRunInfo& info, const SpatialSimulationResult& analytic) {
  using J = nlohmann::ordered_json;
  // The final values are MuJoCo's own, not the analytic model's at MuJoCo's final state.
  J j = spatial_run_summary(sc, loop, r, info.final_sample);

  const SpatialPlantDifference dif = compare_runs(r, analytic);
  J cmp;
  cmp["analytic_status"] = to_string(analytic.status);
  cmp["analytic_wall_contact"] = to_string(sc.task.contact);
  cmp["samples_compared"] = dif.samples;
  cmp["max_abs_dq"] = dif.max_abs_dq;
  cmp["max_abs_ddq"] = dif.max_abs_ddq;
  cmp["max_abs_ds"] = list(dif.max_abs_ds);
  cmp["max_abs_dp_tool"] = dif.max_abs_dp_tool;
  cmp["max_abs_dtau"] = dif.max_abs_dtau;
  cmp["final_abs_dq"] = dif.final_abs_dq;
  cmp["final_abs_ds"] = list(dif.final_abs_ds);
  double least = INFINITY;
  for (const SpatialSample& s : analytic.samples) least = std::min(least, s.F.dot(sc.task.wall.normal));
  cmp["analytic_min_normal_force"] = analytic.samples.empty() ? J() : J(least);
  const double lost = mujoco_detail::first_contact_lost(r.events);
  const double lost_analytic = mujoco_detail::first_contact_lost(analytic.events);
  cmp["contact_lost_t"] = lost >= 0 ? J(lost) : J();
  cmp["analytic_contact_lost_t"] = lost_analytic >= 0 ? J(lost_analytic) : J();
  return mujoco_detail::with_mujoco_sections(j, mujoco_detail::mujoco_settings(sc.mujoco, sc.task.contact, P, info),
                                             std::move(cmp));
}

MujocoSpatialRun run_on_mujoco(const SpatialScenario& sc, const SpatialClosedLoop& loop, FrameSource* source,
                               FrameSource* twin_source) {
  MujocoSpatialRun run;
  MujocoSpatialModel plant(sc);
  MujocoSpatialRunInfo info;
  run.result = simulate_mujoco(sc, plant, loop, &info, source);
  run.analytic = sc.sensing && twin_source ? simulate_sampled(loop, spatial_initial_state(sc, loop), sc.simulation,
                                                              *sc.sensing, sc.torque_limit, twin_source)
                                           : simulate(sc, loop);
  run.summary = mujoco_spatial_summary(sc, loop, plant, run.result, info, run.analytic);
  return run;
}

}  // namespace visforce
