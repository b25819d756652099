#include "resotherm/workflow/rate_record.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iterator>
#include <limits>

#include "resotherm/workflow/request_error.hpp"
#include "resotherm/core/rate_unit.hpp"
#include "resotherm/io/column_scan.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "overflow_check.hpp"

namespace resotherm::workflow {
namespace {

// Median of the steps, from at most ~10^5 of them spread over the record.
double median_step(const std::vector<double>& t) {
  const std::size_t steps = t.size() - 1;
  const std::size_t stride = std::max<std::size_t>(1, steps / 100000);
  std::vector<double> d;
  for (std::size_t i = 0; i < steps; i += stride) d.push_back(t[i + 1] - t[i]);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// Where a record's rows are, for messages: a file's cells (io::cell_error:
// `lines` when the input was streamed), a log in memory's rows (log set:
// "log.ulg: topic sensor_gyro:0, row 12: column 'x'", `lines` the rows'
// numbers), or arrays in memory named "label['column'][row]" (memory set;
// rows 0-based; "label[row]" for a column named as the label: one array).
struct Place {
  std::string path;
  char delimiter = ',';
  const std::vector<std::size_t>* lines = nullptr;
  bool memory = false;
  const LogRecord* log = nullptr;

  io::DataError error(std::size_t row, const std::string& column, std::string_view what) const {
    if (memory) return io::DataError(fmt::format("{}[{}]: {}", column_name(column), row, what));
    if (log) return log->error(row_number(row) - log->first_row, column, what);
    return io::cell_error(path, delimiter, row, *lines, column, what);
  }
  std::string column_name(const std::string& column) const {
    if (memory) return column == path ? path : fmt::format("{}['{}']", path, column);
    return fmt::format("{}: column '{}'", io::shown_path(path), column);
  }
  // A log's row `row` (of those read) as its messages number it.
  std::size_t row_number(std::size_t row) const { return (*lines)[row]; }
};

// Where a time column skips whole steps: before data row `row`, `missing`
// samples.
struct TimeGap {
  std::size_t row = 0;
  std::size_t missing = 0;
};

// Regular sampling is what every statistic here assumes: a step more than
// `jitter` (a fraction) off the median is a gap or jitter, refused naming
// its cell (io::cell_error: `lines` when the input was streamed). A step of
// 0 is a row whose time repeats the one before: followed by a step of two
// τ0, a clock too coarse for the rate (the sample is real: kept); followed
// by one τ0, a row written twice (dropped, its row returned in `repeated`).
// With fill_gaps a step of k·τ0 (k ≥ 2, within `jitter` of τ0) is a gap of
// k − 1 samples, returned; anything else is still refused.
struct StepCheck {
  std::vector<TimeGap> gaps;
  std::vector<std::size_t> repeated;  // data rows (0-based) written twice, to drop
  std::size_t coarse = 0;             // rows whose time repeats a tick of a coarse clock (kept)
  std::size_t first_repeat = 0;       // data row of the first of either
};

StepCheck check_regular_steps(const std::vector<double>& t, const Place& place, const std::string& tcol,
                              bool fill_gaps, double jitter) {
  const double tau0 = median_step(t);
  StepCheck out;
  std::size_t filled = 0;
  const double mean_rate_hz = static_cast<double>(t.size() - 1) / (t.back() - t.front());
  auto near = [&](double step, double k) { return tau0 > 0 && std::abs(step - k * tau0) <= jitter * tau0; };
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double step = t[i + 1] - t[i];
    if (near(step, 1.0)) continue;
    if (step == 0.0 && tau0 > 0) {
      if (out.repeated.empty() && out.coarse == 0) out.first_repeat = i + 1;
      const bool tick = i + 2 < t.size() && near(t[i + 2] - t[i + 1], 2.0);
      if (tick) {
        ++out.coarse;
        ++i;  // the double step after it is the same tick
      } else {
        out.repeated.push_back(i + 1);
      }
      continue;
    }
    if (!(step > 0))  // backwards: no median step to compare with
      throw place.error(i + 1, tcol, fmt::format("time does not increase (step {} s after the previous row)", step));
    const double k = tau0 > 0 ? std::round(step / tau0) : 0.0;
    // (More missing than 9 times the samples read: not a record worth filling.)
    if (fill_gaps && k >= 2 && std::abs(step - k * tau0) <= jitter * tau0 &&
        k - 1 <= 9.0 * static_cast<double>(t.size()) - static_cast<double>(filled)) {
      out.gaps.push_back({i + 1, static_cast<std::size_t>(k) - 1});
      filled += out.gaps.back().missing;
      continue;
    }
    throw place.error(
        i + 1, tcol,
        fill_gaps
            ? fmt::format("time step {} s after the previous row is not a whole number of median steps {} s (within "
                          "{:g} % of one step), or fills more than 9 samples per sample read: irregular sampling",
                          step, tau0, 100 * jitter)
            : fmt::format("time step {} s after the previous row differs from the median step {} s by more than {:g} %: "
                          "irregular or gapped sampling (mean rate {:.6g} Hz over the record); --time-jitter F accepts "
                          "steps within F of the median, --rate-hz ignores the time column, adev --missing skip fills "
                          "gaps of whole steps",
                          step, tau0, 100 * jitter, mean_rate_hz));
  }
  // A clock's resolution repeats a few rows in a thousand; many more is not that.
  const std::size_t repeats = out.repeated.size() + out.coarse;
  if (repeats * 100 > t.size())
    throw place.error(out.first_repeat, tcol,
                      fmt::format("{} of {} rows repeat the time of the row before (more than 1 %, the first here): "
                                  "not a clock's resolution",
                                  repeats, t.size()));
  return out;
}

// The rows of `v` at `rows` (ascending) left out.
template <typename T>
void drop_rows(std::vector<T>& v, const std::vector<std::size_t>& rows) {
  if (rows.empty() || v.empty()) return;
  std::size_t w = 0, next = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (next < rows.size() && rows[next] == i) {
      ++next;
      continue;
    }
    v[w++] = v[i];
  }
  v.resize(w);
}

// The gaps' rows as they are once the repeated rows are dropped.
void shift_gaps(std::vector<TimeGap>& gaps, const std::vector<std::size_t>& repeated) {
  for (TimeGap& g : gaps)
    g.row -= static_cast<std::size_t>(std::lower_bound(repeated.begin(), repeated.end(), g.row) - repeated.begin());
}

// The missing samples of r.y (NaN cells) counted, the time gaps (of
// column `tcol`) filled with NaN, and where the first of either is.
void record_missing(RateRecord& r, const std::vector<TimeGap>& gaps, const Place& place, const std::string& tcol) {
  const auto nan_cell = std::find_if(r.y.begin(), r.y.end(), [](double v) { return std::isnan(v); });
  r.missing_cells = static_cast<std::size_t>(std::count_if(nan_cell, r.y.end(), [](double v) { return std::isnan(v); }));
  const std::size_t cell_row = static_cast<std::size_t>(nan_cell - r.y.begin());
  const bool gap_first = !gaps.empty() && gaps.front().row < cell_row;
  const std::size_t first_row = gap_first ? gaps.front().row : cell_row;
  if (first_row < r.y.size()) {
    r.first_missing_column = gap_first ? tcol : r.column;
    if (place.memory) {  // (the index stands where a file's line is named)
      r.first_missing_line = first_row;
      r.first_missing_at = fmt::format("{}:{}", io::shown_path(r.path), first_row);
    } else if (place.log) {
      // The line is that of the log as CSV (`resotherm convert`: the header, then row 0).
      const std::size_t index = place.row_number(first_row) - place.log->first_row;
      r.first_missing_line = index + 2;
      r.first_missing_at = fmt::format("{}, row {}", place.log->source, place.row_number(first_row));
    } else {
      const io::CellPosition at = io::cell_position(r.path, place.delimiter, first_row, r.first_missing_column);
      r.first_missing_line = place.lines->size() == r.y.size() ? (*place.lines)[first_row] : at.line;
      r.first_missing_at = fmt::format("{}:{}{}", io::shown_path(r.path), r.first_missing_line,
                                       at.col ? fmt::format(":{}", at.col) : "");
    }
  }
  if (gaps.empty()) return;
  for (const TimeGap& g : gaps) r.filled_samples += g.missing;
  std::vector<double> y;
  y.reserve(r.y.size() + r.filled_samples + 1);
  std::size_t from = 0;
  for (const TimeGap& g : gaps) {
    y.insert(y.end(), r.y.begin() + static_cast<std::ptrdiff_t>(from), r.y.begin() + static_cast<std::ptrdiff_t>(g.row));
    y.insert(y.end(), g.missing, std::numeric_limits<double>::quiet_NaN());
    from = g.row;
  }
  y.insert(y.end(), r.y.begin() + static_cast<std::ptrdiff_t>(from), r.y.end());
  r.y = std::move(y);
}

void refuse_out_of_scale(const std::vector<double>& y, const Place& place, const std::string& column,
                         const char* use) {
  double largest = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (std::abs(y[i]) > 1e150)
      throw place.error(i, column,
                        fmt::format("{} is too large for {} (|value| > 1e150: its squares overflow)", y[i], use));
    if (std::abs(y[i]) > largest) largest = std::abs(y[i]);
  }
  if (largest > 0 && largest < 1e-150)
    throw io::DataError(fmt::format("{}: every value is below 1e-150 in size (the largest {}): their squares "
                                    "underflow in {}; scale the column (another unit)",
                                    place.column_name(column), largest, use));
}

