#pragma once
// A log in memory: named numeric columns and where each row came from. A
// ULog topic (ulog_topic.hpp) and Python's arrays become one, and the
// pipelines read it as they read a CSV file: the same column rules (finite
// numbers, |value| bounded, a time that increases) with messages naming the
// source's own place ("log.ulg: topic sensor_gyro:0, row 12: column 'x':
// ...", "data, row 11: column 'gx': ...").
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "resotherm/io/column_table.hpp"
#include "resotherm/io/data_error.hpp"

namespace resotherm::workflow {

struct LogRecord {
  std::string source;                  // what messages name: "log.ulg: topic sensor_gyro:0", "data"
  std::string file;                    // the file it was read from (provenance, SHA-256); empty for arrays
  std::string column_word = "column";  // "field" for a ULog topic
  std::size_t first_row = 1;           // the number messages give the first row (a ULog: 1, Python: 0)
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  // values[i] is column names[i], all of one length
  // What a calibration's provenance records of the source (a ULog's topic
  // and device id), as (option, value).
  std::vector<std::pair<std::string, std::string>> notes;
  // Row `row` as CSV cells (no line end) in the source's own spelling (a
  // ULog's integers in full, floats shortest, as `convert` writes them);
  // empty: each value in shortest round-trip form.
  std::function<void(std::string& out, std::size_t row)> row_text;

  std::size_t rows() const noexcept { return values.empty() ? 0 : values.front().size(); }
  bool has(std::string_view name) const noexcept;
  // The column's index; a DataError "SOURCE: no column 'x' (columns: ...)"
  // (a ULog: "no field", "fields") when there is none.
  std::size_t index(std::string_view name) const;
  // "SOURCE, row R: column 'x': what", row 0-based here, numbered from first_row.
  io::DataError error(std::size_t row, std::string_view column, std::string_view what) const;
  // Column `column`'s value at `row` as a CSV reader reads a cell: finite,
  // else the error the reader gives a NaN or infinite cell.
  double number(std::size_t column, std::size_t row) const;
};

// The columns `names` of the record, checked by the rules io::read_columns
// applies to a CSV file's (io/column_table.hpp), with the same options:
// every value finite (NaN allowed in `missing`), |value| <= max_abs,
// `increasing` strictly increasing (repeats dropped and counted with
// drop_repeated_times), at least min_rows rows. line_numbers holds each
// kept row's number as messages give it.
io::ColumnTable select_columns(const LogRecord& record, const std::vector<std::string>& names,
                               const io::ColumnTableOptions& options = {});

}  // namespace resotherm::workflow
