#pragma once
// Calibrate a chamber log (or a table of pre-averaged points) into a model:
// what `resotherm calibrate`, `demo` and `calibrate --report` run. The log
// is read first (calibration_log.hpp: a file, stdin, a ULog topic, arrays).
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "resotherm/calib/calibration.hpp"
#include "resotherm/calib/plateau_detection.hpp"
#include "resotherm/calib/series_calibration.hpp"
#include "resotherm/core/rate_unit.hpp"
#include "resotherm/model/gyro_model.hpp"
#include "resotherm/workflow/calibration_log.hpp"

namespace resotherm::workflow {

struct CalibrateArgs {
  std::string input;
  std::string delimiter;            // --delimiter: "" detected (sep= line, header), or , ; tab |
  std::string time_col = "time_s";
  std::string freq_col = "freq_hz";
  std::string rate_col = "rate_dph";
  std::string temp_col = "chamber_temp_c";
  int bias_order = 0;               // 0: chosen from the data; 1..7: forced
  bool points = false;              // the input is a table of pre-averaged points
  calib::PlateauOptions plateau{};
  std::string unit_id;              // recorded in the model's provenance
  // The model's terms beyond the paper. rate_col may list several axes, comma-separated;
  // freq_col then one per axis or one shared.
  std::string method = "auto";      // auto | plateaus | ramp
  std::string sensor_col;           // non-empty: the bias against this temperature column (kind sensor)
  bool no_reference = false;        // kind none: the bias against f − f_ref, no temperature column
  std::string ref_rate_col;         // rate-table reference rate: a scale factor is fitted
  std::string time_unit = "s", freq_unit = "Hz", temp_unit = "C";
  core::RateUnit rate_unit = core::RateUnit::unknown;  // of the rate column(s); unknown: from the column name
  bool strict = false;              // warnings (drift above the noise) become errors
  calib::SeriesOptions series{};    // the whole-log calibration's options (method/kind/order set from the above)
};

struct CalibrateRun {
  CalibrateArgs args;
  CalibrationSource source;          // the log, as the summary and the provenance name it
  bool points_table = false;         // read as pre-averaged points (no plateau detection)
  std::size_t rows = 0;              // data rows read
  calib::PlateauDetection plateaus;  // time-series mode only
  std::vector<calib::CalibrationPoint> points;
  calib::Calibration calibration;
  model::GyroModel model;            // what MODEL.json holds
  // Whole-log calibration (ramp, sensor, no reference, scale factor, axes):
  // one per rate column; empty when the plateau/points path ran.
  std::vector<calib::AxisCalibration> axes;
  std::vector<std::string> warnings;
  std::vector<std::string> notes;  // what reading changed (rows dropped for a repeated time)
  // Rows the robust rule flagged before the plateau detection (plateau path;
  // the whole-log path keeps its counts per axis).
  calib::OutlierCounts outliers;
  // Bias stability (GJB 2426A) of the log's rate (the first axis) after the
  // model's own compensation, the model's rate unit, at tau_s (10 s,
  // docs/cli-contract.md); NAN for a points table or a log too short for two windows.
  double stability_after = NAN;
  double stability_tau_s = NAN;
  bool series() const noexcept { return !axes.empty(); }
};

// The run half: detects plateaus, fits, builds the model, from a log read
// by calibration_log.hpp with the same `args`. Throws io::DataError for bad
// data (naming the log's source), RequestError for options it cannot meet.
CalibrateRun calibrate_log(CalibrationLog log, const CalibrateArgs& args);

// Both halves: read_calibration_log(args) (a CSV file or stdin), then calibrate_log.
CalibrateRun run_calibration(const CalibrateArgs& args);

// "°/h" for rate_dph and the like; empty when the name says nothing.
std::string rate_unit_from_column(const std::string& column);

// --rate-unit's text as the unit, any spelling core/rate_unit.hpp knows
// (empty: unknown, the unit then from the column name); RequestError for
// other text.
core::RateUnit rate_unit_option(std::string_view text);

}  // namespace resotherm::workflow