// Arrays hold what a file's parser refuses: infinities, and NaN (a missing
// sample where missing samples are allowed).
void refuse_non_finite(const std::vector<double>& v, const Place& place, const std::string& column, bool nan_missing) {
  bool bad = false;
  for (double x : v) bad |= !std::isfinite(x);
  if (!bad) return;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]) && !(nan_missing && std::isnan(v[i])))
      throw place.error(i, column, fmt::format("{} is not a finite number{}", v[i],
                                               std::isnan(v[i]) ? " (a missing sample: --missing skip)" : ""));
}

// The sample interval's options checked, the records named (their unit: the
// option's, else the column name's suffix).
std::vector<RateRecord> named_records(const RateSource& source, const std::vector<std::string>& columns) {
  if (!(source.time_jitter > 0 && source.time_jitter < 0.5))
    throw RequestError(fmt::format("the time jitter must be a fraction of the step above 0 and below 0.5, not {}",
                                   source.time_jitter));
  std::vector<RateRecord> out(columns.size());
  for (std::size_t k = 0; k < columns.size(); ++k) {
    out[k].path = source.input;
    out[k].column = columns[k];
    // A suffix like rate_comp's says nothing of the unit: unknown.
    out[k].unit = source.unit ? *source.unit : model::RateUnitLabel{core::rate_unit_of_column(columns[k]), {}};
  }
  if (source.time_col && source.rate_hz) throw RequestError("give either a time column or a sample rate, not both");
  // (Beyond this range the τ of the statistics overflow or vanish.)
  if (source.rate_hz && !(*source.rate_hz >= 1e-9 && *source.rate_hz <= 1e12))
    throw RequestError("the sample rate must be between 1e-9 and 1e12 Hz");
  return out;
}

