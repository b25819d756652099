#pragma once
// Whether a calibration's figures (bias stability after compensation,
// residuals, cross-validated residual) are fit to store as a result: each
// finite (NaN stands for "unknown" and passes) and within max_ratio of the
// log's own rate scale (the largest |mean rate| of its points or cells, or
// its noise). A stability of 1e159 °/h from a log whose rate is 1800 °/h
// says the figure was computed through a glitch, not that the gyro drifts.
#include <string>

#include "resotherm/workflow/calibrate.hpp"

namespace resotherm::workflow {

// The log's rate scale in the model's rate unit; 0 when it has none.
double rate_scale(const CalibrateRun& run);

// Empty when every figure is sound, else one line naming the first that is
// not, its value, the unit and the bound.
std::string implausible_figure(const CalibrateRun& run, double max_ratio = 1e6);

}  // namespace resotherm::workflow
