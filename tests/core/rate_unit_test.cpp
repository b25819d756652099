// core::RateUnit: one table of the rate units, their suffixes and sizes.
#include "resotherm/core/rate_unit.hpp"

#include <gtest/gtest.h>

namespace {

using namespace resotherm::core;

TEST(RateUnit, ReadsTheUnitOffAColumnName) {
  EXPECT_EQ(rate_unit_of_column("rate_dph"), RateUnit::deg_per_h);
  EXPECT_EQ(rate_unit_of_column("gyro_x_dps"), RateUnit::deg_per_s);
  EXPECT_EQ(rate_unit_of_column("z_mdps"), RateUnit::mdeg_per_s);
  EXPECT_EQ(rate_unit_of_column("omega_radps"), RateUnit::rad_per_s);
  EXPECT_EQ(rate_unit_of_column("omega_rad_s"), RateUnit::rad_per_s);
  EXPECT_EQ(rate_unit_of_column("rate_comp"), RateUnit::unknown);
  EXPECT_EQ(rate_unit_of_column("dph"), RateUnit::unknown);  // a suffix needs its '_'
  static_assert(rate_unit_from_name("dph") == RateUnit::deg_per_h);
}

TEST(RateUnit, ReadsTheSuffixesRealLoggersWrite) {
  EXPECT_EQ(rate_unit_of_column("gx_rads"), RateUnit::rad_per_s);
  EXPECT_EQ(rate_unit_of_column("gyro_x_radps"), RateUnit::rad_per_s);
  EXPECT_EQ(rate_unit_of_column("gz_dps"), RateUnit::deg_per_s);
  EXPECT_EQ(rate_unit_of_column("gz_degps"), RateUnit::deg_per_s);
  EXPECT_EQ(rate_unit_of_column("omega_deg_s"), RateUnit::deg_per_s);
  EXPECT_EQ(rate_unit_of_column("bias_dph"), RateUnit::deg_per_h);
  EXPECT_EQ(rate_unit_of_column("bias_deg_h"), RateUnit::deg_per_h);
  EXPECT_EQ(rate_unit_of_column("gy_mdps"), RateUnit::mdeg_per_s);
  // A time or temperature column is no rate, and a typeset unit is no suffix.
  EXPECT_EQ(rate_unit_of_column("time_s"), RateUnit::unknown);
  EXPECT_EQ(rate_unit_of_column("temp_c"), RateUnit::unknown);
  EXPECT_EQ(rate_unit_of_column("gx_rad/s"), RateUnit::unknown);
  EXPECT_EQ(rate_unit_of_column("_dps"), RateUnit::unknown);
}

TEST(RateUnit, ReadsTheUnitAsAnOptionSpellsIt) {
  EXPECT_EQ(rate_unit_from_name("rad/s"), RateUnit::rad_per_s);
  EXPECT_EQ(rate_unit_from_name("deg/s"), RateUnit::deg_per_s);
  EXPECT_EQ(rate_unit_from_name("deg/h"), RateUnit::deg_per_h);
  EXPECT_EQ(rate_unit_from_name("°/s"), RateUnit::deg_per_s);
  EXPECT_EQ(rate_unit_from_name("°/h"), RateUnit::deg_per_h);
  EXPECT_EQ(rate_unit_from_name("mdeg/s"), RateUnit::mdeg_per_s);
  EXPECT_EQ(rate_unit_from_name("rads"), RateUnit::rad_per_s);
  EXPECT_EQ(rate_unit_from_name("Deg/s"), RateUnit::unknown);  // spelled exactly
  EXPECT_EQ(rate_unit_from_name(""), RateUnit::unknown);
  // Every spelling names a unit of the table, and each symbol reads back as its unit.
  for (const auto& s : rate_unit_spellings) EXPECT_NE(info(s.unit), nullptr) << s.name;
  for (const auto& u : rate_units) EXPECT_EQ(rate_unit_from_name(u.symbol), u.unit) << u.symbol;
}

TEST(RateUnit, ConvertsByTheDefinitionsOfTheUnits) {
  // 1 °/s = 3600 °/h = 1000 m°/s = π/180 rad/s.
  EXPECT_DOUBLE_EQ(conversion_factor(RateUnit::deg_per_s, RateUnit::deg_per_h), 3600.0);
  EXPECT_DOUBLE_EQ(conversion_factor(RateUnit::deg_per_s, RateUnit::mdeg_per_s), 1000.0);
  EXPECT_DOUBLE_EQ(conversion_factor(RateUnit::deg_per_s, RateUnit::rad_per_s), 0.017453292519943295);
  EXPECT_DOUBLE_EQ(conversion_factor(RateUnit::rad_per_s, RateUnit::deg_per_h), 206264.80624709636);
  EXPECT_EQ(conversion_factor(RateUnit::unknown, RateUnit::deg_per_h), 0.0);
  EXPECT_EQ(symbol(RateUnit::deg_per_h), "°/h");
  EXPECT_EQ(suffix(RateUnit::rad_per_s), "radps");
  EXPECT_EQ(symbol(RateUnit::unknown), "");
}

}  // namespace