void require_distinct(const std::vector<std::string>& columns, const std::optional<std::string>& tcol) {
  for (const std::string& c : columns) {
    if (tcol && c == *tcol) throw RequestError(fmt::format("column '{}' is the time column, not a rate", c));
    if (std::count(columns.begin(), columns.end(), c) > 1) throw RequestError(fmt::format("column '{}' is asked for twice", c));
  }
}

// What every read sets up first: the records named, and the time column
// (the option's, else time_s when `has_time_s()` says the input has it;
// none at a given rate), checked against the columns. UnknownSampleInterval
// `unknown` when neither a time column nor a rate is known.
struct RecordsToRead {
  std::vector<RateRecord> records;
  std::optional<std::string> time_col;  // none: at source.rate_hz
};

RecordsToRead records_to_read(const RateSource& source, const std::vector<std::string>& columns,
                              const std::function<bool()>& has_time_s, const std::string& unknown) {
  RecordsToRead r{named_records(source, columns), source.time_col};
  if (!r.time_col && !source.rate_hz) {
    if (!has_time_s()) throw UnknownSampleInterval(unknown);
    r.time_col = "time_s";
  }
  require_distinct(columns, r.time_col);
  return r;
}

// Records at a given sample rate: the values checked, τ0 = 1/rate.
void finish_at_rate(std::vector<RateRecord>& out, std::vector<std::vector<double>>& values, const Place& place,
                    const RateSource& source, const std::string& rate_text) {
  for (std::size_t k = 0; k < out.size(); ++k) {
    RateRecord& r = out[k];
    r.y = std::move(values[k]);
    refuse_out_of_scale(r.y, place, r.column, "the statistics");
    if (source.skip_missing) record_missing(r, {}, place, "");
    r.tau0_s = 1.0 / *source.rate_hz;
    r.tau0_source = rate_text;
  }
}

