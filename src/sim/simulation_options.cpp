// The rules of SimulationOptions, checked once at the entry of a simulation, never per step.
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/format.hpp"
#include "visforce/sim/simulation.hpp"

namespace visforce {

std::vector<OptionProblem> option_problems(const SimulationOptions& o) {
  std::vector<OptionProblem> out;
  const auto positive = [&](const char* field, double v) {
    if (!std::isfinite(v)) {
      out.push_back({field, v, "must be finite"});
    } else if (!(v > 0)) {
      out.push_back({field, v, "must be > 0"});
    }
  };
  positive("duration", o.duration);
  positive("output_rate", o.output_rate);
  positive("rtol", o.rtol);
  positive("atol", o.atol);
  positive("step", o.step);
  positive("singular_det", o.singular_det);
  if (o.max_steps == 0) out.push_back({"max_steps", 0.0, "must be > 0"});
  return out;
}

void check(const SimulationOptions& o) {
  const std::vector<OptionProblem> problems = option_problems(o);
  if (problems.empty()) return;
  std::string message = "SimulationOptions:";
  for (std::size_t i = 0; i < problems.size(); ++i) {
    message += (i ? "; " : " ") + std::string(problems[i].field) + " = " + format_shortest(problems[i].value) +
               ": " + problems[i].rule;
  }
  throw std::invalid_argument(message);
}

}  // namespace visforce
