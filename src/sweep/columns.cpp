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

// The scalar fields of summary.json that a row holds, as paths into it.
const std::vector<std::string>& summary_columns() {
  static const std::vector<std::string> names = {
      "final.t",        "final.q[0]",      "final.q[1]",         "final.s[0]",      "final.s[1]",
      "final.xi[0]",    "final.xi[1]",     "max_abs_dq",         "max_abs_tau",     "min_abs_det_J",
      "min_Fx",         "V_initial",       "V_final",            "V_max_increase",  "supply_integral",
      "passivity_residual", "z_energy",    "w_energy",           "empirical_l2_gain", "samples",
      "steps",          "rhs_evaluations", "events"};
  return names;
}

// The certificate's scalars, for each loop.
const std::vector<std::string>& certificate_fields() {
  static const std::vector<std::string> names = {
      "run_status",           "K_min_eig",          "empirical_l2_gain",  "z_energy",
      "w_energy",             "V_initial",          "trajectory_gamma_min", "trajectory_P_min_eig",
      "region_gamma_min",     "region_P_min_eig",   "region_min_abs_det_J", "region_points_not_certifiable"};
  return names;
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

std::size_t certificate_columns() { return 2 * certificate_fields().size(); }

std::size_t result_columns(const SweepSpec& spec) {
  return summary_columns().size() + (spec.certify ? certificate_columns() : 0);
}

void append_summary(std::string& out, const nlohmann::ordered_json& j, std::size_t events) {
  const auto& fin = j["final"];
  const nlohmann::ordered_json finals[] = {fin["t"],     fin["q"][0],  fin["q"][1], fin["s"][0],
                                            fin["s"][1], fin["xi"][0], fin["xi"][1]};
  for (const auto& v : finals) {
    out += ',';
    append_json_scalar(out, v);
  }
  // The rest are top-level fields, but for the last: the event count.
  for (std::size_t k = std::size(finals); k + 1 < summary_columns().size(); ++k) {
    out += ',';
    append_json_scalar(out, j[summary_columns()[k]]);
  }
  out += ',';
  out += std::to_string(events);
}

void append_certificate(std::string& out, const LoopCertificate& c) {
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
  append_exact(out, c.region.min_abs_det_J);
  out += ',';
  out += std::to_string(c.region.not_certifiable);
}

}  // namespace sweep_detail

std::vector<std::string> sweep_columns(const SweepSpec& spec) {
  std::vector<std::string> c = {"index"};
  for (const auto& g : spec.grid) c.push_back(g.key);
  for (const auto& r : spec.random) c.push_back(r.key);
  c.push_back("status");
  for (const auto& s : sweep_detail::summary_columns()) c.push_back(s);
  if (spec.certify) {
    for (const char* loop : {"known", "unknown"}) {
      for (const auto& f : sweep_detail::certificate_fields()) c.push_back(std::string("certificate.") + loop + "." + f);
    }
  }
  c.push_back("message");
  return c;
}

}  // namespace visforce
