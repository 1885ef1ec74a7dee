#pragma once
// Simulation of the closed loop: Boost.Odeint's controlled dopri5 with dense output, or fixed-step
// RK4; restarts at every breakpoint of the target motion and the disturbance; output on the grid
// t = k / output_rate.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "visforce/core/enum_names.hpp"
#include "visforce/sim/closed_loop.hpp"
#include "visforce/sim/events.hpp"
#include "visforce/sim/frame_source.hpp"

namespace visforce {

enum class Integrator { dopri5, rk4 };

/// `simulation.integrator`.
inline constexpr std::array<EnumName<Integrator>, 2> kIntegratorNames{{
    {Integrator::dopri5, "dopri5"}, {Integrator::rk4, "rk4"}}};
constexpr const auto& enum_names(Integrator) { return kIntegratorNames; }

struct SimulationOptions {
  double duration = 10.0;        ///< [s]
  double output_rate = 1000.0;   ///< [Hz]
  Integrator integrator = Integrator::dopri5;
  double rtol = 1e-9;            ///< dopri5
  double atol = 1e-12;           ///< dopri5
  double step = 1e-4;            ///< rk4 [s]
  double singular_det = 1e-3;    ///< |det J_p| below this is reported as near-singular [m^2]
  std::uint64_t max_steps = 50'000'000;  ///< an integrator that needs more has failed
};

/// A field of SimulationOptions that breaks its rule, in the struct's own names.
struct OptionProblem {
  const char* field;  ///< the member, e.g. "duration"
  double value;
  const char* rule;   ///< e.g. "must be > 0"
};

/// Every field that breaks its rule: duration, output_rate, rtol, atol, step and singular_det
/// finite and > 0, max_steps > 0. Empty when the options are valid.
std::vector<OptionProblem> option_problems(const SimulationOptions& options);
/// Throws std::invalid_argument naming each field that breaks its rule with its value, e.g.
/// "SimulationOptions: duration = -1: must be > 0".
void check(const SimulationOptions& options);

/// What a sampled run adds to its SimulationResult (summary.json's `sensing`).
struct SensingReport {
  std::uint64_t ticks = 0;            ///< controller updates
  std::uint64_t frames_captured = 0;  ///< frames captured, lost ones included
  std::uint64_t frames_lost = 0;
  std::uint64_t frames_used = 0;      ///< distinct frames the controller used at some tick
  double max_frame_age = 0;           ///< max over ticks of t_k − t_j of the frame in use [s]
  std::uint64_t saturated_ticks = 0;  ///< ticks at which some |τ_i| was clipped
  /// Frames the rendered camera's detector lost (no blob, or a blob on the border): also counted
  /// in frames_lost.
  std::uint64_t frames_target_lost = 0;
  double first_target_lost = -1;  ///< t_j of the first of them [s]; −1 when none
};

/// What the estimated loop adds to its SimulationResult (summary.json's `observer`). ṗ̂_wo(t) is
/// the observer's estimate predicted to t from the frames it has used by t.
struct ObserverReport {
  double velocity_error_energy = 0;  ///< ∫‖ṗ_wo − ṗ̂_wo‖² dt over the run [m²/s]
  /// ∫(ẏ_wo − ẏ̂_wo)² dt, the part the controller feeds forward (ṡ (18) uses ṗ̂_wo,y only): the
  /// estimation error's input to the estimated loop's certificate (docs/implementable-loop.md) [m²/s]
  double velocity_error_energy_y = 0;
  double max_position_error = 0;     ///< max over the output samples of ‖p_wo − p̂_wo‖ [m]
  std::uint64_t updates = 0;         ///< frames the observer has used

  /// Adds ∫ over [a, b] of the errors, on which the estimate is one prediction of `observer`, by
  /// 5-point Gauss–Legendre (exact for the estimate's polynomials; the target is smooth between its
  /// breakpoints, which every plant's integration stops at). Allocation-free, never throws.
  void add_velocity_error(const TargetMotion& target, const TargetObserver& observer, double a, double b) noexcept;
};

struct SimulationResult {
  std::vector<LoopSample> samples;  ///< on the output grid, up to the last finite one
  std::vector<Event> events;
  LoopState final_state{};          ///< augmented state at final_time
  double final_time = 0;
  std::uint64_t steps = 0;          ///< accepted integrator steps
  std::uint64_t rhs_evaluations = 0;
  RunStatus status = RunStatus::ok;
  std::optional<SensingReport> sensing;  ///< the sampled loop's counts, when the run had `sensing`
  std::optional<ObserverReport> observer;  ///< the estimated loop's, when target_velocity is estimated
  std::vector<CameraFrameRecord> camera_frames;  ///< a rendered camera's frames (camera.csv); else empty
};

/// Number of output samples: k = 0 … ⌊duration · output_rate⌋. Throws as check() does.
std::size_t output_sample_count(const SimulationOptions& options);

/// Simulates `loop` from x0 at t = 0. Throws as check() does for invalid options; never throws for
/// a failing integration: that becomes an event.
SimulationResult simulate(const ClosedLoop& loop, const LoopState& x0, const SimulationOptions& options);

}  // namespace visforce
