#pragma once
// What `resotherm calibrate` prints of a calibration: the readable summary
// and the warnings.
#include <string>
#include <vector>

#include "resotherm/workflow/calibrate.hpp"

namespace resotherm::workflow {

// The readable summary (plateaus, fits, residuals, range; units throughout).
std::string calibration_summary(const CalibrateRun& run);

// The warnings to show the user: the whole-log calibration's, or the plateau detection's.
std::vector<std::string> calibration_warnings(const CalibrateRun& run);

}  // namespace resotherm::workflow
