#include "resotherm/workflow/rate_record.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "resotherm/workflow/request_error.hpp"
#include "resotherm/core/rate_unit.hpp"
#include "resotherm/io/column_scan.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"

namespace resotherm::workflow {
namespace {

// The unit a column name ends in, if it is a rate unit we know (rate_dph ->
// "dph"); otherwise "" (a suffix like rate_comp's says nothing of the unit).
std::string unit_of(const std::string& column) { return std::string(core::suffix(core::rate_unit_of_column(column))); }

std::string shown(const std::string& path) { return path == "-" ? "<stdin>" : path; }

// Median of the steps, from at most ~10^5 of them spread over the record.
double median_step(const std::vector<double>& t) {
  const std::size_t steps = t.size() - 1;
  const std::size_t stride = std::max<std::size_t>(1, steps / 100000);
  std::vector<double> d;
  for (std::size_t i = 0; i < steps; i += stride) d.push_back(t[i + 1] - t[i]);
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// Regular sampling is what every statistic here assumes: a step more than
// 1 % off the median is a gap or jitter, refused with the line it is on
// (from `lines` when the input was streamed, else by rescanning the file).
void check_regular_steps(const std::vector<double>& t, const std::vector<std::size_t>& lines, const std::string& path,
                         const std::string& tcol) {
  const double tau0 = median_step(t);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) {
    const double step = t[i + 1] - t[i];
    if (!(tau0 > 0) || !(std::abs(step - tau0) <= 0.01 * tau0)) {
      const std::size_t line = lines.empty() ? io::data_row_line(path, i + 1) : lines[i + 1];
      throw io::DataError(
          fmt::format("{}:{}: column '{}': time step {} s after the previous row differs from the median step {} s by "
                      "more than 1 %: irregular or gapped sampling; give a gap-free, regularly sampled record (or "
                      "--rate-hz to ignore the time column)",
                      shown(path), line, tcol, step, tau0));
    }
  }
}

// Squares of differences of samples beyond 1e150 overflow: the deviations
// would be inf (written as null). Refused up front, naming the first such
// sample's line.
void check_magnitudes(const std::vector<double>& y, const std::vector<std::size_t>& lines, const std::string& path,
                      const std::string& column) {
  for (std::size_t i = 0; i < y.size(); ++i)
    if (!(std::abs(y[i]) <= 1e150)) {
      const std::size_t line = lines.size() == y.size() ? lines[i] : io::data_row_line(path, i);
      throw io::DataError(fmt::format("{}:{}: column '{}': {} is too large for the statistics (|value| > 1e150: its "
                                      "squares overflow)",
                                      shown(path), line, column, y[i]));
    }
}

}  // namespace

void require_varying(const RateRecord& r) {
  if (r.y.size() > 1 && std::all_of(r.y.begin(), r.y.end(), [&](double v) { return v == r.y.front(); }))
    throw io::DataError(fmt::format("{}: column '{}': every sample is {}: a constant record has no deviation, "
                                    "noise type or confidence interval to give",
                                    shown(r.path), r.column, r.y.front()));
}

RateRecord read_rate_record(const std::string& path, const std::string& column,
                            const std::optional<std::string>& time_col, const std::optional<double>& rate_hz,
                            char delimiter) {
  RateRecord r;
  r.path = path;
  r.column = column;
  r.unit = unit_of(column);
  if (time_col && rate_hz) throw RequestError("give either a time column or a sample rate, not both");
  if (rate_hz && !(*rate_hz > 0 && std::isfinite(*rate_hz))) throw RequestError("the sample rate must be > 0 Hz");
  std::optional<std::string> tcol = time_col;
  // stdin or a pipe given by path cannot be read twice: assume the default name
  if (!tcol && !rate_hz && (path == "-" || !std::filesystem::is_regular_file(path))) tcol = "time_s";
  if (!tcol && !rate_hz) {
    const auto header = io::CsvReader(path, {.delimiter = delimiter}).header();
    if (std::find(header.begin(), header.end(), "time_s") == header.end())
      throw RequestError(shown(path) + " has no column 'time_s': the sample interval is unknown");
    tcol = "time_s";
  }
  if (rate_hz) {
    io::ColumnScanOptions options;
    options.delimiter = delimiter;
    auto cols = io::scan_columns(path, {column}, options);
    r.y = std::move(cols.values[0]);
    check_magnitudes(r.y, cols.line_numbers, path, column);
    r.tau0_s = 1.0 / *rate_hz;
    r.tau0_source = fmt::format("--rate-hz {}", *rate_hz);
  } else {
    // A file that can be read twice has its time column first only
    // summarised (the steps' range, not the values): when every step is
    // within 0.9 % of every other, each is within 1 % of the median and the
    // row-by-row check would pass, without storing 10^7 times. Otherwise
    // the column is read again and checked row by row.
    const bool twice = std::filesystem::is_regular_file(path);
    io::ColumnScanOptions options;
    options.delimiter = delimiter;
    const io::ColumnScanOptions plain = options;  // without the summary
    if (twice) options.summarise = {*tcol};
    auto cols = io::scan_columns(path, {*tcol, column}, options);
    r.y = std::move(cols.values[1]);
    check_magnitudes(r.y, cols.line_numbers, path, column);
    io::StepSummary steps = cols.steps[0];
    for (double t : cols.values[0]) steps.add(t);  // when not summarised
    if (steps.count < 2)
      throw io::DataError(shown(path) + ": one row: a time column needs at least 2 to give the sample interval");
    if (!(steps.min_step > 0 && steps.max_step <= 1.009 * steps.min_step))
      check_regular_steps(twice ? io::scan_columns(path, {*tcol}, plain).values[0] : cols.values[0],
                          cols.line_numbers, path,
                          *tcol);
    // The mean step over the whole record: more digits than the median.
    r.tau0_s = (steps.last - steps.first) / static_cast<double>(steps.count - 1);
    r.tau0_source = fmt::format("time column '{}'", *tcol);
  }
  return r;
}

RateRecord read_rate_record(const RateSource& source) {
  RateRecord r = read_rate_record(source.input, source.column, source.time_col, source.rate_hz,
                                  io::delimiter_option(source.delimiter));
  if (source.unit) r.unit = *source.unit;
  return r;
}

}  // namespace resotherm::workflow
