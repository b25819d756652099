// core::ThermometerKind: one name per kind, and the parser that inverts it.
#include "resotherm/core/thermometer.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using namespace resotherm::core;

TEST(ThermometerKind, NamesAreTheModelFilesSpelling) {
  EXPECT_STREQ(thermometer_kind_name(ThermometerKind::frequency), "frequency");
  EXPECT_STREQ(thermometer_kind_name(ThermometerKind::sensor), "sensor");
  EXPECT_STREQ(thermometer_kind_name(ThermometerKind::none), "none");
  static_assert(parse_thermometer_kind("sensor") == ThermometerKind::sensor);
}

TEST(ThermometerKind, ParseInvertsTheNameAndRefusesOtherText) {
  for (ThermometerKind k : {ThermometerKind::frequency, ThermometerKind::sensor, ThermometerKind::none})
    EXPECT_EQ(parse_thermometer_kind(std::string(thermometer_kind_name(k))), k);
  EXPECT_FALSE(parse_thermometer_kind("Sensor").has_value());  // case matters: MODEL.json is written lower-case
  EXPECT_FALSE(parse_thermometer_kind("").has_value());
  EXPECT_FALSE(parse_thermometer_kind("?").has_value());
}

}  // namespace
