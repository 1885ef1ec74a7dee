// sweep.csv's columns and the formatting of a row's result fields.
#include "sweep/columns.hpp"

#include <iterator>
#include <optional>
#include <vector>

#include "core/format.hpp"
#include "sweep/text.hpp"
#include "visforce/sweep/sweep_run.hpp"

namespace visforce {
namespace sweep_detail {
namespace {

// The scalar fields of summary.json that a row holds, as paths into it (the last, `events`, is the
// run's event count): one final.q[i] and final.xi[i] per joint of the sweep's arm, and a URDF arm's
// min_manipulability for the two-link arm's min_abs_det_J.
std::vector<std::string> summary_columns(const SweepSpec& spec) {
  const int n = spec.urdf_dof ? spec.urdf_dof : 2;
  std::vector<std::string> names = {"final.t"};
  for (int i = 0; i < n; ++i) names.push_back("final.q[" + std::to_string(i) + "]");
  names.insert(names.end(), {"final.s[0]", "final.s[1]"});
  for (int i = 0; i < n; ++i) names.push_back("final.xi[" + std::to_string(i) + "]");
  names.insert(names.end(), {"max_abs_dq", "max_abs_tau", spec.urdf_dof ? "min_manipulability" : "min_abs_det_J",
                             "min_Fx", "V_initial", "V_final", "V_max_increase", "supply_integral",
                             "passivity_residual", "z_energy", "w_energy", "empirical_l2_gain", "samples", "steps",
                             "rhs_evaluations", "events"});
  return names;
}

// The certificate's scalars, for each loop; the region's smallest √det(J_y J_yᵀ) on a URDF arm.
std::vector<std::string> certificate_fields(const SweepSpec& spec) {
  return {"run_status",
          "K_min_eig",
          "empirical_l2_gain",
          "z_energy",
          "w_energy",
          "V_initial",
          "trajectory_gamma_min",
          "trajectory_P_min_eig",
          "region_gamma_min",
          "region_P_min_eig",
          spec.urdf_dof ? "region_min_manipulability" : "region_min_abs_det_J",
          "region_points_not_certifiable"};
}

// The value at a column's path ("final.q[2]", "min_Fx") in summary.json; null when absent.
nlohmann::ordered_json at_path(const nlohmann::ordered_json& j, const std::string& path) {
  const nlohmann::ordered_json* v = &j;
  std::size_t start = 0;
  while (start < path.size()) {
    const std::size_t dot = path.find('.', start);
    std::string step = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    std::size_t index = std::string::npos;
    if (const auto open = step.find('['); open != std::string::npos) {
      index = std::stoul(step.substr(open + 1));
      step.resize(open);
    }
    if (!v->is_object() || !v->contains(step)) return nullptr;
    v = &(*v)[step];
    if (index != std::string::npos) {
      if (!v->is_array() || index >= v->size()) return nullptr;
      v = &(*v)[index];
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return *v;
}

void append_json_scalar(std::string& out, const nlohmann::ordered_json& v) {
  if (v.is_null()) return;
  if (v.is_number_float()) {
    append_exact(out, v.get<double>());
  } else if (v.is_number()) {
    out += v.dump();
  } else if (v.is_boolean()) {
    out += v.get<bool>() ? "true" : "false";
  } else if (v.is_string()) {
    append_field(out, v.get<std::string>());
  }
}

void append_optional(std::string& out, const std::optional<double>& v) {
  if (v) append_exact(out, *v);
}

}  // namespace

std::string csv_header(const SweepSpec& spec) {
  std::string h;
  for (const auto& c : sweep_columns(spec)) {
    if (!h.empty()) h += ',';
    append_field(h, c);
  }
  return h + "\n";
}

std::size_t certificate_columns(const SweepSpec& spec) { return 2 * certificate_fields(spec).size(); }

std::size_t result_columns(const SweepSpec& spec) {
  return summary_columns(spec).size() + (spec.certify ? certificate_columns(spec) : 0);
}

void append_summary(std::string& out, const SweepSpec& spec, const nlohmann::ordered_json& j, std::size_t events) {
  const std::vector<std::string> names = summary_columns(spec);
  for (std::size_t k = 0; k + 1 < names.size(); ++k) {
    out += ',';
    append_json_scalar(out, at_path(j, names[k]));
  }
  out += ',';
  out += std::to_string(events);
}

namespace {

// One loop's fields, whatever the arm: `min_singular` is the region's smallest |det J_p| or
// √det(J_y J_yᵀ).
template <class Loop>
void append_loop(std::string& out, const Loop& c, double min_singular) {
  out += ',';
  out += to_string(c.run_status);
  out += ',';
  append_exact(out, c.K_min_eig);
  out += ',';
  append_optional(out, c.empirical_l2_gain);
  out += ',';
  append_exact(out, c.z_energy);
  out += ',';
  append_exact(out, c.w_energy);
  out += ',';
  append_exact(out, c.V_initial);
  out += ',';
  append_optional(out, c.trajectory.gamma_min());
  out += ',';
  append_optional(out, c.trajectory.P_min_eig);
  out += ',';
  append_optional(out, c.region.gamma_min());
  out += ',';
  append_optional(out, c.region.P_min_eig);
  out += ',';
  append_exact(out, min_singular);
  out += ',';
  out += std::to_string(c.region.not_certifiable);
}

}  // namespace

void append_certificate(std::string& out, const LoopCertificate& c) { append_loop(out, c, c.region.min_abs_det_J); }

#if VISFORCE_HAS_URDF
void append_certificate(std::string& out, const ChainLoopCertificate& c) {
  append_loop(out, c, c.region.min_manipulability);
}
#endif

}  // namespace sweep_detail

std::vector<std::string> sweep_columns(const SweepSpec& spec) {
  std::vector<std::string> c = {"index"};
  for (const auto& g : spec.grid) c.push_back(g.key);
  for (const auto& r : spec.random) c.push_back(r.key);
  c.push_back("status");
  for (const auto& s : sweep_detail::summary_columns(spec)) c.push_back(s);
  if (spec.certify) {
    for (const char* loop : {"known", "unknown"}) {
      for (const auto& f : sweep_detail::certificate_fields(spec)) c.push_back(std::string("certificate.") + loop + "." + f);
    }
  }
  c.push_back("message");
  return c;
}

}  // namespace visforce
