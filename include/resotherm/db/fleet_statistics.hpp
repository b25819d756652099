#pragma once
// The lot's distributions and its out-of-family units: per
// quantity (k, f0, each bias coefficient, the residual SDs) the median, a
// robust spread and the extremes over the units whose latest calibration
// succeeded, and the units beyond a robust z threshold or outside limits.
//
// Robust spread: σ̂ = 1.4826·MAD, MAD = median |xᵢ − median| (consistent
// with σ for normal data); robust z = (x − median)/σ̂, which is Iglewicz &
// Hoaglin's (1993) modified z-score 0.6745·(x − median)/MAD. Their
// threshold 3.5 is the default.
#include <cmath>
#include <string>
#include <vector>

#include "resotherm/model/rate_unit_label.hpp"
#include "resotherm/db/calibration_record.hpp"
#include "resotherm/io/limits_file.hpp"
#include "resotherm/model/gyro_model.hpp"

namespace resotherm::db {

// What a unit's model gives for the statistics (axis 0).
struct UnitFigures {
  std::string unit_id;
  int version = 0;
  std::vector<std::pair<std::string, double>> values;  // quantity → value (NaN: unknown)
};

// k_hz_per_c, f0_hz, bias_c0 … bias_cN, thermometer_residual_sd_hz, bias_residual_sd.
UnitFigures unit_figures(const std::string& unit_id, int version, const model::GyroModel& model);
// "Hz/°C" for k_hz_per_c, the rate unit per °Cⁱ for bias_ci, ...
std::string quantity_unit(const std::string& quantity, const std::string& rate_unit);

struct Distribution {
  std::string quantity;
  std::string unit;
  std::size_t count = 0;
  double median = NAN;
  double robust_sd = NAN;  // 1.4826·MAD
  double min = NAN, max = NAN;
  std::string min_unit_id, max_unit_id;
  // Why no robust z was computed for this quantity ("" when it was, or when
  // no unit has a value): fewer than FleetOptions::min_units values, or
  // MAD = 0 (half the units or more share one value: z is infinite for
  // every other unit).
  std::string z_skipped;
};

// A range a quantity must stay in (a --limits file): NaN ends are open.
// A --limits file's entry (io/limits_file.hpp reads and validates the file).
using io::Limit;

struct Outlier {
  std::string unit_id;
  std::string quantity;
  double value = NAN;
  double robust_z = NAN;   // NaN when flagged by a limit only
  std::string reason;      // one line, e.g. "k_hz_per_c 0.0590 Hz/°C: robust z +6.8 (beyond ±3.5)"
};

struct FleetOptions {
  double z_threshold = 3.5;       // |robust z| beyond this is out of family
  std::size_t min_units = 5;      // fewer units with a quantity: no robust z for it
  std::vector<Limit> limits;
};

struct FleetStatistics {
  std::size_t units = 0;          // units in the database
  std::size_t calibrated = 0;     // latest calibration succeeded
  std::size_t failed = 0;
  model::RateUnitLabel rate_unit;  // the first readable model's
  std::vector<Distribution> quantities;
  std::vector<Outlier> outliers;  // sorted by unit id, one entry per (unit, quantity)
  std::vector<UnitFigures> figures;
  // Units whose stored model cannot be read ("U007 v3: message"): counted
  // as failed, the others' statistics computed without them.
  std::vector<std::string> unreadable;
  // Unit ids flagged at least once.
  std::vector<std::string> outlier_units() const;
};

// Over each unit's latest record (CalibrationStore::latest()).
FleetStatistics fleet_statistics(const std::vector<CalibrationRecord>& latest, const FleetOptions& options = {});

// The median of `values` (NaN for none); values are copied.
double median_of(std::vector<double> values);
// 1.4826·MAD of `values` (NaN for none).
double robust_sd_of(const std::vector<double>& values);

}  // namespace resotherm::db
