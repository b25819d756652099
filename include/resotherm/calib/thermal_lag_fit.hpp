#pragma once
// The thermometer from a ramp: the resonator lags the chamber by
// two stages (chamber → case → resonator), so f against the chamber reading
// is a hysteresis loop and a straight line through it gives a wrong k. Fit
//   f(t) = k·T_res(t) + f0,  T_res = the chamber temperature through two
//   first-order lags τ1, τ2 in cascade (the two-pole thermal network),
// by variable projection: for each (τ1, τ2) the linear part (k, f0) is the
// closed-form least-squares line of f on T_res, so only the two time
// constants are searched: a log-spaced grid over τ1 ≤ τ2 (the cascade is
// commutative), then Nelder–Mead on (ln τ1, ln τ2) from the best grid point.
// T_res is advanced exactly for an input linear between samples (as the
// simulator's thermal network does), starting in equilibrium with the first
// chamber reading (a pre-soaked start; `skip_s` drops a start that is not).
// The log is averaged into blocks first (block_s, at most max_blocks), which
// leaves minute-scale lags intact and makes a 10⁷-row log cost milliseconds.
// A second family is searched the same way: parallel paths T_res = w·L(τ1)
// + (1 − w)·L(τ2), linear in (k·w, k·(1 − w), f0) for given τ; it contains
// the cascade (w = τ1/(τ1 − τ2)) and a transfer function with a zero, and is
// kept when its one extra coefficient passes an F-test at p < 1e-3 (a gyro
// of the independent test family: k −2.6 % with the cascade alone, 0.00 %).
// f0 is the frequency at 0 °C of the chamber when soaked (the paper's
// convention: a steady self-heating rise is in f0, as at a plateau).
#include <cmath>
#include <cstddef>
#include <span>
#include <string>

namespace resotherm::calib {

struct ThermalLagOptions {
  double tau_min_s = 10.0;      // smallest non-zero τ searched, s (τ = 0 is tried too)
  double tau_max_s = 4 * 3600.0;
  int grid_points = 28;         // log-spaced τ values in [tau_min, tau_max]
  int refine_iterations = 200;  // Nelder–Mead steps
  double block_s = 10.0;        // averaging block, s (widened to keep ≤ max_blocks)
  std::size_t max_blocks = 40000;
  double skip_s = 0.0;          // leading stretch left out of the fit (still run through the lags), s
};

struct ThermalLagFit {
  bool ok = false;
  std::string message;  // why not, when !ok
  double k_hz_per_c = 0.0, f0_hz = 0.0;
  double k_std_error = 0.0, f0_std_error = 0.0;  // conditional on the time constants
  double tau1_s = 0.0, tau2_s = 0.0;             // τ1 ≤ τ2
  // Parallel paths T_res = w·L(τ1) + (1 − w)·L(τ2) when they fit better than
  // the cascade beyond chance (F-test, p < 1e-3); w = path_weight.
  bool parallel = false;
  double path_weight = NAN;
  double k_var_over_s2 = 0.0;                    // var(k)/s² of the parallel fit
  double residual_sd_hz = 0.0, max_residual_hz = 0.0, r_squared = 0.0;
  double nonlinearity = 0.0;                     // max |residual| / frequency span
  double no_lag_residual_sd_hz = 0.0;            // the same line with τ1 = τ2 = 0, for comparison
  std::size_t blocks = 0;
  int evaluations = 0;
};

// Time strictly increasing; all spans the same length (≥ 3 rows).
ThermalLagFit fit_thermal_lag(std::span<const double> time_s, std::span<const double> chamber_temp_c,
                              std::span<const double> freq_hz, const ThermalLagOptions& options = {});

// The chamber temperature through the two lags at each time (the model's
// T_res), equilibrium start; τ = 0 passes its input through.
void two_pole_lag(std::span<const double> time_s, std::span<const double> input_c, double tau1_s, double tau2_s,
                  std::span<double> out_c);

}  // namespace resotherm::calib
