// Limits files: read in file order, every fault named at FILE:line:column.
#include "resotherm/io/limits_file.hpp"

#include <gtest/gtest.h>

#include "resotherm/io/data_error.hpp"

using namespace resotherm::io;

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_limits(text, "limits.json");
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(LimitsFile, AreReadInFileOrderWithTheirBoundsAndPlace) {
  const auto l = parse_limits("{\n  \"k_hz_per_c\": {\"min\": 0.05, \"max\": 0.06},\n  \"bias_stability_after\": {\"max\": 2}\n}",
                              "limits.json");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].quantity, "k_hz_per_c");
  EXPECT_EQ(*l[0].min, 0.05);
  EXPECT_EQ(*l[0].max, 0.06);
  EXPECT_EQ(l[0].line, 2);
  EXPECT_EQ(l[0].column, 3);
  EXPECT_EQ(l[1].quantity, "bias_stability_after");
  EXPECT_FALSE(l[1].min.has_value());
  EXPECT_EQ(*l[1].max, 2.0);
  EXPECT_EQ(l[1].line, 3);
}

TEST(LimitsFile, EveryFaultNamesFileLineAndColumn) {
  EXPECT_EQ(error_of("{\n  \"a\": {\"max\": 1},\n  \"b\": {\"max\": }\n}"), "limits.json:3:16: not valid JSON");
  EXPECT_EQ(error_of("[1, 2]"), "limits.json:1:1: limits must be an object of {\"quantity\": {\"min\": …, \"max\": …}}");
  EXPECT_EQ(error_of("{\"a\": 3}"), "limits.json:1:2: limit 'a' must be {\"min\": …, \"max\": …}");
  EXPECT_EQ(error_of("{\"a\": {}}"), "limits.json:1:2: limit 'a' has neither min nor max");
  EXPECT_EQ(error_of("{\"a\": {\"min\": 2, \"max\": 1}}"), "limits.json:1:2: limit 'a': min 2 is above max 1");
  EXPECT_EQ(error_of("{\"a\": {\"maximum\": 1}}"), "limits.json:1:8: limit 'a': unknown key 'maximum' (min or max)");
  EXPECT_EQ(error_of("{\"a\": {\"max\": \"1\"}}"), "limits.json:1:8: limit 'a': max must be a finite number");
  EXPECT_EQ(error_of("{\"a\": {\"max\": 1},\n \"a\": {\"max\": 2}}"), "limits.json:2:2: key \"a\" appears twice in one object");
  EXPECT_THROW(read_limits("/nonexistent/limits.json"), DataError);
}

