#pragma once
// What the continuous and the sampled MuJoCo loops share: the measurement at MuJoCo's state, the
// actuation of a step, the step itself with MuJoCo's warnings, the integrals and the final result.
#include <array>

#include <mujoco/mujoco.h>

#include "visforce/core/camera.hpp"
#include "visforce/core/target_observer.hpp"
#include "visforce/mujoco/mujoco_plant.hpp"
#include "visforce/sim/monitor.hpp"

namespace visforce::mujoco_detail {

/// Every quantity of the loop at the state MuJoCo's last mj_forward saw, with the continuous
/// controller's torque for it. Mirrors ClosedLoop::evaluate, with the plant's quantities from MuJoCo.
void measure(const Scenario& sc, const MujocoModel& P, const Camera& camera, const PassivityController& controller,
             double t, LoopSample& o);

/// The estimated loop's torque at the sample `o` that measure() filled: update_estimated with the
/// observer's estimate predicted to o.t, which goes into o.p_wo_hat, o.dp_wo_hat; o.tau becomes
/// that torque. s, ξ, u (hence V, uᵀν, z) stay those of the true image, as in ClosedLoop.
void apply_estimate(const PassivityController& controller, const TargetObserver& observer, LoopSample& o) noexcept;

/// ∫uᵀν, ∫‖z‖², ∫‖w‖² over [prev.t, s.t] by the trapezoidal rule.
void accumulate(LoopState& integrals, const LoopSample& prev, const LoopSample& s) noexcept;

/// The inputs of the step from s.t: motor torques `tau`, the disturbance s.d at the end-effector
/// point, the target marker at s.p_wo.
void actuate(MujocoModel& P, const LoopSample& s, const Vec2& tau) noexcept;

/// One mj_step of length `dt` and what it raised. take() after the step's sample is recorded.
class Stepper {
 public:
  Stepper(MujocoModel& P, AssumptionMonitor& watcher, MujocoRunInfo& info, SimulationResult& r)
      : P_(P), watcher_(watcher), info_(info), r_(r) {}
  void step(double dt);
  /// MuJoCo's warnings of the last step as events at `t_end` (each kind once) and counts in info;
  /// false, with a mujoco_state_reset failure, when the step reset the state.
  bool take(double t_end);

 private:
  MujocoModel& P_;
  AssumptionMonitor& watcher_;
  MujocoRunInfo& info_;
  SimulationResult& r_;
  std::array<int, mjNWARNING> seen_{};
  double time_before_ = 0;
};

/// Sets the result's final time and state (q, q̇ from MuJoCo, the integrals) and info.final_sample:
/// the last recorded sample after a failure, else `last`.
void finish(SimulationResult& r, MujocoRunInfo& info, const LoopSample& last, bool failed, const LoopState& integrals);

/// The sampled loop of `sensing` on the MuJoCo plant (docs/mujoco-plant.md). Throws
/// std::invalid_argument for invalid sensing options or a time step that does not divide the
/// control period.
SimulationResult simulate_sampled(const Scenario& sc, MujocoModel& P, const PassivityController& controller,
                                  MujocoRunInfo& info, FrameSource* source);

}  // namespace visforce::mujoco_detail
