#pragma once
// The double-precision path of the exported C, operation for operation (it is
// the C++ twin the tests compare the compiled C with), and a long-double
// evaluation of the model used as the truth for the float path's error.
// Without scale factor and rate term the double path is core::Compensator's
// (include/resotherm/core/compensator.hpp): T̂ = (f − f0)/k, Horner in T̂ from
// 0, rate − q: `resotherm compensate` to the last bit.
#include <cstddef>

#include "resotherm/firmware/export_model.hpp"
#include "resotherm/firmware/float_reexpansion.hpp"

namespace resotherm::firmware {

// input: f in Hz (kinds frequency, none) or T_sensor in °C (kind sensor).
double thermometer_x_f64(const ExportModel& m, double input) noexcept;
double compensate_f64(const ExportModel& m, double input, double rate) noexcept;
bool in_range_f64(const ExportModel& m, double input) noexcept;

// The causal rate estimator as written there (state = filtered x).
struct DoubleRateState {
  double xf = 0.0;
  double alpha = 0.0;  // dt/(tau + dt)
  int started = 0;
};
void init_rate_state_f64(const ExportModel& m, DoubleRateState& s, double dt_s) noexcept;
double compensate_step_f64(const ExportModel& m, DoubleRateState& s, double input, double rate) noexcept;

// The stateless model (r = 0) in long double: the truth for error sweeps.
long double compensate_exact(const ExportModel& m, long double input, long double rate) noexcept;

struct FloatErrorReport {
  double max_abs_error = 0.0;  // rate unit
  double at_input = 0.0;       // input (Hz or °C) where it occurred
  std::size_t points = 0;
};

// Worst |compensate_f32 − exact| over `points` inputs evenly spaced over the
// calibrated range (end points included), at rate 0, the float input being
// the double input's offset rounded to float (what a caller computes). The
// result's own rounding, half an ulp of |rate − q|, is included at rate 0.
FloatErrorReport float_error_sweep(const ExportModel& m, const FloatProgram& p,
                                   std::size_t points = std::size_t{1} << 22);

}  // namespace resotherm::firmware
