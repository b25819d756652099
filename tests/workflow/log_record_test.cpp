#include "resotherm/workflow/log_record.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

using resotherm::workflow::LogRecord;
using resotherm::workflow::select_columns;

LogRecord record(std::vector<double> t, std::vector<double> x) {
  LogRecord r;
  r.source = "data";
  r.first_row = 0;
  r.names = {"t", "x", "label"};
  const std::size_t n = t.size();
  r.values = {std::move(t), std::move(x), std::vector<double>(n, 7.0)};
  return r;
}

std::string error_of(const LogRecord& r, const resotherm::io::ColumnTableOptions& o) {
  try {
    (void)select_columns(r, {"t", "x"}, o);
  } catch (const resotherm::io::DataError& e) {
    return e.what();
  }
  return "";
}

TEST(LogRecord, SelectsTheNamedColumnsInTheirOrder) {
  const LogRecord r = record({0, 1, 2}, {5, 6, 7});
  const auto t = select_columns(r, {"x", "t"}, {.increasing = "t"});
  EXPECT_EQ(t.names, (std::vector<std::string>{"x", "t"}));
  EXPECT_EQ(t.values[0], (std::vector<double>{5, 6, 7}));
  EXPECT_EQ(t.line_numbers, (std::vector<std::size_t>{0, 1, 2}));
}

TEST(LogRecord, AppliesTheCsvRulesNamingRowAndColumn) {
  EXPECT_EQ(error_of(record({0, 1, 2}, {5, NAN, 7}), {}), "data, row 1: column 'x': 'nan' is NaN");
  EXPECT_EQ(error_of(record({0, 1, 2}, {5, -INFINITY, 7}), {}).substr(0, 33), "data, row 1: column 'x': '-inf' i");
  EXPECT_EQ(error_of(record({0, 1, 2}, {5, 2e150, 7}), {.max_abs = 1e150}),
            "data, row 1: column 'x': 2e+150 is too large (|value| > 1e+150)");
  EXPECT_EQ(error_of(record({0, 2, 1}, {5, 6, 7}), {.increasing = "t"}),
            "data, row 2: column 't': time does not increase (1 after 2)");
  EXPECT_EQ(error_of(record({0, 1}, {5, 6}), {.min_rows = 3}), "data: 2 data rows, at least 3 needed");
  // NaN is a missing sample where asked for.
  EXPECT_TRUE(std::isnan(select_columns(record({0, 1}, {NAN, 6}), {"x"}, {.missing = {"x"}}).values[0][0]));
}

TEST(LogRecord, DropsRepeatedTimesUpToOnePercent) {
  std::vector<double> t, x;
  for (int i = 0; i < 300; ++i) t.push_back(i == 100 ? 99 : i), x.push_back(i);
  const auto table = select_columns(record(t, x), {"t", "x"}, {.increasing = "t", .drop_repeated_times = true});
  EXPECT_EQ(table.rows(), 299u);
  EXPECT_EQ(table.repeated_times, 1u);
  EXPECT_EQ(table.first_repeated_line, 100u);
  for (int i = 0; i < 300; i += 50) t[i + 1] = t[i];
  EXPECT_NE(error_of(record(t, x), {.increasing = "t", .drop_repeated_times = true})
                .find("rows repeat the time of the row before (more than 1 %"),
            std::string::npos);
}

TEST(LogRecord, NamesAMissingColumnWithItsWord) {
  LogRecord r = record({0}, {1});
  try {
    (void)r.index("y");
    ADD_FAILURE();
  } catch (const resotherm::io::DataError& e) {
    EXPECT_EQ(std::string(e.what()), "data: no column 'y' (columns: t, x, label)");
  }
}

}  // namespace