// "n of N rows repeat the time of the row before (the first at line L): ...".
std::string repeated_rows_note(const StepCheck& check, std::size_t rows, const Place& place, const std::string& tcol) {
  if (check.repeated.empty() && !check.coarse) return "";
  std::string first;
  if (place.memory) {
    first = fmt::format("{}[{}]", place.column_name(tcol), check.first_repeat);
  } else if (place.log) {
    first = fmt::format("row {}", place.row_number(check.first_repeat));
  } else {
    const io::CellPosition at = io::cell_position(place.path, place.delimiter, check.first_repeat, tcol);
    first = fmt::format("line {}", place.lines->empty() ? at.line : (*place.lines)[check.first_repeat]);
  }
  std::string note = fmt::format("{} of {} rows repeat the time of the row before (the first at {}): ",
                                 check.repeated.size() + check.coarse, rows, first);
  if (check.coarse)
    note += fmt::format("{} a tick of a coarse clock, the step after it two samples long (kept)", check.coarse);
  if (!check.repeated.empty())
    note += fmt::format("{}{} written twice, one step before the next (dropped)", check.coarse ? "; " : "",
                        check.repeated.size());
  return note;
}

// Records with a time column `tcol` whose steps are summarised in `steps`:
// the values checked, the steps checked row by row (time_values() gives
// the column) unless the summary settles it: every step within
// 1 + 0.9·jitter of every other is within jitter of the median. Repeated
// rows dropped, gaps filled (skip_missing), τ0 the mean step over the
// whole record (gaps filled): more digits than the median.
void finish_timed(std::vector<RateRecord>& out, std::vector<std::vector<double>>& values, const io::StepSummary& steps,
                  const std::function<std::vector<double>()>& time_values, const Place& place, const std::string& tcol,
                  const RateSource& source) {
  if (steps.count < 2)
    throw io::DataError(fmt::format("{}: one row: a time column needs at least 2 to give the sample interval",
                                    place.memory ? place.path : io::shown_path(place.path)));
  for (std::size_t k = 0; k < out.size(); ++k) refuse_out_of_scale(values[k], place, out[k].column, "the statistics");
  StepCheck check;
  if (!(steps.min_step > 0 && steps.max_step <= (1.0 + 0.9 * source.time_jitter) * steps.min_step))
    check = check_regular_steps(time_values(), place, tcol, source.skip_missing, source.time_jitter);
  const std::string repeated_note = repeated_rows_note(check, steps.count, place, tcol);
  std::vector<std::size_t> lines = *place.lines;
  drop_rows(lines, check.repeated);
  Place kept = place;
  kept.lines = &lines;
  shift_gaps(check.gaps, check.repeated);
  for (std::size_t k = 0; k < out.size(); ++k) {
    RateRecord& r = out[k];
    r.y = std::move(values[k]);
    drop_rows(r.y, check.repeated);
    if (!repeated_note.empty()) r.notes.push_back(repeated_note);
    if (source.skip_missing) record_missing(r, check.gaps, kept, tcol);
    r.tau0_s = (steps.last - steps.first) /
               static_cast<double>(steps.count - check.repeated.size() + r.filled_samples - 1);
    r.tau0_source = fmt::format("time column '{}'", tcol);
  }
}

}  // namespace

