#pragma once
// Simulation of the planar chain's closed loop: the integrators, segments, output grid, events and
// rules of simulate() (sim/simulation.hpp), on ChainClosedLoop.
#include <cstdint>
#include <optional>
#include <vector>

#include "visforce/chain/chain_loop.hpp"
#include "visforce/sim/events.hpp"
#include "visforce/sim/frame_source.hpp"
#include "visforce/sim/simulation.hpp"

namespace visforce {

struct ChainSimulationResult {
  std::vector<ChainSample> samples;  ///< on the output grid, up to the last finite one
  std::vector<Event> events;
  ChainState final_state;            ///< augmented state at final_time
  double final_time = 0;
  std::uint64_t steps = 0;
  std::uint64_t rhs_evaluations = 0;
  RunStatus status = RunStatus::ok;
  std::optional<SensingReport> sensing;  ///< the sampled loop's counts, when the run had `sensing`
  std::optional<ObserverReport> observer;  ///< the estimated loop's, when target_velocity is estimated
  std::vector<ChainCameraFrameRecord> camera_frames;  ///< a rendered camera's frames (camera.csv); else empty
};

/// Throws std::invalid_argument when x0 does not have the loop's 2n + 3 entries.
void check_initial_state(const ChainClosedLoop& loop, const ChainState& x0);

/// Whether every quantity a run checks in a sample is finite (q, q̇, q̈, τ, s, ξ, V, uᵀν, ‖z‖).
bool sample_finite(const ChainSample& s);

/// Simulates `loop` from x0 at t = 0. Throws as check() does for invalid options, and
/// std::invalid_argument when x0 does not have the loop's 2n + 3 entries; never throws for a failing
/// integration: that becomes an event.
ChainSimulationResult simulate(const ChainClosedLoop& loop, const ChainState& x0, const SimulationOptions& options);

}  // namespace visforce
