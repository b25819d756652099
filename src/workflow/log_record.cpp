#include "resotherm/workflow/log_record.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "resotherm/io/column_list.hpp"
#include "resotherm/io/number_text.hpp"

namespace resotherm::workflow {

bool LogRecord::has(std::string_view name) const noexcept {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::size_t LogRecord::index(std::string_view name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it != names.end()) return static_cast<std::size_t>(it - names.begin());
  throw io::DataError(fmt::format("{}: no {} '{}' ({}s: {})", source, column_word, io::printable(name, 64), column_word,
                                  io::column_list(names)));
}

io::DataError LogRecord::error(std::size_t row, std::string_view column, std::string_view what) const {
  return io::DataError(fmt::format("{}, row {}: column '{}': {}", source, row + first_row, io::printable(column, 64), what));
}

namespace {

// A value as a CSV cell's number must be: finite (the reader refuses NaN
// and infinities as it refuses text).
void check_finite(const LogRecord& r, std::size_t row, std::string_view column, double v) {
  if (std::isfinite(v)) return;
  const io::NumberProblem why = std::isnan(v) ? io::NumberProblem::nan : io::NumberProblem::infinite;
  throw r.error(row, column, fmt::format("'{}' {}", std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf", io::describe(why)));
}

}  // namespace

double LogRecord::number(std::size_t column, std::size_t row) const {
  const double v = values[column][row];
  check_finite(*this, row, names[column], v);
  return v;
}

io::ColumnTable select_columns(const LogRecord& record, const std::vector<std::string>& names,
                               const io::ColumnTableOptions& options) {
  io::ColumnTable table;
  table.names = names;
  table.values.resize(names.size());
  std::vector<std::size_t> index;
  std::vector<char> may_miss(names.size(), 0);
  std::size_t increasing = names.size();
  for (std::size_t i = 0; i < names.size(); ++i) {
    index.push_back(record.index(names[i]));
    if (!options.increasing.empty() && names[i] == options.increasing) increasing = i;
    may_miss[i] = std::find(options.missing.begin(), options.missing.end(), names[i]) != options.missing.end();
  }
  const std::size_t n = record.rows();
  for (auto& v : table.values) v.reserve(n);
  table.line_numbers.reserve(n);
  double last_time = -INFINITY;
  for (std::size_t r = 0; r < n; ++r) {
    if (increasing < names.size()) {
      const double t = record.values[index[increasing]][r];
      check_finite(record, r, names[increasing], t);
      if (options.drop_repeated_times && t == last_time) {
        if (table.repeated_times++ == 0) table.first_repeated_line = r + record.first_row;
        continue;
      }
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double v = record.values[index[i]][r];
      if (may_miss[i] && std::isnan(v)) {
        table.values[i].push_back(NAN);
        continue;
      }
      check_finite(record, r, names[i], v);
      if (!(std::abs(v) <= options.max_abs))
        throw record.error(
            r, names[i],
            fmt::format("{} is too large (|value| > {})", io::format_number(v), io::format_number(options.max_abs)));
      if (i == increasing) {  // io::TimeOrder's rule and words
        if (!(v > last_time))
          throw record.error(
              r, names[i],
              fmt::format("time does not increase ({} after {})", io::format_number(v), io::format_number(last_time)));
        last_time = v;
      }
      table.values[i].push_back(v);
    }
    table.line_numbers.push_back(r + record.first_row);
  }
  if (table.rows() == 0) throw io::DataError(fmt::format("{}: no data rows", record.source));
  if (table.repeated_times * 100 > table.rows() + table.repeated_times)
    throw io::DataError(fmt::format("{}, row {}: column '{}': {} of {} rows repeat the time of the row before (more "
                                    "than 1 %, the first here): not a clock's resolution",
                                    record.source, table.first_repeated_line, options.increasing, table.repeated_times,
                                    table.rows() + table.repeated_times));
  if (table.rows() < options.min_rows)
    throw io::DataError(fmt::format("{}: {} data rows, at least {} needed", record.source, table.rows(), options.min_rows));
  return table;
}

}  // namespace resotherm::workflow
