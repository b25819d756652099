#pragma once
// Calibration of a whole log for the model's terms (docs/ramp_calibration.md):
// ramps as well as plateaus, the thermometer from a lagged ramp, a
// temperature-rate term, a sensor or no temperature reference, a scale
// factor from rate-table segments, the coefficient covariance and a
// prediction band. One axis per call; calibrate_axes loops over several.
//
// Method.
//  1. Thermometer variable x (core::ThermometerKind):
//     frequency: T̂ = (f − f0)/k with (k, f0) from plateau means (method
//       plateaus) or from fit_thermal_lag over the whole log (ramp);
//     sensor: x = the temperature column; none: x = f − f_ref, f_ref the
//       centre of the log's frequency range (no k or f0 claimed).
//  2. Method: plateaus when detect_plateaus finds ≥ min_plateaus_for_auto
//     settled plateaus at distinct temperatures (unsettled holds, the plateau path's
//     fallback, do not count: their k is off by the lag) (kind frequency with a chamber
//     column only), else ramp. Plateaus: calibrate() on the plateau
//     means, unchanged. Ramp: the binned fit below.
//  3. Binned fit (the PX4 resampleWithDeltaX lesson: slow stretches must not
//     dominate). x is cut into `bins` equal intervals over its range; each
//     bin is split into cells by the direction of the temperature change
//     (heating r > r_thr, cooling r < −r_thr, steady) and, with a rate table,
//     by the table rate Ω; a cell is the mean of x, r, Ω and the output over
//     its samples, and every cell with ≥ min_cell_s of data counts once. The
//     regressors, r from the causal estimator of core (the same code runtime
//     runs), skip the first 3 τ of the log (its start-up transient):
//       y = Σ cᵢ·xⁱ + d·r + Ω + 1e-6·Ω·Σ sⱼ·xʲ
//     (the output of eq. (17) generalised: out = SF(x)·Ω + q(x) + d·r).
//     Ordinary least squares on the cells in centred, scaled x by pivoted QR
//     (Eigen), coefficients and their covariance mapped to plain powers.
//  4. The order: nested F-tests as fit::select_polynomial_order (lowest
//     order no higher one beats at p < alpha); the rate term: its F-test at
//     the chosen order, kept when p < alpha (then the order is re-chosen
//     with it). A forced order needs order + 2 distinct bins.
//  5. Never a silent degenerate model: fewer than min_distinct_temperatures
//     effective distinct temperatures (the perplexity exp(H) of the time
//     spent per bin: uniform coverage of 40 bins gives 40, two holds give
//     about 2) is an error; residual drift of the cells far above their
//     noise (rms of residual / standard error > drift_ratio) is a warning,
//     an error when strict.
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "resotherm/calib/calibration.hpp"
#include "resotherm/calib/outlier_rejection.hpp"
#include "resotherm/calib/plateau_detection.hpp"
#include "resotherm/calib/thermal_lag_fit.hpp"
#include "resotherm/core/compensator.hpp"

