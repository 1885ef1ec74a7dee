#pragma once
// The target's motion p_wo(t) in the X_w-Y_w plane and the end-effector disturbance d(t) of (3):
// together they are the disturbance w = [d; ṗ_wo] of (21).
#include <array>
#include <vector>

#include "visforce/core/enum_names.hpp"
#include "visforce/core/types.hpp"

namespace visforce {

enum class TargetMotionKind { static_target, line, sine, path };

/// `target.motion`.
inline constexpr std::array<EnumName<TargetMotionKind>, 4> kTargetMotionKindNames{
    {{TargetMotionKind::static_target, "static"},
     {TargetMotionKind::line, "line"},
     {TargetMotionKind::sine, "sine"},
     {TargetMotionKind::path, "path"}}};
constexpr const auto& enum_names(TargetMotionKind) { return kTargetMotionKindNames; }

enum class PathSegmentKind { rest, line, circle };

/// `target.segments[i].motion`.
inline constexpr std::array<EnumName<PathSegmentKind>, 3> kPathSegmentKindNames{
    {{PathSegmentKind::rest, "static"}, {PathSegmentKind::line, "line"}, {PathSegmentKind::circle, "circle"}}};
constexpr const auto& enum_names(PathSegmentKind) { return kPathSegmentKindNames; }

/// One piece of a path, starting where the one before it ended (p_s at t_s): static, it rests; line,
/// p = p_s + velocity (t − t_s); circle, p = c + R(ω (t − t_s)) (p_s − c) about c = p_s + centre, R the
/// plane's rotation, ω > 0 turning from the plane's first axis towards its second.
struct PathSegment {
  PathSegmentKind kind = PathSegmentKind::rest;
  double duration = 0.0;          ///< [s], > 0
  Vec2 velocity{0.0, 0.0};        ///< line [m/s]
  Vec2 centre{0.0, 0.0};          ///< circle: c − p_s, the centre from where the segment starts [m]
  double angular_velocity = 0.0;  ///< circle: ω [rad/s]
  // Where and when it starts: filled by TargetMotion::resolve_path().
  double start_time = 0.0;
  Vec2 start_position{0.0, 0.0};

  Vec2 position_at(double t) const;  ///< t in [start_time, start_time + duration]
  Vec2 velocity_at(double t) const;
};

/// static: p_wo = position. line: moves with `velocity` during [interval[0], interval[1]) and rests
/// outside, p_wo(0) = position. sine: p_wo = position + amplitude · sin(2π frequency t). path: rests at
/// `position` until `start`, then runs `segments` one after another, and rests where the last ends.
struct TargetMotion {
  TargetMotionKind kind = TargetMotionKind::static_target;
  Vec2 position{0.3, 0.145};
  Vec2 velocity{0.0, 0.0};
  std::array<double, 2> interval{0.0, 0.0};
  Vec2 amplitude{0.0, 0.0};
  double frequency = 0.0;
  double start = 0.0;  ///< path [s], >= 0
  std::vector<PathSegment> segments;

  /// Chains the path's segments: each one's start_time and start_position from the one before it
  /// (the first from `start` and `position`). Call after changing `start`, `position` or `segments`.
  void resolve_path();

  Vec2 position_at(double t) const;
  /// ṗ_wo(t); on [t0, t1) for the line and each segment, so the right-hand limit at a breakpoint.
  Vec2 velocity_at(double t) const;
  /// Times in (0, duration) where p_wo is not smooth; integration restarts there.
  void breakpoints(double duration, std::vector<double>& out) const;
};

/// A force d [N] on the end-effector during [interval[0], interval[1]): constant when frequency is 0,
/// else force · sin(2π frequency t).
struct Disturbance {
  Vec2 force{0.0, 0.0};
  std::array<double, 2> interval{0.0, 0.0};
  double frequency = 0.0;  ///< [Hz]

  Vec2 at(double t) const;
  void breakpoints(double duration, std::vector<double>& out) const;
};

}  // namespace visforce
