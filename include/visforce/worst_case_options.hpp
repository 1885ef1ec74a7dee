#pragma once
// Options of the worst-case search (worst_case.hpp), read from a scenario's analysis.worst_case.
#include <array>

namespace visforce {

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

}  // namespace visforce
