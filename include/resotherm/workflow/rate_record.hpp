#pragma once
// One rate column of a CSV file or a ULog topic and its sample interval,
// from a time column (checked regular) or a given sample rate: what adev,
// stability and hat read.
#include <optional>
#include <string>
#include <vector>

#include "resotherm/model/rate_unit_label.hpp"
#include "resotherm/workflow/log_record.hpp"

namespace resotherm::workflow {

struct RateRecord {
  std::string path;
  std::string column;
  model::RateUnitLabel unit;  // --unit (PX4's rad/s), else the column name's known suffix (rate_dph: deg_per_h)
  std::vector<double> y;      // the samples (capacity N + 1: the Allan sums reuse it)
  double tau0_s = 0.0;        // sample interval, s
  std::string tau0_source;    // "time column 'time_s'" or "--rate-hz 100"
  // Missing samples (read with skip_missing only; NaN in y): the empty or
  // NaN cells, the samples filled in for gaps of the time column, and where
  // the first of either is: its file line (0: none; a log in memory: the
  // line of its CSV as `resotherm convert` writes it) and the column's name
  // (this column for a cell, the time column for a gap).
  std::size_t missing_cells = 0;
  std::size_t filled_samples = 0;
  std::size_t first_missing_line = 0;
  std::string first_missing_column;
  // Where the first missing sample is, as messages name it ("run.csv:12:3",
  // "log.ulg: topic sensor_gyro:0, row 11"); empty: none.
  std::string first_missing_at;
  // What reading changed, to tell the user (rows whose time repeats the
  // row before are dropped, and counted here).
  std::vector<std::string> notes;

  // The unit as printed: its suffix or description, or "column unit" when
  // nothing is known of it.
  std::string unit_label() const { return unit == model::RateUnitLabel{} ? "column unit" : model::suffix(unit); }
};

// Where a rate record comes from: the options adev and stability share.
struct RateSource {
  std::string input;
  std::string topic;  // --topic: with a ULog input, the topic instance read (rate_input.hpp)
  std::string column = "rate_dph";
  std::optional<std::string> time_col;
  std::optional<double> rate_hz;
  std::optional<model::RateUnitLabel> unit;  // overrides the unit read off the column name
  std::string delimiter;            // --delimiter: "" detected, or , ; tab |
  // adev --missing skip: an empty or NaN cell of the column is a missing
  // sample (NaN), and a step of the time column of k·τ0 (k ≥ 2, within 1 %
  // of τ0; τ0 the median step) is k − 1 missing samples filled in.
  bool skip_missing = false;
  // A step of the time column within this fraction of the median step is
  // regular sampling (--time-jitter; 1 %: a host clock's jitter needs more).
  double time_jitter = 0.01;
};

// The records of `columns` of a CSV file, read once (a pipe too), sharing
// the time column. Throws io::DataError for bad data (an irregular or gapped
// time column names the line; with skip_missing a gap of whole steps is
// filled with NaN samples instead), RequestError if neither a time column
// nor a rate is known or a column is named twice or is the time column.
// With neither option given, a column named time_s is used if present
// (on stdin, which cannot be read twice, it is assumed). Rows whose time
// repeats the row before's are dropped (at most 1 % of the rows; more is
// refused) and said in the record's notes.
std::vector<RateRecord> read_rate_records(const RateSource& source, const std::vector<std::string>& columns);

// The records of `columns` of a log in memory (a ULog topic): what
// read_rate_records does on a file's columns (source.input unused), with
// messages naming the record's rows ("log.ulg: topic sensor_gyro:0, row 12:
// column 'x': ...").
std::vector<RateRecord> rate_records(const LogRecord& log, const RateSource& source,
                                     const std::vector<std::string>& columns);

// Rate columns already in memory (the Python package's arrays): what
// read_rate_records does once a file is read, on these. Messages name
// "label['column'][row]" where a file's name line and column.
struct RateArrays {
  std::string label = "data";               // stands where a file is named
  std::vector<std::string> columns;         // one record each
  std::vector<std::vector<double>> values;  // values[k]: columns[k]'s samples (consumed)
  std::string time_column;                  // time_s's name ("time_s" when empty)
  std::vector<double> time_s;               // empty: rate_hz gives the interval
  std::optional<double> rate_hz;
  std::optional<model::RateUnitLabel> unit;  // overrides the unit read off the column name
  bool skip_missing = false;        // NaN samples are missing (RateSource::skip_missing, gaps in time_s too)
  double time_jitter = 0.01;        // RateSource::time_jitter
};

// The records of arrays.columns: the same checks and τ0 as read_rate_records
// (regular, repeated and gapped time steps; |value| > 1e150), and NaN or
// infinite samples refused (NaN a missing sample with skip_missing).
// Throws io::DataError, RequestError (UnknownSampleInterval without a time
// column or a rate).
std::vector<RateRecord> rate_records(RateArrays arrays);

// A DataError if every sample is the same (adev: nothing to identify, no
// interval; refused before the work rather than failing after it). Missing
// samples are not compared.
void require_varying(const RateRecord& record);

}  // namespace resotherm::workflow
