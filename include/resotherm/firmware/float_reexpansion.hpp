#pragma once
// The single-precision path of the exported C. A float frequency near 4 kHz
// has a step of 2.4e-4 Hz (4.5 mK at k = 0.054 Hz/°C, 0.15 °/h on the seed
// paper's gyro), so the float code never forms f or T̂: the caller passes
// u = f − f_ref (what a PLL delivers as an offset word) and the bias is a
// polynomial in u whose coefficients are the Taylor re-expansion of q(x(u)),
// x = x_ref + u·dx/du, computed on the host in long double and rounded to
// float once. Same for the scale factor. The functions below evaluate that
// program with the operations, in the order, of the generated C.
#include <cstddef>
#include <vector>

#include "resotherm/firmware/export_model.hpp"

namespace resotherm::firmware {

// Coefficients of p(x_ref + g·u) in ascending powers of u, from p's ascending
// coefficients c: aⱼ = gʲ·Σᵢ₌ⱼ cᵢ·C(i, j)·x_refⁱ⁻ʲ (repeated synthetic division).
std::vector<long double> reexpand(const std::vector<long double>& c, long double x_ref, long double g);

struct FloatProgram {
  ThermometerKind kind = ThermometerKind::frequency;
  // Reference of the float input: f_ref in Hz, the centre of the calibrated
  // range (kinds frequency, none; the caller subtracts it), or T_ref in °C,
  // the centre rounded to float (kind sensor; subtracted inside, in float).
  double input_ref = 0.0;
  long double x_ref = 0.0L;    // x at the reference input
  long double x_per_u = 1.0L;  // dx/du: 1/k (frequency), 1 (sensor, none)
  float in_min = 0.0f;         // in-range bounds of the float input
  float in_max = 0.0f;
  std::vector<float> bias;     // q as Σ aⱼ·uʲ, rate unit per u-unitʲ
  std::vector<float> scale;    // SF − 1 as Σ bⱼ·uʲ (1e-6·s re-expanded); empty ⇒ SF ≡ 1
  bool has_rate_term = false;
  float tau_s = 0.0f;          // estimator tau, s
  float rate_gain = 0.0f;      // d·60·(dx/du)/tau: the term is rate_gain·(u − u_filtered)
};

FloatProgram make_float_program(const ExportModel& model);

// NAME_compensate_f32 / NAME_compensate_sensor_f32: input is f − f_ref in Hz
// (kinds frequency, none) or T_sensor in °C (kind sensor). No dT/dt term.
float compensate_f32(const FloatProgram& p, float input, float rate) noexcept;
bool in_range_f32(const FloatProgram& p, float input) noexcept;

// The causal rate estimator in float, kept as the lag e = u − u_filtered
// (e ← (1 − alpha)·(e + Δu), the same recursion): its rounding is relative to
// the small lag, not to u, so a tiny alpha does not stall the filter.
struct FloatRateState {
  float u_prev = 0.0f;
  float lag = 0.0f;
  float beta = 0.0f;  // 1 − alpha = tau/(tau + dt)
  int started = 0;
};
void init_rate_state_f32(const FloatProgram& p, FloatRateState& s, float dt_s) noexcept;
float compensate_step_f32(const FloatProgram& p, FloatRateState& s, float input, float rate) noexcept;

}  // namespace resotherm::firmware
