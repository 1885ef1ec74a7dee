// The disturbance w of (21): the target's motion and the force d on the end-effector.
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <yaml-cpp/yaml.h>

#include "io/scenario_sections.hpp"
#include "visforce/io/scenario_file.hpp"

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

// target.segments[i]: one piece of a path.
void read_segment(const YAML::Node& node, const std::string& path, Problems& problems, PathSegment& seg) {
  Section s(node, path, problems,
            {{"motion", kNoUnit, "static: rests; line: at a constant velocity; circle: about a centre"},
             {"duration", "s", "how long the segment lasts"},
             {"velocity", "m/s", "line: the velocity"},
             {"centre", "m", "circle: its centre, from where the segment starts"},
             {"angular_velocity", "rad/s", "circle: omega, > 0 turning from the plane's first axis towards its second"},
             {"turns", kNoUnit, "circle, instead of duration: duration = 2 pi turns / |omega|"}});
  s.note("motion", "one of " + enum_choices<PathSegmentKind>(), Default::required());
  if (!s.has("motion") && s.present()) s.missing("motion");
  const auto kind = s.choice("motion", seg.kind);
  if (kind) seg.kind = *kind;
  const auto only_with = [&](const char* key, PathSegmentKind motion) {
    return s.rule(key, std::string("only allowed with motion: ") + to_string(motion));
  };
  const std::string line_only = only_with("velocity", PathSegmentKind::line);
  const std::string circle_only = only_with("centre", PathSegmentKind::circle);
  only_with("angular_velocity", PathSegmentKind::circle);
  only_with("turns", PathSegmentKind::circle);
  const auto refuse = [&](const char* key, const std::string& rule) {
    if (kind && s.has(key)) s.problem(key, show(s.get(key)), rule);
  };
  constexpr Rule nonzero{[](double v) { return v != 0; }, "must not be 0"};
  if (kind == PathSegmentKind::line) {
    if (auto v = s.required_pair("velocity")) seg.velocity = vec(*v);
  } else {
    refuse("velocity", line_only);
  }
  const std::string one_of = s.rule("duration", "circle: exactly one of duration and turns");
  const std::string no_radius = s.rule("centre", "must not be [0, 0] (its length is the circle's radius)");
  if (kind == PathSegmentKind::circle) {
    if (auto v = s.required_pair("centre")) {
      seg.centre = vec(*v);
      if (seg.centre.isZero(0.0)) s.problem("centre", show_pair(*v), no_radius);
    }
    if (auto v = s.required_number("angular_velocity", {nonzero})) seg.angular_velocity = *v;
    const auto turns = s.number("turns", Default::text("none: duration"), {kPositive});
    const auto duration = s.number("duration", Default::text("required (circle: or turns)"), {kPositive});
    if (turns && duration) {
      s.problem("duration", show(s.get("duration")), one_of);
    } else if (turns) {
      if (seg.angular_velocity != 0) seg.duration = 2.0 * std::numbers::pi * *turns / std::abs(seg.angular_velocity);
    } else if (duration) {
      seg.duration = *duration;
    } else if (s.present() && !s.has("turns") && !s.has("duration")) {
      s.missing("duration", "required: or turns, with motion: circle");
    }
  } else {
    refuse("centre", circle_only);
    refuse("angular_velocity", circle_only);
    refuse("turns", circle_only);
    if (auto v = s.required_number("duration", {kPositive})) seg.duration = *v;
  }
  s.finish();
}

// target.segments: the path's pieces, at least one.
void read_segments(Section& s, TargetMotion& m) {
  s.note("segments", kListOfSections, Default::required());
  const YAML::Node list = s.get("segments");
  if (!list.IsDefined() || list.IsNull()) {
    s.missing("segments", "required with motion: path");
    return;
  }
  if (!list.IsSequence() || list.size() == 0) {
    s.problem("segments", show(list), "must be a list of one or more segments");
    return;
  }
  m.segments.assign(list.size(), PathSegment{});
  for (std::size_t i = 0; i < list.size(); ++i) {
    read_segment(list[i], s.key_path("segments") + "[" + std::to_string(i) + "]", s.problems(), m.segments[i]);
  }
}

}  // namespace

void read_target(Section& top, Scenario& sc) {
  Section s(top.get("target"), "target", top.problems(),
            {{"motion", kNoUnit, "static; line: at a constant velocity during interval; sine: about position; path: segments"},
             {"position", "m", "p_wo in Σ_w: static, where it stands; line and path, where it is at t = 0; sine, the centre"},
             {"velocity", "m/s", "line: the velocity while it moves"},
             {"interval", "s", "line: [t0, t1), when it moves; it rests outside"},
             {"amplitude", "m", "sine: p = position + amplitude sin(2 pi frequency t)"},
             {"frequency", "Hz", "sine: the frequency"},
             {"start", "s", "path: when its first segment starts; it rests at position before"},
             {"segments", kNoUnit, "path: its pieces, one after another, each starting where the one before ended"},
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
  const std::string path_only = only_with("start", TargetMotionKind::path);
  only_with("segments", TargetMotionKind::path);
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
  if (kind == TargetMotionKind::path || (!kind && schema_recording())) {
    m.start = s.number("start", m.start, {kNonNegative});
    read_segments(s, m);
    m.resolve_path();
  } else {
    refuse("start", path_only);
    refuse("segments", path_only);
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

namespace visforce {

TargetMotion target_motion_of(const nlohmann::ordered_json& target) {
  YAML::Node doc(YAML::NodeType::Map);
  doc["target"] = YAML::Load(target.dump());
  scenario_io::Problems problems;
  scenario_io::Section top(doc, "", problems, {{"target", scenario_io::kNoUnit, "the target's motion"}});
  Scenario sc;
  // A resolved section gives every interval: no duration stands in for an absent one.
  sc.simulation.duration = std::numeric_limits<double>::max();
  scenario_io::read_target(top, sc);
  top.finish();
  if (!problems.empty()) throw ScenarioError(problems);
  return sc.plant.target;
}

}  // namespace visforce
