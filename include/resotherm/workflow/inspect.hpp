#pragma once
// `resotherm inspect FILE`: what a log holds, before choosing a topic or
// columns.
#include <string>

namespace resotherm::workflow {

// A PX4 ULog's topic instances with data (NAME:INSTANCE, rows, mean rate Hz
// and duration s from `timestamp`, fields and their types, a constant
// non-zero integer field with its value), or a CSV's columns (rows,
// delimiter, the unit read from each name: core/rate_unit.hpp's rate units,
// then _s, _ms, _us, _hz, _khz, _c, _k, _ppm, _c_per_min). A DataError for a
// file that cannot be read; RequestError for a --delimiter with a ULog.
std::string inspect_text(const std::string& path, const std::string& delimiter = "");

}  // namespace resotherm::workflow