void detail::refuse_out_of_scale(const std::vector<double>& y, const std::vector<std::size_t>& lines,
                                 const std::string& path, char delimiter, const std::string& column, const char* use) {
  workflow::refuse_out_of_scale(y, {.path = path, .delimiter = delimiter, .lines = &lines}, column, use);
}

void detail::refuse_out_of_scale(const std::vector<double>& y, const std::vector<std::size_t>& rows,
                                 const LogRecord& log, const std::string& column, const char* use) {
  workflow::refuse_out_of_scale(y, {.path = log.source, .lines = &rows, .log = &log}, column, use);
}

void require_varying(const RateRecord& r) {
  const auto first = std::find_if(r.y.begin(), r.y.end(), [](double v) { return !std::isnan(v); });
  if (first == r.y.end()) {
    if (!r.y.empty())
      throw io::DataError(fmt::format("{}: column '{}': every sample is missing", io::shown_path(r.path), r.column));
    return;
  }
  const std::size_t present = r.y.size() - r.missing_cells - r.filled_samples;
  if (present > 1 && std::all_of(first, r.y.end(), [&](double v) { return std::isnan(v) || v == *first; }))
    throw io::DataError(fmt::format("{}: column '{}': every sample is {}: a constant record has no deviation, "
                                    "noise type or confidence interval to give",
                                    io::shown_path(r.path), r.column, *first));
}

std::vector<RateRecord> read_rate_records(const RateSource& source, const std::vector<std::string>& columns) {
  const std::string& path = source.input;
  const char delimiter = io::delimiter_option(source.delimiter);
  // Named members, not a structured binding: clang 14 (the fuzz build's)
  // cannot capture a binding in a lambda.
  RecordsToRead read = records_to_read(
      source, columns,
      [&] {
        // stdin or a pipe given by path cannot be read twice: assume the default name
        if (path == "-" || !std::filesystem::is_regular_file(path)) return true;
        const auto header = io::CsvReader(path, {.delimiter = delimiter}).header();
        return std::find(header.begin(), header.end(), "time_s") != header.end();
      },
      fmt::format("{} has no column 'time_s': the sample interval is unknown", io::shown_path(path)));
  std::vector<RateRecord>& out = read.records;
  const std::optional<std::string>& tcol = read.time_col;
  io::ColumnScanOptions options;
  options.delimiter = delimiter;
  if (source.skip_missing) options.missing = columns;
  if (source.rate_hz) {
    auto cols = io::scan_columns(path, columns, options);
    finish_at_rate(out, cols.values, {.path = path, .delimiter = delimiter, .lines = &cols.line_numbers}, source,
                   fmt::format("--rate-hz {}", *source.rate_hz));
    return out;
  }
  // A file that can be read twice has its time column first only
  // summarised (the steps' range, not the values), without storing 10^7
  // times; the column is read again when the summary does not settle it.
  const bool twice = std::filesystem::is_regular_file(path);
  io::ColumnScanOptions plain = options;  // without the summary
  plain.missing = {};
  if (twice) options.summarise = {*tcol};
  std::vector<std::string> names = {*tcol};
  names.insert(names.end(), columns.begin(), columns.end());
  auto cols = io::scan_columns(path, names, options);
  io::StepSummary steps = cols.steps[0];
  for (double t : cols.values[0]) steps.add(t);  // when not summarised
  std::vector<std::vector<double>> values(std::make_move_iterator(cols.values.begin() + 1),
                                          std::make_move_iterator(cols.values.end()));
  const auto time_values = [&] { return twice ? io::scan_columns(path, {*tcol}, plain).values[0] : cols.values[0]; };
  finish_timed(out, values, steps, time_values, {.path = path, .delimiter = delimiter, .lines = &cols.line_numbers},
               *tcol, source);
  return out;
}

