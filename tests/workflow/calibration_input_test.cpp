#include "resotherm/workflow/calibration_input.hpp"

#include <gtest/gtest.h>

#include "resotherm/workflow/request_error.hpp"
#include "support/cli.hpp"

namespace resotherm::workflow {
namespace {

// A ULog topic's defaults fill only the options the user did not set.
TEST(CalibrationInput, UlogDefaultsFillWhatWasNotGiven) {
  CalibrateArgs args;
  args.rate_col = "x,y,z";
  apply_ulog_defaults(args, "sensor_gyro:1", {});
  EXPECT_EQ(args.time_col, "timestamp");
  EXPECT_EQ(args.time_unit, "us");
  EXPECT_EQ(args.rate_unit, core::RateUnit::rad_per_s);

  CalibrateArgs set;
  set.rate_col = "x,y,z";
  set.time_col = "timestamp";
  set.time_unit = "s";
  set.rate_unit = core::RateUnit::deg_per_s;
  apply_ulog_defaults(set, "sensor_gyro", {.time_col = true, .time_unit = true, .rate_unit = true});
  EXPECT_EQ(set.time_unit, "s");
  EXPECT_EQ(set.rate_unit, core::RateUnit::deg_per_s);

  // Only --time-col given: the time unit is still µs; a field PX4 does not
  // name a rate (temperature) leaves the unit unknown.
  CalibrateArgs mixed;
  mixed.rate_col = "x,temperature";
  mixed.time_col = "t";
  apply_ulog_defaults(mixed, "sensor_gyro", {.time_col = true});
  EXPECT_EQ(mixed.time_col, "t");
  EXPECT_EQ(mixed.time_unit, "us");
  EXPECT_EQ(mixed.rate_unit, core::RateUnit::unknown);
}

TEST(CalibrationInput, ATopicWithACsvIsRefused) {
  const auto dir = test::scratch_dir();
  test::write_file(dir / "a.csv", "time_s,temp_c,freq_hz,rate_dph\n0,20,3838,1\n");
  CalibrateArgs args;
  args.input = (dir / "a.csv").string();
  EXPECT_THROW((void)read_calibration_input(args, "sensor_gyro", {}), RequestError);
  EXPECT_EQ(args.time_col, "time_s");  // no ULog default applied to a CSV
}

}  // namespace
}  // namespace resotherm::workflow
