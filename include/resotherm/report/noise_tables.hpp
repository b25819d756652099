#pragma once
// The unit report's stability and noise content, from analysis results:
// the Allan deviation curves with their χ² band and IEEE Std 952 reading,
// the slope lines drawn where each term was read (Annex C), the table of
// the slope-line parameters before and after compensation, the table of
// the noise model fitted to the whole curve (analysis/noise_model_fit.hpp),
// and the octave Allan deviation table.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "resotherm/analysis/confidence.hpp"
#include "resotherm/analysis/deviation.hpp"
#include "resotherm/analysis/noise_model_fit.hpp"
#include "resotherm/analysis/noise_parameters.hpp"
#include "resotherm/report/figures.hpp"
#include "resotherm/report/html_report.hpp"

namespace resotherm::report {

// One record's deviation curve, its confidence band (empty for a statistic
// without intervals) and, for oadev with three points σ > 0 at least, the
// IEEE 952 reading of its noise terms.
struct AllanCurve {
  analysis::DeviationResult dev;
  analysis::ConfidenceCurve ci;
  std::optional<analysis::NoiseParameters> noise;
};

// The curve as the deviation figure draws it (no band unless it has one per τ).
DeviationCurve deviation_curve(const std::string& label, const AllanCurve& a);

// The slope lines of Annex C over the τ range where each term showed, from
// its slope-line reading, and a mark where N (τ = 1 s) and K (τ = 3 s) are
// read when that τ is on the plot; labels start with `which`.
void add_slope_lines(DeviationFigureInput& fig, const AllanCurve& a, const std::string& which);

// One row of the slope-line table: the term, its reading before
// ("drift-dominated" where compensation removed the slope) and after.
struct NoiseRow {
  analysis::NoiseTerm term;
  std::string name, before, after, unit, tau_range;
};
// The terms read before or after, in Annex C order; in °, °/√h, ... when
// deg_per_hour (analysis::deg_per_hour_factor), else in the rate unit with seconds.
std::vector<NoiseRow> noise_rows(const AllanCurve& before, const AllanCurve& after, const std::string& unit,
                                 bool deg_per_hour);
Table noise_table(const std::vector<NoiseRow>& rows);

// The noise model fitted to the whole overlapping Allan variance of one record.
struct NoiseFitRecord {
  analysis::NoiseModelFit fit;
  analysis::CurveMinimum minimum;
  std::array<bool, analysis::noise_term_count> shows{};  // per analysis::noise_terms
};
struct NoiseFitInput {
  std::optional<NoiseFitRecord> before, after;  // nullopt: no fit (too short, constant)
  // Per term: the factor from the rate unit with seconds to `unit`.
  std::array<double, analysis::noise_term_count> factor{};
  std::array<std::string, analysis::noise_term_count> unit;
};
// Each term with its 95 % interval and the τ range that supports it; empty
// (no rows) when neither record holds a fit.
Table noise_fit_table(const NoiseFitInput& in, const std::string& rate_unit);

// The octave overlapping Allan deviation before and after, the after
// curve's 68.3 % interval and the terms per τ.
Table allan_table(const AllanCurve& before, const AllanCurve& after, const std::string& unit);

}  // namespace resotherm::report
