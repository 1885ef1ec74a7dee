#pragma once
// The loop as it runs on hardware: a controller sampled at control_rate with a zero-order hold, a
// camera with a frame rate, a latency, noise, quantisation and dropouts, a force sensor with a
// latency, noise and a low-pass filter, and torque limits. The scenario's `sensing` section; absent,
// the loop is the paper's continuous one. sim/sampled_controller.hpp implements the semantics.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "visforce/core/types.hpp"
#include "visforce/sim/simulation.hpp"

namespace visforce {

/// `sensing.camera`.
struct CameraSensing {
  double rate = 30.0;         ///< [Hz], > 0: frame j is captured at t_j = j / rate
  double latency = 0.0;       ///< [s], >= 0: frame j reaches the controller at t_j + latency
  double noise = 0.0;         ///< [px], >= 0: standard deviation of Gaussian noise on f_x and f_y
  double quantization = 0.0;  ///< [px], >= 0: f rounded to the nearest multiple, after the noise (0: none)
  double dropout = 0.0;       ///< in [0, 1): probability that a frame is lost (frame 0 never is)
};

/// `sensing.force_sensor`.
struct ForceSensing {
  double latency = 0.0;  ///< [s], >= 0, a whole number of control periods
  double noise = 0.0;    ///< [N], >= 0: Gaussian noise on each component of each reading
  double cutoff = 0.0;   ///< [Hz], >= 0: first-order low-pass at the control rate (0: none)
};

/// `sensing`.
struct SensingOptions {
  double control_rate = 1000.0;  ///< [Hz], > 0: ticks t_k = k / control_rate, torque held until t_{k+1}
  CameraSensing camera;
  ForceSensing force_sensor;
  Vec2 torque_limit{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};  ///< [N m], > 0
  std::uint64_t seed = 1;  ///< every noise draw and dropout comes from it
  /// [rad/s], > 0: a joint rate |q̇_i| beyond it stops the run as `diverged`. A sampled loop that
  /// loses stability spins the arm ever faster; without this bound its integration would crawl.
  double divergence_rate = 1000.0;
};

/// Tolerance of the sampled loop's schedule [s]: a tick and a capture closer than this coincide.
inline constexpr double kScheduleTolerance = 1e-9;

/// The MuJoCo plant ticks at a step end: "simulation.mujoco_timestep = h: must divide the control
/// period ..." when `timestep` is not a whole fraction of 1 / control_rate (to 1e-9 relative), else
/// an empty string.
std::string mujoco_timestep_problem(const SensingOptions& sensing, double timestep);

/// Every field that breaks its rule, named by its key under `sensing` ("camera.rate",
/// "force_sensor.latency", "torque_limit[1]", ...). Empty when the options are valid.
std::vector<OptionProblem> sensing_problems(const SensingOptions& sensing);
/// Throws std::invalid_argument naming each field that breaks its rule, as check(SimulationOptions).
void check(const SensingOptions& sensing);

}  // namespace visforce
