#pragma once
// The calibrated model of a gyro as plain values: what MODEL.json holds
// (io::read_model/write_model are its serialisation, format version 2) and
// what the workflow, the report and the exporters read. One AxisModel per
// compensated rate column; for each, runtime compensation generalises seed
// paper eq. (17):
//
//   x     = T̂ = (f − f0)/k      thermometer kind frequency (eq. 16), °C
//         = T_sensor             kind sensor (a temperature column), °C
//         = f − freq_ref_hz      kind none (no reference: the bias against f), Hz
//   out   = (S − q(x) − d·ẋ) / SF(x),  q(x) = Σ cᵢ·xⁱ,  SF(x) = 1 + 1e-6·Σ sᵢ·xⁱ
//
// with ẋ in x-unit per minute from the causal estimator of
// core/temperature_rate.hpp (rate term d, optional) and SF ≡ 1 without a
// scale-factor model. Quality figures a file does not carry are NaN.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "resotherm/model/rate_unit_label.hpp"
#include "resotherm/core/thermometer.hpp"

namespace resotherm::model {

inline constexpr double not_given = NAN;

// The thermometer variable x (core/thermometer.hpp declares it).
using core::ThermometerKind;

struct ThermometerModel {
  ThermometerKind kind = ThermometerKind::frequency;
  double k_hz_per_c = 0.0;   // frequency kind: slope of f(T), Hz/°C (may be negative)
  double f0_hz = 0.0;        // frequency kind: f at 0 °C, Hz
  double freq_ref_hz = 0.0;  // kind none: the bias is a polynomial in f − freq_ref_hz
  // Fit quality (frequency kind, seed paper eq. (18)).
  double k_std_error_hz_per_c = not_given;
  double f0_std_error_hz = not_given;
  double max_residual_hz = not_given;
  double nonlinearity = not_given;  // max |residual| / (f_max − f_min) of the points
  double residual_sd_hz = not_given;
  double r_squared = not_given;
  std::vector<double> lag_time_constants_s;  // ramp calibrations: the identified thermal lag
};

struct OrderScore {
  int order = 0;
  double score = 0.0;        // the criterion's value (see BiasModel::order_criterion)
  double residual_sd = 0.0;  // rate unit
};

// The dT/dt term: d·ẋ is removed with ẋ in x-unit per minute.
struct RateTerm {
  double coefficient = 0.0;   // rate unit per (x-unit/min), e.g. °/h per °C/min
  double filter_tau_s = 0.0;  // time constant of the causal rate estimator, s
};

struct BiasModel {
  std::vector<double> coefficients;  // ascending plain powers of x, rate unit
  std::vector<double> std_errors;    // of the coefficients (empty if unknown)
  std::vector<std::vector<double>> covariance;  // of the coefficients (empty if unknown)
  int order = -1;                    // −1: not recorded (then coefficients.size() − 1)
  bool order_forced = false;
  std::string order_criterion;
  std::vector<OrderScore> order_scores;
  double max_residual = not_given;   // rate unit
  double residual_sd = not_given;
  double r_squared = not_given;
  std::optional<RateTerm> rate_term;
};

// SF(x) = 1 + 1e-6·Σ sᵢ·xⁱ: output = SF·Ω + q.
struct ScaleFactorModel {
  std::vector<double> coefficients_ppm;  // ppm/°Cⁱ (or ppm/Hzⁱ for kind none)
  std::vector<double> std_errors_ppm;
};

// Where the calibration holds. Outside it, compensation extrapolates (and
// counts). No recorded range: nothing counts as outside.
struct ModelRange {
  double freq_min_hz = -INFINITY, freq_max_hz = INFINITY;
  double temp_hat_min_c = not_given, temp_hat_max_c = not_given;  // the same range as T̂ or T_sensor, °C
  std::string widening;  // how the ends were set
  bool recorded() const noexcept { return std::isfinite(freq_min_hz) && std::isfinite(freq_max_hz); }
};

// A calibration point as fitted: a plateau's tail mean or a points-table row.
struct FittedPoint {
  double temp_c = 0.0;   // reference (chamber) temperature, °C
  double freq_hz = 0.0;
  double rate = 0.0;     // mean output at rest, rate unit
  double temp_hat_c = not_given;               // x of the bias fit
  double thermometer_residual_hz = not_given;  // f − (k·T + f0)
  double bias_residual = not_given;            // rate − q(x)
};

struct AxisModel {
  std::string name;        // the rate column this axis compensates
  std::string rate_col;
  std::string freq_col;    // frequency and none kinds
  std::string sensor_col;  // sensor kind
  ThermometerModel thermometer;
  BiasModel bias;
  std::optional<ScaleFactorModel> scale_factor;
  ModelRange range;
  std::vector<FittedPoint> points;
};

// A plateau found in a chamber log (calib::Plateau, as recorded).
struct PlateauRecord {
  bool used = false, settled = false;
  double hold_start_s = 0.0, hold_end_s = 0.0;
  double chamber_temp_c = 0.0, chamber_temp_sd_c = 0.0;
  double freq_hz = 0.0, freq_sd_hz = 0.0;
  double rate = 0.0, rate_sd = 0.0;
  std::size_t samples = 0;
  double tail_start_s = not_given, tail_end_s = not_given;  // used plateaus
  double temp_rate_c_per_min = not_given;
  std::string note;
};

struct PlateauSummary {
  double window_s = 0.0, max_chamber_rate_c_per_min = 0.0, max_temp_rate_c_per_min = 0.0;
  double min_settled_s = 0.0, tail_fraction = 0.0;  // the criterion
  double k_rough_hz_per_c = 0.0;
  std::string warning;
  std::vector<PlateauRecord> holds;
};

struct Units {
  std::string time = "s", frequency = "Hz", temperature = "°C";
  model::RateUnitLabel rate;  // the bias unit: °/h, °/s, rad/s, ... or a description when unknown
};

// Where the model came from.
struct Provenance {
  std::string unit_id;
  std::string date;               // ISO 8601, UTC
  std::string resotherm_version;
  std::string input;              // the chamber log
  std::string input_sha256;
  std::size_t rows = 0;           // data rows read
  std::string mode;               // "time series" or "points table"
  std::string made_by;            // e.g. "resotherm demo"
  // The sensor's device id where the log records one (a `device_id` column
  // constant over the log, as PX4's sensor_gyro has): PX4's TC_G{n}_ID.
  std::optional<std::int64_t> device_id;
  std::vector<std::pair<std::string, std::string>> columns;  // role → column name, as read
  std::vector<std::pair<std::string, std::string>> options;  // option → value, as given
};

struct GyroModel {
  std::vector<AxisModel> axes;  // at least one
  Units units;
  std::string method;           // "plateaus", "ramp", "points" (empty if unknown)
  Provenance provenance;
  std::optional<PlateauSummary> plateaus;

  const AxisModel& axis() const { return axes.at(0); }
  AxisModel& axis() { return axes.at(0); }
};

}  // namespace resotherm::model
