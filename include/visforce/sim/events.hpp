#pragma once
// What a run reports besides its samples: events that break an assumption of the analysis or stop
// the run, and the run's status. Every plant reports them the same way (sim/monitor.hpp).
#include <array>
#include <string>

#include "visforce/core/enum_names.hpp"

namespace visforce {

enum class EventKind {
  jacobian_near_singular,  ///< |det J_p| below simulation.singular_det (Assumption 1)
  contact_lost,            ///< the wall no longer touches the end-effector
  target_outside_image,    ///< f left the image
  integrator_failure,      ///< the integrator gave up (too many steps, or it threw)
  non_finite,              ///< a state or a computed quantity became NaN or infinite
  mujoco_warning,          ///< MuJoCo raised a warning (the MuJoCo plant only)
  mujoco_state_reset,      ///< mj_step reset a bad state (the MuJoCo plant only)
  torque_saturated,        ///< a sampled controller's torque was clipped to sensing.torque_limit
  camera_stale,            ///< the frame in use is older than 3 camera periods + the latency
  diverged,                ///< a sampled loop's joint rate exceeded sensing.divergence_rate
  target_lost,             ///< the rendered camera's detector found no target in a frame (first time, count)
};

/// The one name table of EventKind (to_string, core/enum_names.hpp): summary.json, messages and
/// sweeps print these names.
inline constexpr std::array<EnumName<EventKind>, 11> kEventKindNames{{
    {EventKind::jacobian_near_singular, "jacobian_near_singular"},
    {EventKind::contact_lost, "contact_lost"},
    {EventKind::target_outside_image, "target_outside_image"},
    {EventKind::integrator_failure, "integrator_failure"},
    {EventKind::non_finite, "non_finite"},
    {EventKind::mujoco_warning, "mujoco_warning"},
    {EventKind::mujoco_state_reset, "mujoco_state_reset"},
    {EventKind::torque_saturated, "torque_saturated"},
    {EventKind::camera_stale, "camera_stale"},
    {EventKind::diverged, "diverged"},
    {EventKind::target_lost, "target_lost"},
}};

constexpr const auto& enum_names(EventKind) { return kEventKindNames; }

/// Something that happened during a run that breaks an assumption of the analysis or stops it.
struct Event {
  double t = 0;  ///< [s]
  EventKind kind = EventKind::non_finite;
  std::string detail;
};

enum class RunStatus {
  ok,                  ///< finished, no event
  assumption_violated, ///< finished, with events of the analysis' assumptions
  failed,              ///< stopped early: integrator failure or a non-finite value
};

inline constexpr std::array<EnumName<RunStatus>, 3> kRunStatusNames{{
    {RunStatus::ok, "ok"},
    {RunStatus::assumption_violated, "assumption_violated"},
    {RunStatus::failed, "failed"},
}};

constexpr const auto& enum_names(RunStatus) { return kRunStatusNames; }

}  // namespace visforce
