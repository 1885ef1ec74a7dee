#pragma once
// Progress of the analysis' long work: tune's evaluations, the worst-case search's probes, the
// margins map's cells. A callback sees the work and changes none of it: the results are the same
// with one or without.
#include <cstddef>
#include <functional>

namespace visforce {

struct WorkProgress {
  std::size_t done = 0;   ///< units finished
  std::size_t total = 0;  ///< units planned; done == total at the last call
};

/// Called after each finished unit, from one thread at a time (a worker's or the caller's).
using ProgressCallback = std::function<void(const WorkProgress&)>;

}  // namespace visforce
