#include "visforce/core/target.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace visforce {
namespace {

void add_breakpoint(double t, double duration, std::vector<double>& out) {
  if (t > 0.0 && t < duration) out.push_back(t);
}

}  // namespace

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
  }
  return Vec2::Zero();
}

void TargetMotion::breakpoints(double duration, std::vector<double>& out) const {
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
