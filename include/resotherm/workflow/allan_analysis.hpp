#pragma once
// The Allan analysis of a rate record in one call, what `resotherm adev`
// runs: the deviations (NIST SP 1065), the noise type, edf and confidence
// interval per τ, and the IEEE Std 952 noise parameters; as JSON and as text.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "resotherm/analysis/confidence.hpp"
#include "resotherm/analysis/deviation.hpp"
#include "resotherm/analysis/noise_identification.hpp"
#include "resotherm/analysis/noise_parameters.hpp"
#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/tau_grid.hpp"
#include "resotherm/workflow/rate_record.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {

struct AdevUncertainty {
  std::vector<analysis::NoiseEstimate> noise;       // α per τ
  analysis::ConfidenceCurve ci;                      // edf, ci_low, ci_high per τ
  std::optional<analysis::NoiseParameters> params;  // Allan statistics with ≥ 3 τ only
};

// Noise identification needs the (summed) rate samples, the rest the curve.
std::vector<analysis::NoiseEstimate> identify_adev_noise(const analysis::CentredPhase& phase, analysis::Statistic stat,
                                                         std::span<const std::size_t> m);
// gapped: the record has missing samples (gradev): no edf, NaN intervals
// (Greenhall & Riley's edf is that of a gap-free record).
AdevUncertainty adev_uncertainty(std::vector<analysis::NoiseEstimate> noise, const analysis::DeviationResult& r,
                                 std::size_t n_samples, double confidence, bool gapped = false);

// The noise-parameter lines under the table. unit: the rate's unit (°/h
// adds °/h-based units).
std::string noise_parameter_text(const AdevUncertainty& u, const model::RateUnitLabel& unit);

// What the column holds: the rate (fractional frequency y, °/h, …) or its
// integral, the angle (phase x: integrated gyro output, delta-angle sums).
// An angle column of N + 1 points is the rate record y_i = (x_{i+1} − x_i)/τ0
// of N samples; mtie and tierms use the angles as they are.
enum class InputKind { rate, angle };
const char* name(InputKind k) noexcept;

struct AllanRequest {
  RateSource source;
  InputKind kind = InputKind::rate;
  std::string taus = "octave";  // analysis::parse_tau_spec's grammar
  analysis::Statistic stat = analysis::Statistic::oadev;
  double confidence = analysis::stable32_confidence;  // of the χ² interval, in (0, 1)
  // Set source.skip_missing for --missing skip: empty/NaN cells and gaps of
  // whole steps in the time column are missing samples. Only gradev takes
  // a record that has any; the other statistics refuse it (DataError).
};

// What a gapped record (source.skip_missing, missing samples found) gets:
// gradev over the terms whose samples are present (rate input: all 2m
// samples of the term; angle input: its three angle points), n_terms those
// terms; α from the longest stretch without a missing sample (its rows in
// AllanAnalysis::gaps); no edf or interval (NaN).
struct GapSummary {
  std::size_t missing = 0;         // samples (rate) or angle points (angle) missing
  std::size_t missing_cells = 0;   // of which empty or NaN cells
  std::size_t filled_samples = 0;  // of which filled in for gaps of the time column
  std::size_t first_line = 0;      // file line of the first
  std::size_t stretch_begin = 0, stretch_end = 0;  // the longest present stretch [begin, end), in samples
  // Angle input without two consecutive rates present (every third angle
  // missing): α from the angles every `stretch_stride` points, the longest
  // run of them present (begin, end: its first and one past its last angle).
  std::size_t stretch_stride = 1;
};

struct AllanTimings {  // wall seconds
  double read_s = 0, compute_s = 0, centre_s = 0, deviation_s = 0, noise_s = 0, intervals_s = 0;
};

struct AllanAnalysis {
  AllanRequest request;
  RateRecord record;          // without its samples
  std::size_t n_samples = 0;
  double mean = 0.0;          // of the rate, its unit
  std::string rate_unit;      // record.unit as printed: angle input the column's unit + "/s"; rate input the column's
  std::string phase_unit;     // of tdev, mtie, tierms: the column's (angle) or rate unit·s
  analysis::DeviationResult deviation;
  AdevUncertainty uncertainty;
  AllanTimings timings;
  GapSummary gaps;  // all zero for a record without missing samples
  std::vector<analysis::RoundedTau> rounded_taus;  // listed τ off the sample grid, and what they became
};

// The record read by read_rate_input (a CSV file or a ULog topic). Throws
// RequestError for a bad τ list or confidence, io::DataError for bad data.
AllanAnalysis analyse_allan(const AllanRequest& request);
// The same on a record already read (read_rate_input, rate_records; its
// samples consumed): the run half of analyse_allan (request.source names
// where the record came from in messages; it is not read).
AllanAnalysis analyse_allan(const AllanRequest& request, RateRecord record);
// What analyse_allan does once the record is read, on a.record as given
// (a.request set; a.record's samples in y, NaN where missing, with
// missing_cells, filled_samples and first_missing_line, its names, unit
// and τ0; require_varying passed): the Python package's way in, so its
// numbers are the command's. A gapped record is gradev only (see
// GapSummary). Fills everything else; a.record.y is consumed.
void analyse_record(AllanAnalysis& a, const analysis::TauSpec& spec);

// The JSON document (keys tau_s, deviation, adev, m, n_terms, alpha, edf,
// ci_low, ci_high, noise_parameters, ...), newline-terminated.
std::string allan_json(const AllanAnalysis& a);
// The readable table and the noise parameters, with the notes.
std::string allan_text(const AllanAnalysis& a);
// What the user should know of how the request was read (a listed τ off
// the sample grid and what it became), a sentence each.
std::vector<std::string> allan_notes(const AllanAnalysis& a);
// "read 0.012 s, compute 0.034 s (wall; centring ...)", one line.
std::string allan_timings_text(const AllanTimings& t);
// The analysis of each of several columns of one file, read once (one
// column: analyse_allan). Throws as analyse_allan.
std::vector<AllanAnalysis> analyse_allan_columns(const AllanRequest& request, const std::vector<std::string>& columns);
// What `resotherm adev` prints (request.source.column a list a,b,c split
// as a CSV header is: several columns give a JSON array of the one-column
// documents, or the tables one after another): the JSON or the table for stdout, and the
// lines for stderr, in order: a note that hdev is the non-overlapping
// Hadamard deviation (the overlapping one is ohdev), the
// timings if asked, and with JSON the notes (the table has them in it).
struct AllanOutput {
  std::string out;
  std::vector<std::string> messages;
};
AllanOutput allan_output(const AllanRequest& request, bool json, bool timings);
// "overlapping Allan deviation" and the like.
const char* long_name(analysis::Statistic s);

}  // namespace resotherm::workflow
