#include "resotherm/workflow/calibration_log.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "resotherm/calib/log_units.hpp"
#include "resotherm/io/column_scan.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/file_digest.hpp"
#include "resotherm/workflow/calibrate.hpp"
#include "resotherm/workflow/column_names.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {

namespace {

// A pre-averaged table holds one row per temperature; more rows than this
// without a time column is far more likely a time series whose time column
// has another name.
constexpr std::size_t max_points_rows = 200;

// One column cannot play two parts (--temp-col freq_hz fitted k = 1 ± 0,
// exit 0); `roles` holds (option, column) pairs, and one option may name a
// column more than once (a frequency column shared by axes).
void refuse_shared_columns(const std::vector<std::pair<const char*, std::string>>& roles) {
  for (std::size_t i = 0; i < roles.size(); ++i)
    for (std::size_t j = i + 1; j < roles.size(); ++j)
      if (roles[i].second == roles[j].second && std::string_view(roles[i].first) != roles[j].first)
        throw RequestError(fmt::format("column '{}' is given as both {} and {}", io::printable(roles[i].second, 64),
                                       roles[i].first, roles[j].first));
}

// The one value of a `device_id` column constant over the log, when it is
// an id PX4 can hold (0 .. 2^32 − 1, an integer); a column that changes is
// not the id of one sensor.
std::optional<std::int64_t> constant_id(const std::vector<double>& v) {
  if (v.empty() || std::any_of(v.begin(), v.end(), [&](double d) { return d != v.front(); })) return std::nullopt;
  if (!(v.front() >= 0 && v.front() <= 4294967295.0) || v.front() != std::floor(v.front())) return std::nullopt;
  return static_cast<std::int64_t>(v.front());
}

// The same of a CSV file: a regular file only (a pipe cannot be read twice),
// read again for that column; not numbers is no id.
std::optional<std::int64_t> file_device_id(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) return std::nullopt;
  const std::vector<std::string> header = io::read_header(path);
  if (std::find(header.begin(), header.end(), "device_id") == header.end()) return std::nullopt;
  try {
    return constant_id(io::scan_columns(path, {"device_id"}).values.front());
  } catch (const io::DataError&) {
    return std::nullopt;
  }
}

// A CSV reader and a record seen alike by the layout's choice.
struct CsvSource {
  io::CsvReader& reader;
  bool has(const std::string& name) const { return reader.has_column(name); }
  void require(const std::string& name) const { (void)reader.column(name); }
  io::ColumnTable read(const std::vector<std::string>& names, io::ColumnTableOptions o) const {
    return io::read_columns(reader, names, o);
  }
};
struct RecordSource {
  const LogRecord& record;
  bool has(const std::string& name) const { return record.has(name); }
  void require(const std::string& name) const { (void)record.index(name); }
  io::ColumnTable read(const std::vector<std::string>& names, const io::ColumnTableOptions& o) const {
    return select_columns(record, names, o);
  }
};

// The whole-log and point layouts of the model's terms beyond the paper (a
// sensor, no reference, a rate table, several axes, the ramp, other units).
template <class Source>
void read_series(const Source& src, const CalibrateArgs& a, const CalibrationColumns& cols, CalibrationLog& log) {
  const bool sensor = !a.sensor_col.empty();
  std::vector<std::string> names;
  std::vector<std::pair<const char*, std::string>> roles;
  const auto add = [&](const char* option, const std::string& name) { names.push_back(name), roles.emplace_back(option, name); };
  if (a.points || (!src.has(a.time_col) && a.method != "ramp")) {
    log.layout = CalibrationLayout::point_series;
    if (a.no_reference || !a.ref_rate_col.empty())
      throw RequestError(
          fmt::format("--points: a table of points cannot be calibrated with {}",
                      (a.no_reference ? "--no-reference (the bias needs a temperature)"
                                      : "--ref-rate-col (a scale factor needs the rate-table segments of a log)")));
    add(sensor ? "--sensor-col" : "--temp-col", sensor ? a.sensor_col : a.temp_col);
    if (!sensor)
      for (const auto& f : cols.freq) add("--freq-col", f);
    for (const auto& r : cols.rate) add("--rate-col", r);
    refuse_shared_columns(roles);
    log.table = src.read(names, {.min_rows = 1, .delimiter = 0, .max_abs = 1e150});
    return;
  }
  log.layout = CalibrationLayout::series;
  add("--time-col", a.time_col);
  if (!sensor && !a.no_reference) add("--temp-col", a.temp_col);
  if (sensor) add("--sensor-col", a.sensor_col);
  if (!sensor)
    for (const auto& f : cols.freq) add("--freq-col", f);
  for (const auto& r : cols.rate) add("--rate-col", r);
  if (!a.ref_rate_col.empty()) add("--ref-rate-col", a.ref_rate_col);
  refuse_shared_columns(roles);
  log.table = src.read(names, {.increasing = a.time_col, .drop_repeated_times = true, .min_rows = 1, .delimiter = 0,
                               .max_abs = 1e150});
}

