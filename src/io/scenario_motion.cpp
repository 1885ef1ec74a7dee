// The disturbance w of (21): the target's motion and the force d on the end-effector.
#include <string>

#include "io/scenario_sections.hpp"

namespace visforce::scenario_io {
namespace {

// [t0, t1) at `interval`; all of [0, duration] when absent.
void read_interval(Section& s, double duration, std::array<double, 2>& out) {
  out = {0.0, duration};
  if (auto v = s.pair("interval")) {
    if (!((*v)[0] >= 0 && (*v)[1] > (*v)[0])) s.problem("interval", show_pair(*v), "must satisfy 0 <= t0 < t1");
    out = *v;
  }
}

// target.appearance: the disc the rendered camera sees (read for any camera, used by the rendered one).
void read_appearance(Section& target, TargetAppearance& a) {
  Section s(target.get("appearance"), "target.appearance", target.problems(), {"radius", "colour"}, false);
  a.radius = s.number("radius", a.radius);
  require(s, "radius", a.radius, a.radius > 0, "must be > 0 (the disc's radius in m)");
  if (auto c = s.list("colour", 3)) {
    for (std::size_t i = 0; i < 3; ++i) {
      const double v = (*c)[i];
      if (!(v >= 0 && v <= 1)) {
        s.problem("colour[" + std::to_string(i) + "]", format_shortest(v), "must lie in [0, 1] (RGB)");
      }
      a.colour[i] = v;
    }
  }
  s.finish();
}

}  // namespace

void read_target(Section& top, Scenario& sc) {
  Section s(top.get("target"), "target", top.problems(),
            {"motion", "position", "velocity", "interval", "amplitude", "frequency", "appearance"});
  TargetMotion& m = sc.plant.target;
  const auto kind = s.choice("motion", m.kind);
  if (auto v = s.required_pair("position")) m.position = vec(*v);
  if (kind) m.kind = *kind;
  // Keys of another motion are refused, not ignored; with an unknown motion, none is judged.
  auto only_for = [&](const char* key, TargetMotionKind motion) {
    if (kind && s.has(key)) {
      s.problem(key, show(s.get(key)), std::string("only allowed with motion: ") + to_string(motion));
    }
  };
  if (kind == TargetMotionKind::line) {
    if (auto v = s.required_pair("velocity")) m.velocity = vec(*v);
    read_interval(s, sc.simulation.duration, m.interval);
  } else {
    only_for("velocity", TargetMotionKind::line);
    only_for("interval", TargetMotionKind::line);
  }
  if (kind == TargetMotionKind::sine) {
    if (auto v = s.required_pair("amplitude")) m.amplitude = vec(*v);
    if (auto v = s.required_number("frequency")) {
      require(s, "frequency", *v, *v > 0, "must be > 0");
      m.frequency = *v;
    }
  } else {
    only_for("amplitude", TargetMotionKind::sine);
    only_for("frequency", TargetMotionKind::sine);
  }
  read_appearance(s, sc.vision.appearance);
  s.finish();
}

void read_disturbance(Section& top, Scenario& sc) {
  Section s(top.get("disturbance"), "disturbance", top.problems(), {"force", "interval", "frequency"}, false);
  if (s.present()) {
    Disturbance& d = sc.plant.disturbance;
    sc.has_disturbance = true;
    if (auto v = s.required_pair("force")) d.force = vec(*v);
    read_interval(s, sc.simulation.duration, d.interval);
    d.frequency = s.number("frequency", d.frequency);
    require(s, "frequency", d.frequency, d.frequency >= 0, "must be >= 0 (0: a constant force)");
  }
  s.finish();
}

}  // namespace visforce::scenario_io
