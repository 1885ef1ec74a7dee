#pragma once
// What the MuJoCo runs' summaries share, whatever the arm: the differences from the analytic run,
// MuJoCo's settings and warnings, and where they go in summary.json.
#include <algorithm>
#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "visforce/io/output.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/events.hpp"

namespace visforce::mujoco_detail {

/// The largest differences of two runs' samples (LoopSample or ChainSample) on their common output
/// samples; `position` gives a sample's end-effector position (p_wc, or the tool's on a chain).
template <class Sample, class Position>
PlantDifference compare_samples(const std::vector<Sample>& a, const std::vector<Sample>& b, Position position) {
  PlantDifference out;
  out.samples = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < out.samples; ++i) {
    const Sample &x = a[i], &y = b[i];
    out.max_abs_dq = std::max(out.max_abs_dq, (x.q - y.q).cwiseAbs().maxCoeff());
    out.max_abs_ddq = std::max(out.max_abs_ddq, (x.dq - y.dq).cwiseAbs().maxCoeff());
    out.max_abs_ds = out.max_abs_ds.cwiseMax((x.s - y.s).cwiseAbs());
    out.max_abs_dp_wc = std::max(out.max_abs_dp_wc, (position(x) - position(y)).norm());
    if constexpr (requires { x.p_wo_hat; }) {
      out.max_dp_wo_hat = std::max(out.max_dp_wo_hat, (x.p_wo_hat - y.p_wo_hat).norm());
      out.max_ddp_wo_hat = std::max(out.max_ddp_wo_hat, (x.dp_wo_hat - y.dp_wo_hat).norm());
    }
    if (i + 1 == out.samples) {
      out.final_abs_ds = (x.s - y.s).cwiseAbs();
      out.final_abs_dq = (x.q - y.q).cwiseAbs().maxCoeff();
    }
  }
  return out;
}

/// The first `contact_lost` event, or a negative time when there is none.
inline double first_contact_lost(const std::vector<Event>& events) {
  for (const Event& e : events) {
    if (e.kind == EventKind::contact_lost) return e.t;
  }
  return -1.0;
}

/// summary.json's `mujoco`: the version, the settings of the scenario's model and MuJoCo's warnings.
nlohmann::ordered_json mujoco_settings(const Scenario& sc, const MujocoScene& P, const MujocoWarningReport& info);
/// The same from the MuJoCo options and the contact the scenario's wall names.
nlohmann::ordered_json mujoco_settings(const MujocoOptions& options, ContactModel scenario_contact, const MujocoScene& P,
                                       const MujocoWarningReport& info);

/// summary.json's `comparison_with_analytic` of a MuJoCo run `r` against its analytic twin (a
/// SimulationResult or a ChainSimulationResult): the differences, the analytic run's smallest F_x,
/// both runs' first loss of contact and, for the estimated loop, the estimates' differences.
template <class Result>
nlohmann::ordered_json comparison(const Scenario& sc, const PlantDifference& dif, const Result& r, const Result& analytic) {
  using J = nlohmann::ordered_json;
  auto pair = [](const Vec2& v) { return J{v[0], v[1]}; };
  J cmp;
  cmp["analytic_status"] = to_string(analytic.status);
  cmp["analytic_wall_contact"] = to_string(sc.plant.wall.contact);
  cmp["samples_compared"] = dif.samples;
  cmp["max_abs_dq"] = dif.max_abs_dq;
  cmp["max_abs_ddq"] = dif.max_abs_ddq;
  cmp["max_abs_ds"] = pair(dif.max_abs_ds);
  cmp["max_abs_dp_wc"] = dif.max_abs_dp_wc;
  cmp["final_abs_dq"] = dif.final_abs_dq;
  cmp["final_abs_ds"] = pair(dif.final_abs_ds);
  double min_Fx_analytic = INFINITY;
  for (const auto& s : analytic.samples) min_Fx_analytic = std::min(min_Fx_analytic, s.F[0]);
  cmp["analytic_min_Fx"] = analytic.samples.empty() ? J() : J(min_Fx_analytic);
  const double lost_mj = first_contact_lost(r.events), lost_an = first_contact_lost(analytic.events);
  cmp["contact_lost_t"] = lost_mj >= 0 ? J(lost_mj) : J();
  cmp["analytic_contact_lost_t"] = lost_an >= 0 ? J(lost_an) : J();
  // The estimated loop: how far apart the two plants' estimates are, and the analytic observer's
  // report beside this run's `observer`.
  if (r.observer && analytic.observer) {
    cmp["max_dp_wo_hat"] = dif.max_dp_wo_hat;
    cmp["max_ddp_wo_hat"] = dif.max_ddp_wo_hat;
    cmp["analytic_observer"] = observer_summary(*analytic.observer);
  }
  return cmp;
}

/// `summary` with plant, `mujoco` and `comparison_with_analytic` inserted before the resolved
/// scenario, so that the file reads top-down.
nlohmann::ordered_json with_mujoco_sections(const nlohmann::ordered_json& summary, nlohmann::ordered_json mujoco,
                                            nlohmann::ordered_json comparison);

}  // namespace visforce::mujoco_detail
