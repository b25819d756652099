// workflow::implausible_figure: a figure that is not finite, or beyond
// max_ratio of the log's own rate scale, is named; NaN (unknown) passes.
#include "resotherm/workflow/figure_check.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace resotherm::workflow {
namespace {

CalibrateRun plateau_run(double stability) {
  CalibrateRun run;
  run.model.units.rate = {resotherm::core::RateUnit::deg_per_h, {}};
  run.model.axes.emplace_back();
  run.points = {{-10, 3836.9, 1813.7, 0}, {50, 3840.1, -1200.0, 0}};
  run.stability_after = stability;
  return run;
}

TEST(FigureCheck, TheRateScaleIsTheLargestMeanRate) {
  EXPECT_DOUBLE_EQ(rate_scale(plateau_run(1.0)), 1813.7);
  EXPECT_DOUBLE_EQ(rate_scale(CalibrateRun{}), 0.0);
}

TEST(FigureCheck, SoundAndUnknownFiguresPass) {
  EXPECT_EQ(implausible_figure(plateau_run(0.99)), "");
  EXPECT_EQ(implausible_figure(plateau_run(NAN)), "");       // a log too short for two windows
  EXPECT_EQ(implausible_figure(plateau_run(1.8137e9)), "");  // at the bound, 1e6 × 1813.7
}

TEST(FigureCheck, AbsurdOrInfiniteFiguresAreNamed) {
  const std::string why = implausible_figure(plateau_run(1.35229e159));
  EXPECT_EQ(why, "bias stability after compensation of 1.35229e+159 °/h is beyond 1e+06x the log's rate scale "
                 "(1813.7 °/h): computed through a glitch");
  EXPECT_EQ(implausible_figure(plateau_run(1.9e9)).rfind("bias stability after compensation of 1.9e+09", 0), 0u);
  EXPECT_EQ(implausible_figure(plateau_run(HUGE_VAL)), "bias stability after compensation is not finite (inf)");
  // A residual is checked too, and a tighter ratio is the caller's.
  CalibrateRun r = plateau_run(0.99);
  r.model.axis().bias.residual_sd = 50.0;
  EXPECT_EQ(implausible_figure(r), "");
  EXPECT_NE(implausible_figure(r, 0.01).find("bias residual sd of 50 °/h"), std::string::npos);
  // Without a rate scale (a log of zeros) only finiteness is checked.
  CalibrateRun zero;
  zero.model.axes.emplace_back();
  zero.stability_after = 1e200;
  EXPECT_EQ(implausible_figure(zero), "");
  zero.stability_after = -HUGE_VAL;
  EXPECT_NE(implausible_figure(zero).find("not finite"), std::string::npos);
}

}  // namespace
}  // namespace resotherm::workflow
