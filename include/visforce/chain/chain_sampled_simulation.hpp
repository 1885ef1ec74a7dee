#pragma once
// The sampled loop of a planar chain on the analytic plant, as simulate_sampled() runs the two-link
// arm's (docs/sampled-loop.md): the plant runs continuously under the torque held since the last
// tick; the integrator restarts at every tick, every frame capture and every breakpoint of the
// target motion and the disturbance.
#include <Eigen/Core>

#include "visforce/chain/chain_loop.hpp"
#include "visforce/chain/chain_simulation.hpp"
#include "visforce/sim/frame_source.hpp"
#include "visforce/sim/sensing.hpp"

namespace visforce {

/// Simulates `loop` from x0 at t = 0 under the sampled controller that `sensing` describes, with
/// `torque_limit` (one per joint) in place of sensing.torque_limit. Throws as check() does for
/// invalid options and as ChainSampledController for the limits; never throws for a failing
/// integration: that becomes an event. The result's `sensing` holds the counts; each sample's tau is
/// the torque held at its time, s_used and frame_age those of the last tick at or before it. With a
/// `source` (a rendered camera) each frame comes from it, posed from the true state at t_j, as in
/// the two-link arm's simulate_sampled(), and the result's camera_frames lists them.
ChainSimulationResult simulate_sampled(const ChainClosedLoop& loop, const ChainState& x0,
                                       const SimulationOptions& options, const SensingOptions& sensing,
                                       const Eigen::VectorXd& torque_limit, FrameSource* source = nullptr);

/// The continuous estimated loop of a chain (target_velocity: estimated, no `sensing`), as
/// simulate_observed() runs the two-link arm's: the controller runs continuously with the
/// observer's estimate predicted to t; the observer takes the exact image and the encoders at
/// t_j = j / observer.rate, where the integration restarts. Throws std::invalid_argument when the
/// controller is not the estimated one, and as check() does.
ChainSimulationResult simulate_observed(const ChainClosedLoop& loop, const ChainState& x0,
                                        const SimulationOptions& options);

}  // namespace visforce
