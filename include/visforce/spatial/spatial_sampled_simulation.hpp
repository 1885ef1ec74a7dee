#pragma once
// The three-dimensional sampled loop on the analytic plant, as the planar chain's simulate_sampled()
// runs (docs/sampled-loop.md, docs/three-d.md "The sampled loop"): the plant runs continuously under
// the torque held since the last tick; the integrator restarts at every tick, every frame capture and
// every breakpoint of the target motion and the disturbance.
#include <Eigen/Core>

#include "visforce/sim/frame_source.hpp"
#include "visforce/sim/sensing.hpp"
#include "visforce/spatial/spatial_loop.hpp"

namespace visforce {

/// Simulates `loop` from x0 at t = 0 under SpatialSampledController with `sensing` and
/// `torque_limit` (one per joint). Throws as check() does for invalid options and as
/// SpatialSampledController for the limits; a failing integration becomes an event. The result's
/// `sensing` holds the counts; each sample's tau is the torque held at its time, s_used and
/// frame_age those of the last tick at or before it. With a `source` (a rendered camera) frame j is
/// its capture from the true state at t_j (the joint angles and the target's plane coordinates),
/// the detected image in place of the model's, a lost target a lost frame; the result's
/// camera_frames lists them.
SpatialSimulationResult simulate_sampled(const SpatialClosedLoop& loop, const SpatialState& x0,
                                         const SimulationOptions& options, const SensingOptions& sensing,
                                         const Eigen::VectorXd& torque_limit, FrameSource* source = nullptr);

}  // namespace visforce
