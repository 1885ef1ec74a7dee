// The rules of SensingOptions, checked once where a sampled loop is built, never per tick.
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"
#include "visforce/sim/sensing.hpp"

namespace visforce {

std::vector<OptionProblem> sensing_problems(const SensingOptions& o) {
  std::vector<OptionProblem> out;
  const auto rule = [&](const char* field, double v, bool ok, const char* text) {
    if (std::isnan(v) || !ok) out.push_back({field, v, text});
  };
  const auto finite_positive = [&](const char* field, double v) {
    rule(field, v, std::isfinite(v) && v > 0, "must be finite and > 0");
  };
  const auto non_negative = [&](const char* field, double v) {
    rule(field, v, std::isfinite(v) && v >= 0, "must be finite and >= 0");
  };
  finite_positive("control_rate", o.control_rate);
  finite_positive("camera.rate", o.camera.rate);
  non_negative("camera.latency", o.camera.latency);
  non_negative("camera.noise", o.camera.noise);
  non_negative("camera.quantization", o.camera.quantization);
  rule("camera.dropout", o.camera.dropout, o.camera.dropout >= 0 && o.camera.dropout < 1, "must be in [0, 1)");
  non_negative("force_sensor.latency", o.force_sensor.latency);
  if (std::isfinite(o.control_rate) && o.control_rate > 0 && std::isfinite(o.force_sensor.latency) &&
      o.force_sensor.latency >= 0) {
    // A whole number of periods, to the schedule's tolerance.
    const double periods = o.force_sensor.latency * o.control_rate;
    if (std::abs(periods - std::round(periods)) > kScheduleTolerance * o.control_rate) {
      out.push_back({"force_sensor.latency", o.force_sensor.latency,
                     "must be a whole number of control periods (1 / control_rate)"});
    }
  }
  non_negative("force_sensor.noise", o.force_sensor.noise);
  non_negative("force_sensor.cutoff", o.force_sensor.cutoff);
  rule("divergence_rate", o.divergence_rate, std::isfinite(o.divergence_rate) && o.divergence_rate > 0,
       "must be finite and > 0");
  rule("torque_limit[0]", o.torque_limit[0], o.torque_limit[0] > 0, "must be > 0 (.inf: no limit)");
  rule("torque_limit[1]", o.torque_limit[1], o.torque_limit[1] > 0, "must be > 0 (.inf: no limit)");
  return out;
}

std::string mujoco_timestep_problem(const SensingOptions& o, double h) {
  if (!(o.control_rate > 0 && std::isfinite(o.control_rate) && h > 0)) return {};
  const double per_tick = 1.0 / (o.control_rate * h);
  if (std::round(per_tick) >= 1.0 && std::abs(per_tick - std::round(per_tick)) <= 1e-9 * per_tick) return {};
  return "simulation.mujoco_timestep = " + format_shortest(h) + ": must divide the control period 1/sensing.control_rate = " +
         format_shortest(1.0 / o.control_rate) + " s (a whole number of MuJoCo steps per tick)";
}

void check(const SensingOptions& o) {
  const std::vector<OptionProblem> problems = sensing_problems(o);
  if (problems.empty()) return;
  std::string message;
  for (std::size_t i = 0; i < problems.size(); ++i) {
    message += (i ? "; sensing." : "sensing.") + std::string(problems[i].field) + " = " +
               format_shortest(problems[i].value) + ": " + problems[i].rule;
  }
  throw std::invalid_argument(message);
}

}  // namespace visforce