namespace resotherm::calib {

enum class Method { automatic, plateaus, ramp };
enum class TermChoice { automatic, off, on };

// One axis's log as plain columns of equal length (empty: not in the log).
struct SeriesInput {
  std::span<const double> time_s;          // strictly increasing, required
  std::span<const double> chamber_temp_c;  // reference; kind frequency needs it
  std::span<const double> sensor_temp_c;   // kind sensor
  std::span<const double> freq_hz;         // kinds frequency and none
  std::span<const double> rate;            // gyro output, its unit
  std::span<const double> ref_rate;        // rate-table reference Ω, the rate's unit (scale factor)
};

struct SeriesOptions {
  Method method = Method::automatic;
  core::ThermometerKind thermometer = core::ThermometerKind::frequency;
  int bias_order = 0;                               // 0: chosen; N ≥ 1 forced
  fit::OrderSelectionOptions order_selection{};     // min 1, max 4, alpha 0.01
  TermChoice rate_term = TermChoice::automatic;
  double filter_tau_s = 0.0;                        // τ of the causal rate estimator, s; 0: chosen (CV)
  std::vector<double> tau_grid_s{5, 10, 20, 40, 80, 120, 240, 480, 960, 1920};  // τ tried when chosen
  int scale_factor_order = 0;                       // with ref_rate: s0..s_order (ppm/°Cʲ); 0: chosen 1..4
  int max_scale_factor_order = 4;
  std::size_t cv_folds = 8;                         // contiguous time blocks of the blocked cross-validation
  double cv_window_s = 10.0;                        // the held-out residual is scored on means over this, s
  double cv_tolerance = 0.01;                       // a simpler structure within this fraction of the best CV wins
  OutlierOptions outliers{};                        // the robust rule on rate, frequency and temperatures
  std::size_t bins = 40;
  double min_cell_s = 30.0;                         // a cell with less data is left out, s
  double direction_threshold = 0.05;                // |r| below this × the 95th percentile of |r|: steady
  double min_distinct_temperatures = 5.0;           // effective distinct temperatures (perplexity)
  double drift_ratio = 10.0;                        // warning (strict: error) above this
  bool strict = false;
  std::size_t min_plateaus_for_auto = 3;
  double table_settle_s = 2.0;                      // samples this soon after Ω changes are left out, s
  PlateauOptions plateau{};
  CalibrationOptions plateau_calibration{};         // method plateaus
  ThermalLagOptions lag{};
  std::size_t band_points = 21;                     // prediction band grid over the range
};

enum class SeriesStatus { ok, bad_input, too_few_temperatures, thermometer_failed, bias_failed, drift, too_many_outliers };

// One structure the cross-validation scored: bias order, scale-factor order
// (−1: none), the rate term's τ (0: no rate term) and the rms of the held-out
// residual means (cv_window_s), rate unit; NaN when it could not be fitted.
struct StructureScore {
  int order = 0, sf_order = -1;
  double tau_s = 0, cv_rms = NAN;
};

// One cell of the binned fit.
struct BinCell {
  double x = 0, rate = 0, temp_rate = 0, ref_rate = 0;  // means
  double duration_s = 0;
  std::size_t samples = 0, bin = 0;
  int direction = 0;          // +1 heating, −1 cooling, 0 steady
  double residual = 0;        // output − model
  double std_error = 0;       // of the cell's mean output, from the noise estimate
};

struct DirectionResiduals {
  std::size_t cells = 0;
  double mean = 0, sd = 0, max_abs = 0;  // of the cell residuals, rate unit
};

struct BandPoint {
  double x = 0, q = 0, q_sigma = 0;      // q(x) and its 1σ from the coefficient covariance
  double sf_ppm = 0, sf_sigma_ppm = 0;   // SF(x) − 1 in ppm and its 1σ (scale factor only)
};

struct AxisCalibration {
  SeriesStatus status = SeriesStatus::ok;
  std::string message;                  // why, when status != ok
  std::vector<std::string> warnings;
  Method method = Method::ramp;         // the one used
  std::string method_reason;            // why (auto)
  core::ThermometerKind kind = core::ThermometerKind::frequency;
  ThermometerFit thermometer;           // kind frequency
  double lag_tau1_s = 0, lag_tau2_s = 0;  // ramp thermometer only
  bool lag_parallel = false;            // T_res = w·L(τ1) + (1 − w)·L(τ2) instead of the cascade
  double lag_weight = NAN;              // w
  bool has_lag = false;
  double freq_ref_hz = 0;               // kind none
  BiasFit bias;                         // coefficients in plain powers of x
  std::vector<std::vector<double>> bias_covariance;  // of the coefficients (plain powers)
  bool rate_term = false;
  double rate_coefficient = 0, rate_std_error = 0;   // rate unit per (x-unit/min)
  double rate_p_value = 1.0;
  std::string rate_term_criterion;
  double filter_tau_s = 0;
  std::vector<double> scale_factor_ppm, scale_factor_std_error_ppm;  // empty without ref_rate
  double freq_min_hz = 0, freq_max_hz = 0, x_min = 0, x_max = 0;
  double temp_hat_min_c = 0, temp_hat_max_c = 0;
  double distinct_temperatures = 0;     // effective (perplexity of time per bin)
  double noise_sd = 0;                  // white noise per sample of the output (from differences)
  double drift = 0;                     // rms(cell residual / cell standard error)
  // Blocked cross-validation over time (cv_folds blocks, each predicted by a
  // fit to the others): the rms of the residual's cv_window_s means on the
  // held-out blocks (what an unseen run can expect) and the same figure of
  // the final fit on the log itself; every structure scored.
  double cv_residual = NAN, in_sample_residual = NAN;
  std::string selection;                // how the structure was chosen
  std::vector<StructureScore> structure_scores;
  OutlierCounts outliers;               // samples left out by the robust rule, per column
  DirectionResiduals heating, cooling, steady;
  std::vector<BinCell> cells;
  std::vector<BandPoint> band;
  PlateauDetection plateaus;            // when detection ran
  std::vector<CalibrationPoint> points; // method plateaus
  bool ok() const noexcept { return status == SeriesStatus::ok; }
};

AxisCalibration calibrate_series(const SeriesInput& input, const SeriesOptions& options = {});

// A table of pre-averaged points (one row per temperature, no time): kind
// frequency fits the thermometer and the bias as calibrate() does; kind
// sensor fits the bias against the points' temp_c (the sensor reading; freq
// unused). The order as options.bias_order or chosen by nested F-tests
// (fit::select_polynomial_order). A fit that leaves no residual degree of
// freedom (as many points as coefficients) has no standard errors and is
// refused (status bias_failed).
AxisCalibration calibrate_points(std::span<const CalibrationPoint> points, core::ThermometerKind kind,
                                 const SeriesOptions& options = {});

// Several axes, one call each (same options).
std::vector<AxisCalibration> calibrate_axes(std::span<const SeriesInput> axes, const SeriesOptions& options = {});

// The model the core compensator runs (capacity 8 coefficients).
core::CompensationModel<double> compensation_model(const AxisCalibration& calibration);

// The compensator over a whole log: out[i] = (S − q − d·r)/SF per sample,
// Δt from time_s. freq_hz or sensor_temp_c may be empty when the kind does
// not use it. Returns the number of samples out of range.
std::size_t compensate_series(const core::CompensationModel<double>& model, std::span<const double> time_s,
                              std::span<const double> freq_hz, std::span<const double> sensor_temp_c,
                              std::span<const double> rate, std::span<double> out,
                              core::OutOfRangePolicy policy = core::OutOfRangePolicy::extrapolate);

// The predicted 1σ of the removed bias q(x) at x, from the coefficient
// covariance (for compensate's optional per-sample column): √(vᵀ·C·v),
// v = (1, x, x², ...).
double bias_sigma(const AxisCalibration& calibration, double x) noexcept;

}  // namespace resotherm::calib
