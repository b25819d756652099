#pragma once
// The options of a calibration, which calibrate and batch (every unit of a
// lot) share: columns, units, method, thermometer, plateau detection.
#include <CLI/CLI.hpp>

#include "resotherm/workflow/calibrate.hpp"

namespace resotherm::app {

void add_calibration_options(CLI::App& sub, workflow::CalibrateArgs& args);

}  // namespace resotherm::app
