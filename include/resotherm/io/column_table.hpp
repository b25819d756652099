#pragma once
// Whole columns of a CSV file read into memory by name, for the commands
// that need every sample at once (fit, calibrate, stability, adev).
// compensate streams instead (csv_reader.hpp).
#include <cmath>
#include <string>
#include <vector>

namespace resotherm::io {

struct ColumnTable {
  std::vector<std::string> names;           // as requested
  std::vector<std::vector<double>> values;  // values[i] is column names[i]
  std::vector<std::size_t> line_numbers;    // file line of each row, for messages
  // Rows left out by ColumnTableOptions::drop_repeated_times, and the file
  // line of the first (0: none).
  std::size_t repeated_times = 0;
  std::size_t first_repeated_line = 0;
  std::size_t rows() const noexcept { return line_numbers.size(); }
};

struct ColumnTableOptions {
  // Name of a column that must increase strictly from row to row (a time
  // column); a row where it does not is a DataError naming the line.
  std::string increasing{};
  // With `increasing`: a row whose time equals the row before's (a logger's
  // clock resolution) is left out and counted, not refused; more than 1 %
  // of the rows so is a DataError (not a clock's resolution).
  bool drop_repeated_times = false;
  // Fewer data rows than this is a DataError ("header only" for 0 rows).
  std::size_t min_rows = 1;
  char delimiter = 0;  // CsvOptions::delimiter (0: detected)
  // A cell of larger magnitude is a DataError naming its line and column
  // (calibration squares the values: beyond 1e150 they overflow).
  double max_abs = INFINITY;
  // Of the names: an empty or NaN cell is read as NaN (ColumnScanOptions::missing).
  std::vector<std::string> missing{};
};

ColumnTable read_columns(const std::string& path, const std::vector<std::string>& names,
                         const ColumnTableOptions& options = {});

class CsvReader;
// The same from a reader already open (its header read): stdin, or a file
// whose header decided what to read.
ColumnTable read_columns(CsvReader& reader, const std::vector<std::string>& names,
                         const ColumnTableOptions& options = {});

}  // namespace resotherm::io
