#pragma once
// The report's numbers in a table cell or caption: `digits` significant
// digits, as printf's %g writes them.
#include <fmt/format.h>

#include <string>

namespace resotherm::report {

inline std::string sig(double v, int digits = 4) { return fmt::format("{:.{}g}", v, digits); }

}  // namespace resotherm::report
