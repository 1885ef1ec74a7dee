#pragma once
// The constructors' checks of their parameters, with the message that names the key. Private to the library.
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "core/format.hpp"

namespace visforce {

/// Throws std::invalid_argument "<section><key> = <v>: must be > 0" unless v is finite and > 0.
inline void require_positive(double v, std::string_view section, std::string_view key) {
  if (!(std::isfinite(v) && v > 0)) {
    throw std::invalid_argument(std::string(section) + std::string(key) + " = " + format_shortest(v) + ": must be > 0");
  }
}

}  // namespace visforce
