#pragma once
// The read half of a calibration: a chamber log (a CSV file or stdin, a ULog
// topic, Python's arrays) as the columns the calibration reads, checked.
// The options and the log's header decide the layout, and the layout which
// columns; calibrate.hpp's calibrate_log runs on the result.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "resotherm/io/column_table.hpp"
#include "resotherm/workflow/log_record.hpp"

namespace resotherm::workflow {

struct CalibrateArgs;

// Where a chamber log came from, as the summary, messages and the model's
// provenance name it.
struct CalibrationSource {
  std::string name;          // the summary's: --input as given, or the record's source
  std::string shown;         // messages': the file ("<stdin>"), or the record's source
  std::string input;         // the provenance's: the file read (a ULog's), or the record's source
  std::string input_sha256;  // of a regular file read; empty otherwise (a pipe cannot be read twice)
  std::vector<std::pair<std::string, std::string>> notes;  // provenance options of the source (ULog topic, device id)
  std::optional<std::int64_t> device_id;  // a `device_id` column constant over the log (PX4's TC_G{n}_ID)
};

// What is calibrated, decided from the options and the header. The table's
// columns, in order:
enum class CalibrationLayout {
  points,        // pre-averaged points, one axis: temp, freq, rate
  plateaus,      // a time series, one axis, plateaus or the ramp: time, temp, freq, rate
  point_series,  // points for a sensor or several axes: sensor (or temp), freq... (no sensor), rate...
  series,        // the whole log: time, temp (frequency kind) or sensor (sensor kind) or none
                 // (no reference), freq... (no sensor), rate..., ref_rate (if given)
};

struct CalibrationLog {
  CalibrationSource source;
  CalibrationLayout layout = CalibrationLayout::plateaus;
  io::ColumnTable table;  // finite, |value| <= 1e150, time strictly increasing (repeats dropped)
};

// The rate and frequency columns of the options, checked with the units and
// the method (RequestError naming the option).
struct CalibrationColumns {
  std::vector<std::string> rate, freq;
};
CalibrationColumns calibration_columns(const CalibrateArgs& args);

// args.input, a CSV file or "-" (stdin), read in one pass: a DataError
// "file:line:col: column 'x': ..." for bad data, RequestError for options
// that cannot be met.
CalibrationLog read_calibration_log(const CalibrateArgs& args);

// A record in memory (a ULog topic, Python's arrays) by the same rules,
// messages naming the record's rows.
CalibrationLog calibration_log(const LogRecord& record, const CalibrateArgs& args);

}  // namespace resotherm::workflow
