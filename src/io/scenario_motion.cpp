// The disturbance w of (21): the target's motion and the force d on the end-effector.
#include <string>

#include "io/scenario_sections.hpp"

namespace visforce::scenario_io {
void read_interval(Section& s, double duration, std::array<double, 2>& out) {
  out = {0.0, duration};
  const std::string rule = s.rule("interval", "must satisfy 0 <= t0 < t1");
  if (auto v = s.pair("interval", Default::text("[0, simulation.duration]"))) {
    if (!((*v)[0] >= 0 && (*v)[1] > (*v)[0])) s.problem("interval", show_pair(*v), rule);
    out = *v;
  }
}

namespace {

// target.appearance: the disc the rendered camera sees (read for any camera, used by the rendered one).
void read_appearance(Section& target, TargetAppearance& a) {
  Section s(target.get("appearance"), "target.appearance", target.problems(),
            {{"radius", "m", "the target disc's radius"}, {"colour", kNoUnit, "the disc's RGB colour"}}, false);
  a.radius = s.number("radius", a.radius, {{kPositive.ok, "must be > 0 (the disc's radius in m)"}});
  constexpr Rule unit_interval{[](double v) { return v >= 0 && v <= 1; }, "must lie in [0, 1] (RGB)"};
  if (auto c = s.list("colour", 3, a.colour, {unit_interval})) {
    for (std::size_t i = 0; i < 3; ++i) a.colour[i] = (*c)[i];
  }
  s.finish();
}

}  // namespace

void read_target(Section& top, Scenario& sc) {
  Section s(top.get("target"), "target", top.problems(),
            {{"motion", kNoUnit, "static; line: at a constant velocity during interval; sine: about position"},
             {"position", "m", "p_wo in Σ_w: static, where it stands; line, where it is at t = 0; sine, the centre"},
             {"velocity", "m/s", "line: the velocity while it moves"},
             {"interval", "s", "line: [t0, t1), when it moves; it rests outside"},
             {"amplitude", "m", "sine: p = position + amplitude sin(2 pi frequency t)"},
             {"frequency", "Hz", "sine: the frequency"},
             {"appearance", kNoUnit, "how the rendered camera sees the target: a flat disc on its plane"}});
  TargetMotion& m = sc.plant.target;
  const auto kind = s.choice("motion", m.kind);
  if (auto v = s.required_pair("position")) m.position = vec(*v);
  if (kind) m.kind = *kind;
  // Keys of another motion are refused, not ignored; with an unknown motion, none is judged.
  const auto only_with = [&](const char* key, TargetMotionKind motion) {
    return s.rule(key, std::string("only allowed with motion: ") + to_string(motion));
  };
  const std::string line_only = only_with("velocity", TargetMotionKind::line);
  only_with("interval", TargetMotionKind::line);
  const std::string sine_only = only_with("amplitude", TargetMotionKind::sine);
  only_with("frequency", TargetMotionKind::sine);
  auto refuse = [&](const char* key, const std::string& rule) {
    if (kind && s.has(key)) s.problem(key, show(s.get(key)), rule);
  };
  if (kind == TargetMotionKind::line) {
    if (auto v = s.required_pair("velocity")) m.velocity = vec(*v);
    read_interval(s, sc.simulation.duration, m.interval);
  } else {
    refuse("velocity", line_only);
    refuse("interval", line_only);
  }
  if (kind == TargetMotionKind::sine) {
    if (auto v = s.required_pair("amplitude")) m.amplitude = vec(*v);
    if (auto v = s.required_number("frequency", {kPositive})) m.frequency = *v;
  } else {
    refuse("amplitude", sine_only);
    refuse("frequency", sine_only);
  }
  read_appearance(s, sc.vision.appearance);
  s.finish();
}

void read_disturbance(Section& top, Scenario& sc) {
  Section s(top.get("disturbance"), "disturbance", top.problems(),
            {{"force", "N", "d: the force on the end-effector (3)"},
             {"interval", "s", "[t0, t1), when it acts"},
             {"frequency", "Hz", "0: a constant force; else force sin(2 pi frequency t)"}},
            false);
  if (s.present()) {
    Disturbance& d = sc.plant.disturbance;
    sc.has_disturbance = true;
    if (auto v = s.required_pair("force")) d.force = vec(*v);
    read_interval(s, sc.simulation.duration, d.interval);
    d.frequency = s.number("frequency", d.frequency, {{kNonNegative.ok, "must be >= 0 (0: a constant force)"}});
  }
  s.finish();
}

}  // namespace visforce::scenario_io
