#pragma once
// What a scenario asks the analysis layer to check: the joint-space region of the certificate and
// the family of the worst-case search. Plain data, so that a scenario is described without the analysis.
#include <array>
#include <vector>
#include <cstddef>
#include <numbers>
#include <string>

#include "visforce/core/types.hpp"
#include "visforce/sim/events.hpp"

namespace visforce {

/// A grid over joint space, ends included. Points with |det J_p| < min_det are left out.
struct JointRegion {
  std::array<double, 2> q1{-std::numbers::pi, std::numbers::pi};  ///< [rad]
  std::array<double, 2> q2{-std::numbers::pi, 0.0};                ///< [rad]
  std::array<int, 2> n{361, 181};                                    ///< points along q1, q2
  double min_det = 1e-3;                                             ///< [m^2]

  /// The i-th grid point, i in [0, n1 n2): q1 varies slowest; both ends exact.
  Vec2 point(std::size_t i) const {
    const int k1 = static_cast<int>(i / static_cast<std::size_t>(n[1]));
    const int k2 = static_cast<int>(i % static_cast<std::size_t>(n[1]));
    return Vec2(lerp(q1, k1, n[0]), lerp(q2, k2, n[1]));
  }
  std::size_t size() const { return static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]); }
  /// The k-th of n points from range[0] to range[1]; k = n − 1 gives range[1] exactly.
  static double lerp(const std::array<double, 2>& range, int k, int n) {
    if (n <= 1) return range[0];
    return k == n - 1 ? range[1] : range[0] + (range[1] - range[0]) * static_cast<double>(k) / (n - 1);
  }
};

/// The family of disturbances: for each frequency f, log-spaced over the range, a sine target along
/// Y_w and a sine force d along X_w and along Y_w.
struct WorstCaseOptions {
  std::array<double, 2> frequency_range{0.01, 100.0};  ///< [Hz], log-spaced, ends included
  int frequencies = 40;
  double target_amplitude = 0.005;  ///< sine target along Y_w [m]
  double force_amplitude = 0.5;     ///< sine force d along X_w or Y_w [N]
  double cycles = 3.0;              ///< each probe lasts max(min_duration, cycles / f)
  double min_duration = 2.0;        ///< [s]
};

/// One disturbance of the family and the ratio it gave.
struct WorstCaseProbe {
  double frequency = 0;  ///< [Hz]
  std::string channel;   ///< target_y | force_x | force_y
  double gain = 0;       ///< √(∫‖z‖²/∫‖w‖²)
  RunStatus status = RunStatus::ok;
};

/// The worst-case search's result (analysis/worst_case.hpp): no probes when it did not run.
struct WorstCaseResult {
  double lower_bound = 0;
  double frequency = 0;
  std::string channel;
  std::vector<WorstCaseProbe> probes;  ///< in the order frequency, then channel
};

/// `analysis.rho_max`'s default: `tune` keeps only gains whose sampled loop has ρ <= this at the
/// scenario's rates and latency, a margin inside the stability boundary ρ = 1 (docs/margins.md).
inline constexpr double kDefaultRhoMax = 0.9;

/// `analysis.margins`: the map of `visforce margins` and the ranges of its margins.
struct MarginsOptions {
  std::array<double, 2> rates{10.0, 240.0};     ///< camera rates [Hz], log-spaced, rounded to whole Hz
  int n_rates = 24;
  std::array<double, 2> latencies{0.0, 0.15};   ///< camera latencies [s], evenly spaced
  int n_latencies = 16;
  double max_latency = 0.5;                     ///< the delay margins are searched in [0, max_latency] [s]
  std::vector<double> control_rates{125, 250, 500, 1000, 2000, 4000, 8000};  ///< [Hz]
};

}  // namespace visforce
