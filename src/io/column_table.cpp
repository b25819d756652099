#include "resotherm/io/column_table.hpp"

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
  for (std::size_t i = 0; i < names.size(); ++i) {
    index.push_back(reader.column(names[i]));
    if (!options.increasing.empty() && names[i] == options.increasing) increasing = i;
  }
  TimeOrder order;
  while (reader.next()) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double v = reader.number(index[i]);
      if (!(std::abs(v) <= options.max_abs))
        reader.fail(index[i], format_number(v) + " is too large (|value| > " + format_number(options.max_abs) + ")");
      if (i == increasing) order.check(reader, index[i], v);
      table.values[i].push_back(v);
    }
    table.line_numbers.push_back(reader.line_number());
  }
  if (table.rows() == 0) throw DataError(reader.path() + ": header only, no data rows");
  if (table.rows() < options.min_rows)
    throw DataError(reader.path() + ": " + std::to_string(table.rows()) + " data rows, at least " +
                    std::to_string(options.min_rows) + " needed");
  return table;
}

}  // namespace resotherm::io