std::vector<RateRecord> rate_records(const LogRecord& log, const RateSource& given,
                                     const std::vector<std::string>& columns) {
  RateSource source = given;
  source.input = log.source;
  auto [out, tcol] = records_to_read(
      source, columns, [&] { return log.has("time_s"); },
      fmt::format("{} has no column 'time_s': the sample interval is unknown", log.source));
  std::vector<std::string> names = columns;
  if (!source.rate_hz) names.insert(names.begin(), *tcol);
  io::ColumnTableOptions options;
  if (source.skip_missing) options.missing = columns;
  io::ColumnTable table = select_columns(log, names, options);
  const Place place{.path = log.source, .lines = &table.line_numbers, .log = &log};
  if (source.rate_hz) {
    finish_at_rate(out, table.values, place, source, fmt::format("--rate-hz {}", *source.rate_hz));
    return out;
  }
  io::StepSummary steps;
  for (double t : table.values[0]) steps.add(t);
  std::vector<std::vector<double>> values(std::make_move_iterator(table.values.begin() + 1),
                                          std::make_move_iterator(table.values.end()));
  finish_timed(out, values, steps, [&] { return table.values[0]; }, place, *tcol, source);
  return out;
}

std::vector<RateRecord> rate_records(RateArrays arrays) {
  RateSource source;
  source.input = arrays.label;
  if (!arrays.time_s.empty() || !arrays.time_column.empty())
    source.time_col = arrays.time_column.empty() ? "time_s" : arrays.time_column;
  source.rate_hz = arrays.rate_hz;
  source.unit = arrays.unit;
  source.skip_missing = arrays.skip_missing;
  source.time_jitter = arrays.time_jitter;
  std::vector<RateRecord> out = records_to_read(
      source, arrays.columns, [] { return false; },
      fmt::format("{}: no time column and no sample rate: the sample interval is unknown", arrays.label)).records;
  const Place place{.path = arrays.label, .memory = true};
  const std::vector<std::size_t> no_lines;
  for (std::size_t k = 0; k < arrays.columns.size(); ++k) {
    if (arrays.values[k].size() != arrays.values.front().size() ||
        (source.time_col && arrays.values[k].size() != arrays.time_s.size()))
      throw RequestError(fmt::format("{}: the columns differ in length", place.column_name(arrays.columns[k])));
    refuse_non_finite(arrays.values[k], place, arrays.columns[k], arrays.skip_missing);
  }
  if (source.rate_hz) {
    finish_at_rate(out, arrays.values, place, source, fmt::format("rate_hz {}", *source.rate_hz));
    return out;
  }
  refuse_non_finite(arrays.time_s, place, *source.time_col, false);
  io::StepSummary steps;
  for (double t : arrays.time_s) steps.add(t);
  Place timed = place;
  timed.lines = &no_lines;
  finish_timed(out, arrays.values, steps, [&] { return arrays.time_s; }, timed, *source.time_col, source);
  return out;
}

}  // namespace resotherm::workflow
