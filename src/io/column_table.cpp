#include "resotherm/io/column_table.hpp"

#include <fmt/core.h>

#include <algorithm>

#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/time_order.hpp"

namespace resotherm::io {

ColumnTable read_columns(const std::string& path, const std::vector<std::string>& names,
                         const ColumnTableOptions& options) {
  CsvReader reader(path, {.delimiter = options.delimiter});
  return read_columns(reader, names, options);
}

ColumnTable read_columns(CsvReader& reader, const std::vector<std::string>& names,
                         const ColumnTableOptions& options) {
  ColumnTable table;
  table.names = names;
  table.values.resize(names.size());
  std::vector<std::size_t> index;
  std::size_t increasing = names.size();
  std::vector<char> may_miss(names.size(), 0);
  for (std::size_t i = 0; i < names.size(); ++i) {
    index.push_back(reader.column(names[i]));
    if (!options.increasing.empty() && names[i] == options.increasing) increasing = i;
    may_miss[i] = std::find(options.missing.begin(), options.missing.end(), names[i]) != options.missing.end();
  }
  TimeOrder order;
  const auto missing_cell = [&](std::size_t i) {
    if (!may_miss[i]) return false;
    const NumberProblem p = parse_number(reader.cell(index[i])).problem;
    return p == NumberProblem::empty || p == NumberProblem::nan;
  };
  while (reader.next()) {
    if (options.drop_repeated_times && increasing < names.size() && order.repeats(reader.number(index[increasing]))) {
      if (table.repeated_times++ == 0) table.first_repeated_line = reader.line_number();
      continue;
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (missing_cell(i)) {
        table.values[i].push_back(NAN);
        continue;
      }
      const double v = reader.number(index[i]);
      if (!(std::abs(v) <= options.max_abs))
        reader.fail(index[i],
                    fmt::format("{} is too large (|value| > {})", format_number(v), format_number(options.max_abs)));
      if (i == increasing) order.check(reader, index[i], v);
      table.values[i].push_back(v);
    }
    table.line_numbers.push_back(reader.line_number());
  }
  if (table.rows() == 0) throw DataError(fmt::format("{}: header only, no data rows", reader.path()));
  if (table.repeated_times * 100 > table.rows() + table.repeated_times)
    throw DataError(fmt::format("{}:{}: column '{}': {} of {} rows repeat the time of the row before (more than 1 %, "
                                "the first here): not a clock's resolution",
                                reader.path(), table.first_repeated_line, options.increasing, table.repeated_times,
                                table.rows() + table.repeated_times));
  if (table.rows() < options.min_rows)
    throw DataError(fmt::format("{}: {} data rows, at least {} needed", reader.path(), table.rows(), options.min_rows));
  return table;
}

}  // namespace resotherm::io
