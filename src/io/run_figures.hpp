#pragma once
// summary.json's figures of a run, in their order, for the two-link arm's run (output.cpp) and a URDF
// arm's (chain_output.cpp, spatial_output.cpp), and their per-joint columns.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace visforce {
struct Scenario;
struct SensingReport;
}  // namespace visforce

namespace visforce::io_detail {

struct RunFigures {
  bool empty = true;         ///< no sample: the extrema are null
  double max_abs_dq = 0, max_abs_tau = 0;
  const char* singular_key;  ///< min_abs_det_J, or min_manipulability on a chain
  double min_singular = 0, min_Fx = 0;
  double V_initial = 0, V_final = 0, V_max_increase = 0;
  double supply = 0, z_energy = 0, w_energy = 0;  ///< the integrals of uᵀν, ‖z‖², ‖w‖²
  std::uint64_t samples = 0, steps = 0, rhs_evaluations = 0;
};

/// name1 .. name<n>: a column per joint.
inline void joint_columns(std::vector<std::string>& out, const char* name, int n) {
  for (int i = 1; i <= n; ++i) out.push_back(name + std::to_string(i));
}

/// summary.json's head of a URDF arm's run: scenario, status, version and the arm (urdf, dof, joints).
template <class Model>
void put_arm_run_head(nlohmann::ordered_json& j, const std::string& scenario, const char* status, const char* version,
                      const Model& model) {
  j["scenario"] = scenario;
  j["status"] = status;
  j["visforce_version"] = version;
  j["arm"] = {{"urdf", model.description().urdf.string()},
              {"dof", model.dof()},
              {"joints", model.joint_names()}};
}

/// Lemma 1's residual V(T) − V(0) − ∫uᵀν and the measured L2 gain √(∫‖z‖² / ∫‖w‖²) with the rest.
inline void put_run_figures(nlohmann::ordered_json& j, const RunFigures& f) {
  using J = nlohmann::ordered_json;
  j["max_abs_dq"] = f.max_abs_dq;
  j["max_abs_tau"] = f.max_abs_tau;
  j[f.singular_key] = f.empty ? J() : J(f.min_singular);
  j["min_Fx"] = f.empty ? J() : J(f.min_Fx);
  j["V_initial"] = f.V_initial;
  j["V_final"] = f.V_final;
  j["V_max_increase"] = f.V_max_increase;
  j["supply_integral"] = f.supply;
  j["passivity_residual"] = f.V_final - f.V_initial - f.supply;
  j["z_energy"] = f.z_energy;
  j["w_energy"] = f.w_energy;
  j["empirical_l2_gain"] = f.w_energy > 0 ? J(std::sqrt(f.z_energy / f.w_energy)) : J();
  j["samples"] = f.samples;
  j["steps"] = f.steps;
  j["rhs_evaluations"] = f.rhs_evaluations;
}

/// summary.json's `sensing`: the sampled loop's counts (output.cpp).
nlohmann::ordered_json sensing_summary(const Scenario& scenario, const SensingReport& report);
/// The same from the plant and the camera's source.
nlohmann::ordered_json sensing_summary(const SensingReport& report, SimulationPlant plant, CameraSource source);

}  // namespace visforce::io_detail
