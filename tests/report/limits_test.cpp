// The verdict of a value against its bounds (io/limits_file.hpp reads the file).
#include "resotherm/report/limits.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace resotherm::report;
namespace io = resotherm::io;

TEST(Limits, TheVerdictIsPassFailOrNotMeasuredWithValueBoundsAndUnit) {
  const io::Limit both{"k_hz_per_c", 0.05, 0.06};
  const io::Limit max_only{"bias_stability_after", std::nullopt, 2.0};
  const io::Limit min_only{"stability_improvement", 10.0, std::nullopt};
  EXPECT_EQ(judge(both, 0.0536, "Hz/°C").status, Verdict::Status::pass);
  EXPECT_EQ(judge(both, 0.0536, "Hz/°C").line, "k_hz_per_c = 0.0536 Hz/°C, within 0.05 … 0.06 Hz/°C");
  EXPECT_EQ(judge(both, 0.07, "Hz/°C").status, Verdict::Status::fail);
  EXPECT_EQ(judge(max_only, 2.0, "°/h").status, Verdict::Status::pass);  // bounds are inclusive
  EXPECT_EQ(judge(max_only, 2.5, "°/h").line, "bias_stability_after = 2.5 °/h, not ≤ 2 °/h");
  EXPECT_EQ(judge(min_only, 9.9, "×").status, Verdict::Status::fail);
  EXPECT_EQ(judge(min_only, std::nullopt, "").status, Verdict::Status::not_measured);
  EXPECT_EQ(judge(min_only, std::nan(""), "").status, Verdict::Status::not_measured);
}
