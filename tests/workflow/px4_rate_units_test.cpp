#include "resotherm/workflow/px4_rate_units.hpp"

#include <gtest/gtest.h>

namespace {

constexpr auto rad_per_s = resotherm::core::RateUnit::rad_per_s;
constexpr auto unknown = resotherm::core::RateUnit::unknown;

TEST(Px4RateUnits, GyroFieldsAreRadiansPerSecond) {
  EXPECT_EQ(resotherm::workflow::px4_rate_unit("sensor_gyro", "z"), rad_per_s);
  EXPECT_EQ(resotherm::workflow::px4_rate_unit("sensor_combined", "gyro_rad[1]"), rad_per_s);
  EXPECT_EQ(resotherm::workflow::px4_rate_unit("sensor_gyro", "temperature"), unknown);
  EXPECT_EQ(resotherm::workflow::px4_rate_unit("resotherm_sim", "x"), unknown);
}

TEST(Px4RateUnits, AListIsRadiansPerSecondWhenEveryColumnIs) {
  EXPECT_EQ(resotherm::workflow::px4_rate_unit_of("sensor_gyro:1", "x,y,z", "--rate-col"), rad_per_s);
  EXPECT_EQ(resotherm::workflow::px4_rate_unit_of("sensor_gyro", "x,temperature", "--rate-col"), unknown);
  EXPECT_EQ(resotherm::workflow::px4_rate_unit_of("sensor_gyro:", "x", "--rate-col"), unknown);  // no topic spec
}

}  // namespace
