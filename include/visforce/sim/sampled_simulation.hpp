#pragma once
// Simulation of the sampled loop on the analytic plant: the plant (3) runs continuously under the
// torque held since the last tick; the integrator restarts at every tick, every frame capture and
// every breakpoint of the target motion and the disturbance (docs/sampled-loop.md).
#include "visforce/sim/closed_loop.hpp"
#include "visforce/sim/frame_source.hpp"
#include "visforce/sim/sampled_controller.hpp"
#include "visforce/sim/sensing.hpp"
#include "visforce/sim/simulation.hpp"

namespace visforce {

/// Simulates `loop` from x0 at t = 0 under the sampled controller that `sensing` describes (the
/// controller of `loop`, sampled). Throws as check() does for invalid options; never throws for a
/// failing integration: that becomes an event. The result's `sensing` holds the sampled loop's
/// counts; each sample's tau is the torque held at its time, s_used and frame_age those of the last
/// tick at or before it. With a `source` (a rendered camera) each frame comes from it, posed from
/// the true state at t_j, and the result's camera_frames lists them.
SimulationResult simulate_sampled(const ClosedLoop& loop, const LoopState& x0, const SimulationOptions& options,
                                  const SensingOptions& sensing, FrameSource* source = nullptr);

/// The continuous estimated loop (target_velocity: estimated, no `sensing`): the controller runs
/// continuously with the observer's estimate predicted to t; the observer takes the exact image
/// and the encoders at t_j = j / observer.rate, where the integration restarts. Throws
/// std::invalid_argument when the controller is not the estimated one, and as check() does.
SimulationResult simulate_observed(const ClosedLoop& loop, const LoopState& x0, const SimulationOptions& options);

struct Scenario;
/// The run a scenario describes on the analytic plant: sampled with `sensing`, else the continuous
/// estimated loop when target_velocity is estimated, else the paper's continuous loop (simulate).
/// `source` is used by the sampled loop only (a rendered camera needs `sensing`).
SimulationResult simulate(const Scenario& scenario, const ClosedLoop& loop, FrameSource* source = nullptr);

}  // namespace visforce
