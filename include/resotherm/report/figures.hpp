#pragma once
// The report's figures, one function per kind, from plain vectors
// (report/unit_report.hpp fills them from the model and the run's results). Each returns a Figure for render_figures(); it draws only
// the curves that have data, labels every axis with its unit and keys every
// figure that has more than one curve.
#include <cmath>
#include <string>
#include <vector>

#include "resotherm/report/decimation.hpp"
#include "resotherm/report/gnuplot_figure.hpp"

namespace resotherm::report {

// The canvas a figure is drawn for. The report draws every figure twice: at
// 800 px for wide windows and at 420 px with a larger font for narrow ones
// (a phone), so that its text is still ~10 CSS px when the page is 400 px
// wide (an 800 px figure shown 375 px wide has 5.6 px text).
struct FigureLayout {
  int width_px = 800;
  std::string font = "sans,12";   // svg terminal font ("" : the renderer's)
  int key_font_pt = 11;
  bool narrow() const noexcept { return width_px < 600; }
};
FigureLayout narrow_layout();   // 420 px, sans 13, keys 12

// Frequency against chamber temperature with the fitted line f = k·T + f0
// (seed paper eq. (13)) and its residuals.
struct ThermometerFigureInput {
  double k_hz_per_c = 0.0;
  double f0_hz = 0.0;
  std::vector<double> plateau_temp_c;   // soaked plateau means, °C (may be empty)
  std::vector<double> plateau_freq_hz;  // their mean frequencies, Hz
  std::vector<double> log_temp_c;       // the chamber log, thinned, °C (may be empty)
  std::vector<double> log_freq_hz;
  // Optional: what log_temp_c is when it is not the chamber reading itself,
  // e.g. the chamber temperature through the identified thermal lags (a ramp).
  std::string x_label;  // default "Chamber temperature T (°C)"
  std::string x_note;   // a sentence for the caption
};
Figure thermometer_figure(const ThermometerFigureInput& in, const FigureLayout& layout = {});

// Bias against T̂ = (f − f0)/k with the fitted polynomial q(T̂) (eq. (12)
// form, ascending plain powers), its residuals and the calibrated range.
struct BiasFigureInput {
  std::vector<double> coefficients;      // c0, c1, ... in the rate unit per °Cⁱ
  double range_min_c = 0.0;              // calibrated T̂ range, °C (min == max: none)
  double range_max_c = 0.0;
  std::vector<double> plateau_temp_c;    // T̂ of each plateau, °C
  std::vector<double> plateau_bias;      // mean rate of each plateau
  std::vector<double> log_temp_c;        // the chamber log, τ-averaged and thinned
  std::vector<double> log_bias;
  std::string rate_unit = "°/h";
  // Optional (empty or NaN: not drawn):
  std::string x_label;                   // default "T̂ = (f − f0)/k (°C)"; e.g. the sensor temperature
  std::vector<double> log_direction;     // per log point: > 0 heating, < 0 cooling, 0 soak (ramps)
  std::vector<std::vector<double>> covariance;  // of the coefficients: the prediction band of q
  double residual_sd = std::nan("");     // added to the band: a new point's 1σ scatter
  std::string caption_note;              // a sentence added to the caption
};
Figure bias_figure(const BiasFigureInput& in, const FigureLayout& layout = {});

// The run before and after compensation over time: raw samples as a
// min/max band, τ-averages as lines; temperature below.
struct NamedSeries {
  std::string label;
  Series series;
};
struct TimeSeriesFigureInput {
  Envelope raw;                 // rate before compensation, min/max per bucket
  Envelope compensated;         // after
  Series raw_averages;          // τ-averages before
  Series compensated_averages;  // after
  std::vector<NamedSeries> temperatures;  // °C, e.g. T̂ from the frequency, case sensor
  double tau_s = 10.0;
  std::string rate_unit = "°/h";
};
Figure time_series_figure(const TimeSeriesFigureInput& in, const FigureLayout& layout = {});

// Allan deviation curves on log-log axes, each with its confidence band, and
// the noise-parameter slopes drawn where they were read (IEEE Std 952 Annex C).
struct DeviationCurve {
  std::string label;
  std::vector<double> tau_s;
  std::vector<double> deviation;  // the rate unit
  std::vector<double> lower;      // confidence band (empty: none drawn)
  std::vector<double> upper;
};
struct SlopeLine {
  std::string label;              // e.g. "N: slope −1/2, read at τ = 1 s"
  std::vector<double> tau_s;      // the segment's ends
  std::vector<double> deviation;
  double mark_tau_s = 0.0;        // where the parameter was read (0: no mark)
  double mark_deviation = 0.0;
};
struct DeviationFigureInput {
  std::string statistic = "overlapping Allan deviation";
  std::vector<DeviationCurve> curves;
  std::vector<SlopeLine> slopes;
  std::string rate_unit = "°/h";
};
Figure deviation_figure(const DeviationFigureInput& in, const FigureLayout& layout = {});

// A noise spectrum on log-log axes: each curve's density √(S/2) from a
// one-sided PSD S (so that white rate noise of density N, the Allan
// deviation's N/√τ, sits at N: analysis/welch_psd.hpp), and each curve's
// white-noise level N as a horizontal dashed line (NaN or ≤ 0: none).
// Frequencies ≤ 0 are left out (a log axis).
struct SpectrumCurve {
  std::string label;
  std::vector<double> frequency_hz;
  std::vector<double> psd;          // one-sided, unit²/Hz
  double level = 0;                 // unit/√Hz
  std::string level_label;          // e.g. "gx N = 0.0021 dps/√Hz"
};
struct SpectrumFigureInput {
  std::vector<SpectrumCurve> curves;
  std::string rate_unit = "°/h";
};
Figure spectrum_figure(const SpectrumFigureInput& in, const FigureLayout& layout = {});

// The dynamic Allan deviation σ(τ, t) as a heat map (Stable32's DAVAR
// plot): window centre t across, τ up (octave steps, drawn on log10 τ so
// that each cell is one octave tall), log colour scale.
struct DynamicDeviationFigureInput {
  std::vector<double> t_centre_s;              // the windows' centres
  std::vector<double> tau_s;                   // octave spaced
  std::vector<std::vector<double>> deviation;  // [window][τ]
  std::string statistic = "overlapping Allan deviation";
  std::string rate_unit = "°/h";
};
Figure dynamic_deviation_figure(const DynamicDeviationFigureInput& in, const FigureLayout& layout = {});

// Compensations side by side (sensorless, case sensor, ideal from truth):
// τ-averages over time, and each one's difference from the reference.
struct ComparisonFigureInput {
  std::vector<NamedSeries> curves;   // τ-averages of each compensated rate
  int reference = -1;                // index of the ideal curve, −1: none
  double tau_s = 10.0;
  std::string rate_unit = "°/h";
};
Figure comparison_figure(const ComparisonFigureInput& in, const FigureLayout& layout = {});

// The scale factor against temperature: SF(x) − 1 in ppm over the
// calibrated range (SF = 1 + 1e-6·Σ sᵢ·xⁱ), with a 1σ band from the
// coefficients' standard errors taken as independent (the model keeps no
// covariance for them, so the band is indicative).
struct ScaleFactorFigureInput {
  std::vector<double> coefficients_ppm;
  std::vector<double> std_errors_ppm;  // may be empty: no band
  double range_min = 0.0, range_max = 0.0;
  std::string x_label = "T̂ = (f − f0)/k (°C)";
};
Figure scale_factor_figure(const ScaleFactorFigureInput& in, const FigureLayout& layout = {});

// The time axis a human reads: seconds, minutes or hours by span.
struct TimeAxis {
  double divisor = 1.0;   // seconds per displayed unit
  std::string unit = "s";
};
TimeAxis choose_time_axis(double span_s);

}  // namespace resotherm::report
