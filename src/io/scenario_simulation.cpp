// simulation: the integrator, the output grid and the plant a run uses.
#include <algorithm>
#include <string>

#include "io/scenario_sections.hpp"

namespace visforce::scenario_io {

void report_option_problems(Section& s, const SimulationOptions& o, std::initializer_list<const char*> fields) {
  for (const OptionProblem& p : option_problems(o)) {
    if (std::any_of(fields.begin(), fields.end(), [&](const char* f) { return std::string(f) == p.field; })) {
      s.problem(p.field, format_shortest(p.value), p.rule);
    }
  }
}

void read_simulation(Section& top, Scenario& sc) {
  Section s(top.get("simulation"), "simulation", top.problems(),
            {"duration", "output_rate", "integrator", "rtol", "atol", "step", "plant", "mujoco_timestep",
             "mujoco_integrator"});
  SimulationOptions& o = sc.simulation;
  if (auto v = s.required_number("duration")) o.duration = *v;
  o.output_rate = s.number("output_rate", o.output_rate);
  if (o.duration > 0 && o.output_rate > 0 && o.duration * o.output_rate > 1e8) {
    s.problem("output_rate", format_shortest(o.output_rate), "gives more than 1e8 samples over the duration");
  }
  if (auto c = s.choice("integrator", o.integrator)) o.integrator = *c;
  o.rtol = s.number("rtol", o.rtol);
  // SimulationOptions asks rtol > 0; a relative tolerance of 1 or more would accept any step.
  if (o.rtol >= 1) s.problem("rtol", format_shortest(o.rtol), "must be in (0, 1)");
  o.atol = s.number("atol", o.atol);
  o.step = s.number("step", o.step);
  if (o.integrator == Integrator::rk4 && o.step > 0 && o.duration > 0 && o.duration / o.step > 1e9) {
    s.problem("step", format_shortest(o.step), "needs more than 1e9 steps over the duration");
  }
  report_option_problems(s, o, {"duration", "output_rate", "rtol", "atol", "step"});
  if (auto c = s.choice("plant", sc.plant_kind)) sc.plant_kind = *c;
  MujocoOptions& mj = sc.mujoco;
  mj.timestep = s.number("mujoco_timestep", mj.timestep);
  require(s, "mujoco_timestep", mj.timestep, mj.timestep > 0 && mj.timestep <= 0.01, "must be in (0, 0.01] s");
  if (mj.timestep > 0 && o.duration > 0 && o.duration / mj.timestep > 1e9) {
    s.problem("mujoco_timestep", format_shortest(mj.timestep), "needs more than 1e9 steps over the duration");
  }
  if (auto c = s.choice("mujoco_integrator", mj.integrator)) mj.integrator = *c;
  // MuJoCo's frictionless contact pushes along the wall's normal only: it has no tangential spring.
  if (sc.plant_kind == SimulationPlant::mujoco && sc.plant.wall.stiffness[1] != 0.0) {
    s.problem("plant", to_string(SimulationPlant::mujoco),
              "needs wall.stiffness[1] = 0 (is " + format_shortest(sc.plant.wall.stiffness[1]) +
                  "): MuJoCo's frictionless contact has no tangential stiffness k_ey");
  }
  s.finish();
}

}  // namespace visforce::scenario_io
