// sensing: the sampled controller, the camera, the force sensor and the torque limits of the loop as
// it runs on hardware. Absent, the loop is the paper's continuous one.
#include <cmath>
#include <string>
#include <utility>

#include "io/scenario_sections.hpp"
#include "visforce/sim/sensing.hpp"

namespace visforce::scenario_io {

namespace {

// The problems SensingOptions' own rules find among `fields`, each under the key of `s` (a
// sub-section's key is the part after its prefix).
void report_sensing_problems(Section& s, const SensingOptions& o, const std::string& prefix) {
  for (const OptionProblem& p : sensing_problems(o)) {
    const std::string field = p.field;
    if (field.rfind(prefix, 0) != 0) continue;
    const std::string key = field.substr(prefix.size());
    if (!prefix.empty() && key.find('.') != std::string::npos) continue;
    if (prefix.empty() && (key.rfind("camera.", 0) == 0 || key.rfind("force_sensor.", 0) == 0)) continue;
    s.problem(key, format_shortest(p.value), p.rule);
  }
}

}  // namespace

void read_sensing(Section& top, Scenario& sc) {
  Section s(top.get("sensing"), "sensing", top.problems(),
            {"control_rate", "camera", "force_sensor", "torque_limit", "seed", "divergence_rate"}, false);
  if (!s.present()) return;
  SensingOptions o;
  o.control_rate = s.number("control_rate", o.control_rate);
  Section c(s.get("camera"), "sensing.camera", s.problems(), {"rate", "latency", "noise", "quantization", "dropout"},
            false);
  CameraSensing& cam = o.camera;
  cam.rate = c.number("rate", cam.rate);
  cam.latency = c.number("latency", cam.latency);
  cam.noise = c.number("noise", cam.noise);
  cam.quantization = c.number("quantization", cam.quantization);
  cam.dropout = c.number("dropout", cam.dropout);
  c.finish();
  Section f(s.get("force_sensor"), "sensing.force_sensor", s.problems(), {"latency", "noise", "cutoff"}, false);
  ForceSensing& fs = o.force_sensor;
  fs.latency = f.number("latency", fs.latency);
  fs.noise = f.number("noise", fs.noise);
  fs.cutoff = f.number("cutoff", fs.cutoff);
  f.finish();
  if (auto v = s.pair("torque_limit", true)) o.torque_limit = vec(*v);
  if (const auto seed = s.number("seed")) {
    // 2^53: every whole number up to it is a double, so the seed reads back as written.
    if (*seed != std::floor(*seed) || *seed < 0 || *seed > 0x1p53) {
      s.problem("seed", format_shortest(*seed), "must be a whole number in [0, 2^53]");
    } else {
      o.seed = static_cast<std::uint64_t>(*seed);
    }
  }
  o.divergence_rate = s.number("divergence_rate", o.divergence_rate);
  report_sensing_problems(s, o, "");
  report_sensing_problems(c, o, "camera.");
  report_sensing_problems(f, o, "force_sensor.");
  // Each frame is kept for the run: bound their number as the output samples are.
  if (o.camera.rate > 0 && sc.simulation.duration > 0 && sc.simulation.duration * o.camera.rate > 1e8) {
    c.problem("rate", format_shortest(o.camera.rate), "gives more than 1e8 frames over the duration");
  }
  if (o.control_rate > 0 && sc.simulation.duration > 0 && sc.simulation.duration * o.control_rate > 1e9) {
    s.problem("control_rate", format_shortest(o.control_rate), "gives more than 1e9 ticks over the duration");
  }
  // The MuJoCo plant ticks at a step end: the control period must be a whole number of steps.
  if (sc.plant_kind == SimulationPlant::mujoco) {
    if (std::string problem = mujoco_timestep_problem(o, sc.mujoco.timestep); !problem.empty()) {
      top.problems().push_back(std::move(problem));
    }
  }
  s.finish();
  sc.sensing = o;
}

}  // namespace visforce::scenario_io
