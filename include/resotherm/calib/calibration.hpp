#pragma once
// The calibration pipeline: calibration points (plateau means, or a table of
// pre-averaged points) → thermometer → bias model → calibrated range.
//
// 1. Thermometer, seed paper eqs. (13)/(18): f = k·T + f0 fitted over the
//    points' (chamber temperature, frequency). Quality as engineers read it:
//    the largest |residual| in Hz, and the non-linearity = max |residual| /
//    full-scale frequency span (the paper's "linearity", eq. (18)).
// 2. Bias, eqs. (12)/(19), fitted against the temperature runtime computes,
//    T̂ = (f − f0)/k (eq. (16)), not against the chamber reading (docs/physics.md):
//    q(T̂) = Σ cᵢ·T̂ⁱ. Then q(T̂(f)) is exact in f even where f(T) is not
//    quite linear or the resonator lags the chamber sensor. The order is
//    chosen by fit::select_polynomial_order unless forced.
// 3. Calibrated frequency range: from the lowest to the highest point
//    frequency, each end widened by 3 SDs of that point's frequency scatter
//    (plateaus only; a table carries no scatter, so no widening): the
//    calibration run's own noisy samples at the extreme plateaus should not
//    count as out of range.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "resotherm/fit/least_squares.hpp"
#include "resotherm/calib/plateau_detection.hpp"
#include "resotherm/fit/order_selection.hpp"

namespace resotherm::calib {

struct CalibrationPoint {
  double temp_c = 0.0;       // reference (chamber) temperature, °C
  double freq_hz = 0.0;      // mean resonance frequency, Hz
  double rate = 0.0;         // mean gyro output at rest (the bias), rate unit
  double freq_sd_hz = 0.0;   // scatter of the frequency about its mean, Hz (0 if unknown)
};

struct CalibrationOptions {
  int bias_order = 0;  // 0: chosen from the data; N ≥ 1: forced
  fit::OrderSelectionOptions order_selection{};  // the search when bias_order == 0
  double range_widening_sd = 3.0;  // each end of the range widened by this many freq SDs
};

struct ThermometerFit {
  double k_hz_per_c = 0.0, f0_hz = 0.0;
  double k_std_error = 0.0, f0_std_error = 0.0;  // Hz/°C, Hz
  std::vector<double> residuals_hz;               // per point, f − (k·T + f0)
  double max_residual_hz = 0.0;                   // max |residual|
  double nonlinearity = 0.0;                      // max |residual| / (f_max − f_min)
  double residual_sd_hz = 0.0;
  double r_squared = 0.0;
};

struct BiasFit {
  int order = 0;
  bool forced = false;
  std::string criterion;                  // how the order was chosen
  std::vector<fit::OrderScore> scores;    // every order tried (empty if forced)
  std::vector<double> coefficients;       // ascending plain powers of T̂, rate unit
  std::vector<double> std_errors;
  std::vector<double> temp_hat_c;         // T̂ of each point, °C
  std::vector<double> residuals;          // rate − q(T̂), rate unit
  double max_residual = 0.0;
  double residual_sd = 0.0;
  double r_squared = 0.0;
};

enum class CalibrationStatus { ok, too_few_points, thermometer_failed, bias_failed };

struct Calibration {
  CalibrationStatus status = CalibrationStatus::ok;
  std::string message;  // why, when status != ok
  ThermometerFit thermometer;
  BiasFit bias;
  double freq_min_hz = 0.0, freq_max_hz = 0.0;        // calibrated range (widened)
  double temp_hat_min_c = 0.0, temp_hat_max_c = 0.0;  // the same range as T̂, °C
  bool ok() const noexcept { return status == CalibrationStatus::ok; }
};

// The used plateaus as calibration points (tail means, chamber temperature
// as the reference).
std::vector<CalibrationPoint> calibration_points(const PlateauDetection& plateaus);

// Needs points at 2 or more distinct temperatures; an order-N bias needs N + 1.
Calibration calibrate(std::span<const CalibrationPoint> points, const CalibrationOptions& options = {});

}  // namespace resotherm::calib
