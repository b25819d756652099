#pragma once
// Internal to the workflow module: the values whose squares overflow.
#include <cstddef>
#include <string>
#include <vector>

#include "resotherm/workflow/log_record.hpp"

namespace resotherm::workflow::detail {

// Sums of squares of values beyond 1e150 overflow (deviations inf, fits
// NaN): an io::DataError "FILE:LINE:COL: column 'C': V is too large for USE
// (...)" naming the first such value's cell (io::cell_error: `lines` when
// the input was streamed; the file read with `delimiter` otherwise). A
// column whose every value is below 1e-150 in size (not all zero) has
// squares that underflow (deviations 0): refused too. NaN passes (a
// missing sample).
void refuse_out_of_scale(const std::vector<double>& values, const std::vector<std::size_t>& lines,
                         const std::string& path, char delimiter, const std::string& column, const char* use);
// The same for a column of a log in memory, `rows` the numbers its messages
// give the values' rows (io::ColumnTable::line_numbers of select_columns).
void refuse_out_of_scale(const std::vector<double>& values, const std::vector<std::size_t>& rows, const LogRecord& log,
                         const std::string& column, const char* use);

}  // namespace resotherm::workflow::detail
