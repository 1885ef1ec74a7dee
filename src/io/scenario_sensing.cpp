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
            {{"control_rate", "Hz", "the controller ticks at t_k = k / control_rate and holds its torque"},
             {"camera", kNoUnit, "the camera's frames"},
             {"force_sensor", kNoUnit, "the force sensor's readings"},
             {"torque_limit", "N m", "each |tau_i| clipped to it; with arm.urdf one per joint, or urdf: its effort limits"},
             {"seed", kNoUnit, "every noise draw and dropout comes from it"},
             {"divergence_rate", "rad/s", "a joint rate above it stops the run (event diverged, status failed)"}},
            false);
  // SensingOptions' own rules (sensing_problems of sim, their one home) are reported below, after the
  // reader's: recorded here with the text sim states.
  const char* const finite_positive = "must be finite and > 0";
  const char* const finite_non_negative = "must be finite and >= 0";
  s.rule("control_rate", finite_positive);
  if (!s.present()) return;
  SensingOptions o;
  o.control_rate = s.number("control_rate", o.control_rate);
  Section c(s.get("camera"), "sensing.camera", s.problems(),
            {{"rate", "Hz", "frame j is captured at t_j = j / rate"},
             {"latency", "s", "frame j reaches the controller at t_j + latency"},
             {"noise", "px", "the standard deviation of Gaussian noise on f_x and f_y of each frame"},
             {"quantization", "px", "f rounded to the nearest multiple after the noise (0: none)"},
             {"dropout", kNoUnit, "the probability that a frame is lost (frame 0 never is)"}},
            false);
  c.rule("rate", finite_positive);
  for (const char* key : {"latency", "noise", "quantization"}) c.rule(key, finite_non_negative);
  c.rule("dropout", "must be in [0, 1)");
  CameraSensing& cam = o.camera;
  cam.rate = c.number("rate", cam.rate);
  cam.latency = c.number("latency", cam.latency);
  cam.noise = c.number("noise", cam.noise);
  cam.quantization = c.number("quantization", cam.quantization);
  cam.dropout = c.number("dropout", cam.dropout);
  c.finish();
  Section f(s.get("force_sensor"), "sensing.force_sensor", s.problems(),
            {{"latency", "s", "the readings' delay, a whole number of control periods"},
             {"noise", "N", "Gaussian noise on each component of each reading"},
             {"cutoff", "Hz", "a first-order low-pass discretised at the control rate (0: none)"}},
            false);
  for (const char* key : {"latency", "noise", "cutoff"}) f.rule(key, finite_non_negative);
  f.rule("latency", "must be a whole number of control periods (1 / control_rate)");
  ForceSensing& fs = o.force_sensor;
  fs.latency = f.number("latency", fs.latency);
  fs.noise = f.number("noise", fs.noise);
  fs.cutoff = f.number("cutoff", fs.cutoff);
  f.finish();
  s.rule("torque_limit", "must be > 0 (.inf: no limit)");
  if (sc.urdf_arm) {
    read_urdf_torque_limit(s, sc);
  } else if (auto v = s.pair("torque_limit", Default::text("[.inf, .inf]: no limit"), {}, true)) {
    o.torque_limit = vec(*v);
  }
  const Default seed_default(static_cast<double>(o.seed));
  s.note("seed", "whole number in [0, 2^53]", seed_default);
  // 2^53: every whole number up to it is a double, so the seed reads back as written.
  const std::string whole_seed = s.rule("seed", "must be a whole number in [0, 2^53]");
  if (const auto seed = s.number("seed", seed_default)) {
    if (*seed != std::floor(*seed) || *seed < 0 || *seed > 0x1p53) {
      s.problem("seed", format_shortest(*seed), whole_seed);
    } else {
      o.seed = static_cast<std::uint64_t>(*seed);
    }
  }
  s.rule("divergence_rate", finite_positive);
  o.divergence_rate = s.number("divergence_rate", o.divergence_rate);
  report_sensing_problems(s, o, "");
  report_sensing_problems(c, o, "camera.");
  report_sensing_problems(f, o, "force_sensor.");
  // Each frame is kept for the run: bound their number as the output samples are.
  const std::string too_many_frames = c.rule("rate", "gives more than 1e8 frames over the duration");
  if (o.camera.rate > 0 && sc.simulation.duration > 0 && sc.simulation.duration * o.camera.rate > 1e8) {
    c.problem("rate", format_shortest(o.camera.rate), too_many_frames);
  }
  const std::string too_many_ticks = s.rule("control_rate", "gives more than 1e9 ticks over the duration");
  if (o.control_rate > 0 && sc.simulation.duration > 0 && sc.simulation.duration * o.control_rate > 1e9) {
    s.problem("control_rate", format_shortest(o.control_rate), too_many_ticks);
  }
  // The MuJoCo plant ticks at a step end: the control period must be a whole number of steps.
  top.rule("simulation.mujoco_timestep",
           "with sensing and plant mujoco: must divide the control period 1/sensing.control_rate (a whole number "
           "of MuJoCo steps per tick)");
  if (sc.plant_kind == SimulationPlant::mujoco) {
    if (std::string problem = mujoco_timestep_problem(o, sc.mujoco.timestep); !problem.empty()) {
      top.problems().push_back(std::move(problem));
    }
  }
  s.finish();
  sc.sensing = o;
}

}  // namespace visforce::scenario_io
