#pragma once
// The target's motion p_wo(t) in the X_w-Y_w plane and the end-effector disturbance d(t) of (3):
// together they are the disturbance w = [d; ṗ_wo] of (21).
#include <array>
#include <vector>

#include "visforce/core/enum_names.hpp"
#include "visforce/core/types.hpp"

namespace visforce {

enum class TargetMotionKind { static_target, line, sine };

/// `target.motion`.
inline constexpr std::array<EnumName<TargetMotionKind>, 3> kTargetMotionKindNames{{
    {TargetMotionKind::static_target, "static"}, {TargetMotionKind::line, "line"}, {TargetMotionKind::sine, "sine"}}};
constexpr const auto& enum_names(TargetMotionKind) { return kTargetMotionKindNames; }

/// static: p_wo = position. line: moves with `velocity` during [interval[0], interval[1]) and rests
/// outside, p_wo(0) = position. sine: p_wo = position + amplitude · sin(2π frequency t).
struct TargetMotion {
  TargetMotionKind kind = TargetMotionKind::static_target;
  Vec2 position{0.3, 0.145};
  Vec2 velocity{0.0, 0.0};
  std::array<double, 2> interval{0.0, 0.0};
  Vec2 amplitude{0.0, 0.0};
  double frequency = 0.0;

  Vec2 position_at(double t) const;
  /// ṗ_wo(t); on [t0, t1) for the line, so the right-hand limit at a breakpoint.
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
