#pragma once
// Numbers for a person to read, as every table and message of visforce prints them. The one printer
// of src/core/format.hpp; the exact printers for files read back stay private.
#include <string>

namespace visforce {

/// v for a person to read: `digits` significant digits, printf's `%.<digits>g`.
std::string format_short(double v, int digits = 6);

}  // namespace visforce
