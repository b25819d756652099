#pragma once
// The noise parameters of one or more gyro axes, what `resotherm noise`
// runs: per column the overlapping Allan deviation (octave τ), the noise
// model fitted to the whole curve with 95 % intervals
// (analysis/noise_model_fit.hpp), the curve's minimum, the IEEE Std 952
// slope-line readings beside the fit (analysis/noise_parameters.hpp), and
// the warnings a user needs before putting the figures in a filter.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "resotherm/analysis/deviation.hpp"
#include "resotherm/analysis/noise_model_fit.hpp"
#include "resotherm/analysis/noise_parameters.hpp"
#include "resotherm/analysis/welch_psd.hpp"
#include "resotherm/report/gnuplot_figure.hpp"
#include "resotherm/workflow/rate_record.hpp"

namespace resotherm::workflow {

struct NoiseRequest {
  RateSource source;                 // source.column unused: the columns are below
  std::vector<std::string> columns;  // one axis each
  double confidence = 0.95;          // of the parameters' intervals
};

// What an axis turned out to be: noise to fit, a constant (every sample
// equal), or a readout that only steps between a few levels (≤ 3 distinct
// values, or only the quantisation term fitted): its "noise" is the
// quantiser's, not the sensor's.
enum class AxisKind { noise, constant, quantization_only };
const char* name(AxisKind k) noexcept;

struct SlopeLineComparison {
  analysis::NoiseTerm term;
  double line_value = 0;          // slope-line reading, the column's unit
  double line_low = 0, line_high = 0;  // its interval from the χ² interval of its best point
};

struct NoiseAxis {
  std::string column;
  model::RateUnitLabel unit; // the record's
  double rad_s_per_unit = 0; // one unit in rad/s; 0 when the unit is unknown
  std::size_t n_samples = 0;
  double tau0_s = 0;
  std::string tau0_source;
  AxisKind kind = AxisKind::noise;
  double constant_value = 0;        // kind constant: the value
  std::size_t distinct_values = 0;  // counted up to 4
  double level_step = 0;            // quantization_only: the smallest step between levels
  analysis::DeviationResult curve;  // octave oadev
  std::optional<analysis::NoiseModelFit> fit;
  analysis::CurveMinimum minimum;
  std::optional<analysis::NoiseParameters> slope_line;
  std::vector<SlopeLineComparison> slope_lines;  // the terms the slope lines read
  // Welch PSD (segments of at most 4096 samples) and its white level
  // √(mean S/2) over [f_s/40, f_s/4]: N as a spectrum shows it.
  analysis::PowerSpectrum psd;
  double psd_density = 0;  // the column's unit·√s (= unit/√Hz); NaN without a bin
  double psd_lo_hz = 0, psd_hi_hz = 0;
  std::vector<std::string> warnings;             // one sentence each
  // A term shows when it is fitted and holds the support share at ≥ 1 τ.
  bool shows(analysis::NoiseTerm t) const;
};

struct NoiseAnalysis {
  NoiseRequest request;
  // What the records were read from, as the text and JSON name it: the
  // file, "log.ulg: topic sensor_gyro:1", or Python's argument.
  std::string input;
  std::vector<NoiseAxis> axes;
  double rate_hz() const { return axes.empty() ? 0.0 : 1.0 / axes.front().tau0_s; }
};

// Throws RequestError for bad usage (no column, a confidence outside (0, 1)),
// io::DataError for bad data (a record too short for three τ points).
NoiseAnalysis analyse_noise(const NoiseRequest& request);
// The same on records already read (read_rate_input, rate_records; one
// per request.columns, consumed): the run half of analyse_noise.
NoiseAnalysis analyse_noise(const NoiseRequest& request, std::vector<RateRecord> records);
// The analysis of records already read (the columns' samples in y; consumed).
NoiseAxis analyse_noise_axis(RateRecord record, double confidence);

// The slope-line comparisons and the warnings of an axis whose fit,
// slope_line, n_samples, tau0_s, unit and psd_density are set (what
// analyse_noise_axis does last).
void check_noise_axis(NoiseAxis& axis, double confidence);

// SI and customary factors: the parameter in the column's unit u (Q u·s,
// N u·√s, B u, K u/√s, R u/s) times si_factor is SI (rad, rad/s/√Hz, rad/s,
// rad/s²/√Hz, rad/s²) and times customary_factor the gyro units (°, °/√h,
// °/h, °/h/√h, °/h²); 0 when the unit is unknown.
double si_factor(const NoiseAxis& axis);
double customary_factor(const NoiseAxis& axis, analysis::NoiseTerm t);
const char* si_unit(analysis::NoiseTerm t);
const char* customary_unit(analysis::NoiseTerm t);
// "dps*sqrt(s)" and the like: the column's unit with the term's seconds.
std::string column_unit(const NoiseAxis& axis, analysis::NoiseTerm t);

// The readable table per axis, and the JSON document (newline-terminated).
std::string noise_text(const NoiseAnalysis& a);
std::string noise_json(const NoiseAnalysis& a);

// The figure: each axis's curve with its 68 % χ² band (Greenhall & Riley
// edf) and its fitted model over it (dashed), in the first axis's unit
// (report::deviation_figure; rendered as adev.svg). DataError if every
// axis is constant.
report::Figure noise_figure(const NoiseAnalysis& a);

// The spectrum figure: each axis's Welch density √(S/2) and its white-noise
// density N as a dashed level (the Allan fit's N, or the spectrum's white
// level where N was not fitted), in the first axis's unit
// (report::spectrum_figure; rendered as psd.svg). DataError if every axis
// is constant.
report::Figure noise_psd_figure(const NoiseAnalysis& a);

}  // namespace resotherm::workflow
