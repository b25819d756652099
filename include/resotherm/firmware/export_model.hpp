#pragma once
// What `resotherm export` turns into firmware: one axis of the compensation
// of the model (seed paper eq. (17) generalised), as a plain struct so that
// this module does not depend on the JSON layer:
//   x      = (f − f0)/k (kind frequency, °C) | T_sensor (kind sensor, °C)
//            | f − freq_ref_hz (kind none, Hz)
//   q(x)   = Σ cᵢ·xⁱ                              (rate unit)
//   SF(x)  = 1 + 1e-6·Σ sᵢ·xⁱ                     (absent ⇒ 1)
//   out    = (rate − q(x) − d·r) / SF(x)          (r = dx/dt in x-unit/min)
// r is the causal estimator (core/temperature_rate.hpp): on the first sample xf = x, r = 0;
// then alpha = dt/(tau + dt), xf += alpha·(x − xf), r = 60·(x − xf)/tau.
#include <optional>
#include <string>
#include <vector>

#include "resotherm/model/rate_unit_label.hpp"
#include "resotherm/core/thermometer.hpp"
#include "resotherm/error.hpp"

namespace resotherm::firmware {

// A model the exporter cannot represent (bad data: the message says why, and
// workflow adds which model file). A bad option is a RequestError.
struct ExportError : DataError {
  using DataError::DataError;
};

using core::ThermometerKind;

// The dT/dt term: d·r with r in x-unit per minute.
struct RateTerm {
  double coefficient = 0.0;   // d, rate unit per (x-unit/min)
  double filter_tau_s = 0.0;  // tau of the estimator's EMA, s (> 0)
};

struct ExportModel {
  ThermometerKind kind = ThermometerKind::frequency;
  double k_hz_per_c = 0.0;   // kind frequency: slope, Hz/°C (non-zero, may be negative)
  double f0_hz = 0.0;        // kind frequency: frequency at 0 °C, Hz
  double freq_ref_hz = 0.0;  // kind none: x = f − freq_ref_hz
  std::vector<double> bias_coefficients;  // cᵢ, ascending powers of x, rate unit per x-unitⁱ
  std::optional<RateTerm> rate_term;
  std::vector<double> scale_factor_ppm;   // sᵢ, ppm per x-unitⁱ; empty ⇒ SF ≡ 1
  // Calibrated range of the runtime input: f in Hz (kinds frequency, none)
  // or T_sensor in °C (kind sensor).
  double range_min = 0.0;
  double range_max = 0.0;
  model::RateUnitLabel rate_unit{core::RateUnit::deg_per_h, {}};
  std::string frequency_unit = "Hz";
  std::string temperature_unit = "°C";
  std::vector<std::string> provenance;  // free text lines for the generated comments
};

// Throws ExportError naming the first problem (k = 0, empty range, tau <= 0,
// non-finite numbers).
void validate(const ExportModel& model);

}  // namespace resotherm::firmware
