#pragma once
// What a run reports besides its samples: events that break an assumption of the analysis or stop
// the run, and the run's status. Every plant reports them the same way (sim/monitor.hpp).
#include <array>
#include <string>
#include <utility>

namespace visforce {

enum class EventKind {
  jacobian_near_singular,  ///< |det J_p| below simulation.singular_det (Assumption 1)
  contact_lost,            ///< the wall no longer touches the end-effector
  target_outside_image,    ///< f left the image
  integrator_failure,      ///< the integrator gave up (too many steps, or it threw)
  non_finite,              ///< a state or a computed quantity became NaN or infinite
  mujoco_warning,          ///< MuJoCo raised a warning (the MuJoCo plant only)
  mujoco_state_reset,      ///< mj_step reset a bad state (the MuJoCo plant only)
};

/// The one name table of EventKind: summary.json, messages and sweeps print these names.
inline constexpr std::array<std::pair<EventKind, const char*>, 7> kEventKindNames{{
    {EventKind::jacobian_near_singular, "jacobian_near_singular"},
    {EventKind::contact_lost, "contact_lost"},
    {EventKind::target_outside_image, "target_outside_image"},
    {EventKind::integrator_failure, "integrator_failure"},
    {EventKind::non_finite, "non_finite"},
    {EventKind::mujoco_warning, "mujoco_warning"},
    {EventKind::mujoco_state_reset, "mujoco_state_reset"},
}};

constexpr const char* to_string(EventKind k) {
  for (const auto& [kind, name] : kEventKindNames) {
    if (kind == k) return name;
  }
  return "unknown";
}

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

inline constexpr std::array<std::pair<RunStatus, const char*>, 3> kRunStatusNames{{
    {RunStatus::ok, "ok"},
    {RunStatus::assumption_violated, "assumption_violated"},
    {RunStatus::failed, "failed"},
}};

constexpr const char* to_string(RunStatus s) {
  for (const auto& [status, name] : kRunStatusNames) {
    if (status == s) return name;
  }
  return "failed";
}

}  // namespace visforce
