#include "visforce/core/target.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace visforce {
namespace {

void add_breakpoint(double t, double duration, std::vector<double>& out) {
  if (t > 0.0 && t < duration) out.push_back(t);
}

// R(a) v: the plane's rotation by a.
Vec2 rotated(double a, const Vec2& v) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v[0] - s * v[1], s * v[0] + c * v[1]};
}

// The segment in effect at t (the last one once the path has ended); nullptr before the path starts.
const PathSegment* segment_at(const std::vector<PathSegment>& segments, double start, double t) {
  if (segments.empty() || t < start) return nullptr;
  for (const PathSegment& s : segments) {
    if (t < s.start_time + s.duration) return &s;
  }
  return &segments.back();
}

}  // namespace

Vec2 PathSegment::position_at(double t) const {
  const double tau = std::min(t - start_time, duration);
  switch (kind) {
    case PathSegmentKind::rest:
      return start_position;
    case PathSegmentKind::line:
      return start_position + velocity * tau;
    case PathSegmentKind::circle: {
      const Vec2 c = start_position + centre;
      return c + rotated(angular_velocity * tau, start_position - c);
    }
  }
  return start_position;
}

Vec2 PathSegment::velocity_at(double t) const {
  if (t >= start_time + duration) return Vec2::Zero();
  switch (kind) {
    case PathSegmentKind::rest:
      return Vec2::Zero();
    case PathSegmentKind::line:
      return velocity;
    case PathSegmentKind::circle: {
      // d/dt R(ω τ) r = ω R(ω τ + π/2) r.
      const Vec2 r = rotated(angular_velocity * (t - start_time), -centre);
      return angular_velocity * Vec2(-r[1], r[0]);
    }
  }
  return Vec2::Zero();
}

void TargetMotion::resolve_path() {
  double t = start;
  Vec2 p = position;
  for (PathSegment& s : segments) {
    s.start_time = t;
    s.start_position = p;
    p = s.position_at(t + s.duration);
    t += s.duration;
  }
}

Vec2 TargetMotion::position_at(double t) const {
  switch (kind) {
    case TargetMotionKind::static_target:
      return position;
    case TargetMotionKind::line: {
      const double t0 = interval[0], t1 = interval[1];
      // Travelled time since t = 0, so that p_wo(0) = position whatever the interval.
      const double travelled = std::clamp(t, t0, t1) - std::clamp(0.0, t0, t1);
      return position + velocity * travelled;
    }
    case TargetMotionKind::sine:
      return position + amplitude * std::sin(2.0 * std::numbers::pi * frequency * t);
    case TargetMotionKind::path: {
      const PathSegment* s = segment_at(segments, start, t);
      return s ? s->position_at(t) : position;
    }
  }
  return position;
}

Vec2 TargetMotion::velocity_at(double t) const {
  switch (kind) {
    case TargetMotionKind::static_target:
      return Vec2::Zero();
    case TargetMotionKind::line:
      return (t >= interval[0] && t < interval[1]) ? velocity : Vec2::Zero();
    case TargetMotionKind::sine: {
      const double w = 2.0 * std::numbers::pi * frequency;
      return amplitude * (w * std::cos(w * t));
    }
    case TargetMotionKind::path: {
      const PathSegment* s = segment_at(segments, start, t);
      return s ? s->velocity_at(t) : Vec2::Zero();
    }
  }
  return Vec2::Zero();
}

void TargetMotion::breakpoints(double duration, std::vector<double>& out) const {
  if (kind == TargetMotionKind::path) {
    add_breakpoint(start, duration, out);
    for (const PathSegment& s : segments) add_breakpoint(s.start_time + s.duration, duration, out);
    return;
  }
  if (kind != TargetMotionKind::line) return;
  add_breakpoint(interval[0], duration, out);
  add_breakpoint(interval[1], duration, out);
}

Vec2 Disturbance::at(double t) const {
  if (!(t >= interval[0] && t < interval[1])) return Vec2::Zero();
  return frequency == 0.0 ? force : Vec2(force * std::sin(2.0 * std::numbers::pi * frequency * t));
}

void Disturbance::breakpoints(double duration, std::vector<double>& out) const {
  if (force.isZero(0.0)) return;
  add_breakpoint(interval[0], duration, out);
  add_breakpoint(interval[1], duration, out);
}

}  // namespace visforce