// The layout from the options and the header, then its columns read: one
// pass over one source (stdin works too).
template <class Source>
void read_layout(const Source& src, const CalibrateArgs& a, const CalibrationColumns& cols, CalibrationLog& log) {
  const bool sensor = !a.sensor_col.empty();
  const bool beyond_paper = sensor || a.no_reference || !a.ref_rate_col.empty() || cols.rate.size() > 1 || a.method == "ramp" ||
                  a.time_unit != "s" || a.freq_unit != "Hz" || a.temp_unit != "C";
  if (!sensor && !a.no_reference && !src.has(a.temp_col)) {
    try {
      src.require(a.temp_col);
    } catch (const io::DataError& e) {
      throw io::DataError(
          fmt::format("{}: the thermometer f = k·T + f0 needs a reference temperature; name it with --temp-col, or use "
                      "--sensor-col or --no-reference",
                      e.what()));
    }
  }
  if (beyond_paper) return read_series(src, a, cols, log);
  // One axis, a frequency thermometer: points (no time column) or plateaus.
  const bool points = a.points || !src.has(a.time_col);
  log.layout = points ? CalibrationLayout::points : CalibrationLayout::plateaus;
  const std::string& freq = cols.freq.front();
  const std::string& rate = cols.rate.front();
  std::vector<std::string> names = {a.temp_col, freq, rate};
  if (!points) names.insert(names.begin(), a.time_col);
  refuse_shared_columns({{"--temp-col", a.temp_col}, {"--freq-col", freq}, {"--rate-col", rate},
                         {"--time-col", points ? "" : a.time_col}});
  log.table = src.read(names, {.increasing = points ? "" : a.time_col, .drop_repeated_times = true, .min_rows = 1,
                               .delimiter = 0, .max_abs = 1e150});
  if (points && !a.points && log.table.rows() > max_points_rows) src.require(a.time_col);  // "no column 'time_s' (...)"
}

}  // namespace

CalibrationColumns calibration_columns(const CalibrateArgs& args) {
  if (!calib::time_unit(args.time_unit))
    throw RequestError(fmt::format("--time-unit: expected s, ms or us, got '{}'", args.time_unit));
  if (!calib::freq_unit(args.freq_unit))
    throw RequestError(fmt::format("--freq-unit: expected Hz or kHz, got '{}'", args.freq_unit));
  if (!calib::temp_unit(args.temp_unit))
    throw RequestError(fmt::format("--temp-unit: expected C or K, got '{}'", args.temp_unit));
  if (args.method != "auto" && args.method != "plateaus" && args.method != "ramp")
    throw RequestError(fmt::format("--method: expected auto, plateaus or ramp, got '{}'", args.method));
  CalibrationColumns c{column_names(args.rate_col, "--rate-col"), column_names(args.freq_col, "--freq-col")};
  refuse_repeated_names(c.rate, "--rate-col");  // each axis is one column
  if (c.freq.size() != 1 && c.freq.size() != c.rate.size())
    throw RequestError(fmt::format("--freq-col: give one frequency column for all axes or one per --rate-col ({})",
                                   c.rate.size()));
  return c;
}

CalibrationLog read_calibration_log(const CalibrateArgs& args) {
  const CalibrationColumns cols = calibration_columns(args);
  io::CsvReader reader(args.input, {.delimiter = io::delimiter_option(args.delimiter)});
  CalibrationLog log;
  read_layout(CsvSource{reader}, args, cols, log);
  log.source.name = args.input;
  log.source.shown = reader.path();
  log.source.input = args.input;
  if (std::filesystem::is_regular_file(args.input)) log.source.input_sha256 = io::sha256_hex_of_file(args.input);
  log.source.device_id = file_device_id(args.input);
  return log;
}

CalibrationLog calibration_log(const LogRecord& record, const CalibrateArgs& args) {
  const CalibrationColumns cols = calibration_columns(args);
  CalibrationLog log;
  read_layout(RecordSource{record}, args, cols, log);
  log.source.name = log.source.shown = record.source;
  log.source.input = record.file.empty() ? record.source : record.file;
  if (!record.file.empty() && std::filesystem::is_regular_file(record.file))
    log.source.input_sha256 = io::sha256_hex_of_file(record.file);
  log.source.notes = record.notes;
  if (record.has("device_id")) log.source.device_id = constant_id(record.values[record.index("device_id")]);
  return log;
}

}  // namespace resotherm::workflow
