#pragma once
// The bounds of visforce view's requests.
#include <cstddef>

namespace visforce::view {

/// Bounds on what one request may ask for, checked before any work is done.
struct ViewLimits {
  std::size_t max_request_bytes = 64 * 1024;       ///< a request's body
  std::size_t max_overrides = 256;                  ///< `set` entries of one request
  double max_duration = 120.0;                      ///< simulation.duration [s]
  std::size_t max_payload_bytes = 64 * 1024 * 1024; ///< a run's columns (8 bytes a value)
  int max_concurrent_work = 2;                      ///< runs, margins and certificates at once
};

}  // namespace visforce::view
