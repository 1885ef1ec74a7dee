#pragma once
// Numbers as text: one exact printer for files that are read back, one shortest printer for YAML a
// person edits, and one short printer for messages and tables. Private to the library.
#include <string>

#include "visforce/core/number_text.hpp"  // format_short, public for the command line

namespace visforce {

/// Appends v with 17 significant digits, printf's %.17g, so that every double reads back exactly;
/// −0 is printed as 0. Fast: trajectory.csv prints every number through it.
void append_exact(std::string& out, double v);
std::string format_exact(double v);

/// The shortest text that reads back to v (std::to_chars without a precision).
std::string format_shortest(double v);

}  // namespace visforce
