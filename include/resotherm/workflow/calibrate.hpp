#pragma once
// Calibrate a chamber log (or a table of pre-averaged points) into a model:
// what `resotherm calibrate`, `demo` and `calibrate --report` run.
#include <string>
#include <vector>

#include "resotherm/calib/calibration.hpp"
#include "resotherm/calib/plateau_detection.hpp"
#include "resotherm/model/gyro_model.hpp"

namespace resotherm::workflow {

struct CalibrateArgs {
  std::string input;
  std::string time_col = "time_s";
  std::string freq_col = "freq_hz";
  std::string rate_col = "rate_dph";
  std::string temp_col = "chamber_temp_c";
  int bias_order = 0;               // 0: chosen from the data; 1..7: forced
  bool points = false;              // the input is a table of pre-averaged points
  calib::PlateauOptions plateau{};
  std::string unit_id;              // recorded in the model's provenance
};

struct CalibrateRun {
  CalibrateArgs args;
  bool points_table = false;         // read as pre-averaged points (no plateau detection)
  std::size_t rows = 0;              // data rows read
  calib::PlateauDetection plateaus;  // time-series mode only
  std::vector<calib::CalibrationPoint> points;
  calib::Calibration calibration;
  model::GyroModel model;            // what MODEL.json holds
};

// Reads, detects plateaus, fits. Throws io::DataError for bad data.
CalibrateRun run_calibration(const CalibrateArgs& args);

// The readable summary (plateaus, fits, residuals, range; units throughout).
std::string calibration_summary(const CalibrateRun& run);

// "°/h" for rate_dph and the like; empty when the name says nothing.
std::string rate_unit_from_column(const std::string& column);

}  // namespace resotherm::workflow
