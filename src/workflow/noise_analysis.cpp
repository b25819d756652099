#include "resotherm/workflow/noise_analysis.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/analysis/confidence.hpp"
#include "resotherm/core/rate_unit.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/json_text.hpp"
#include "resotherm/report/figures.hpp"
#include "resotherm/workflow/rate_input.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {
namespace {

using analysis::NoiseTerm;
constexpr double deg_per_rad = 180.0 / std::numbers::pi;
constexpr std::size_t few_points = 3;       // a term read from fewer τ points gets a warning
constexpr double min_disagreement = 0.02;  // fit vs slope line: relative difference worth a warning


const analysis::ParameterReading& line_reading(const analysis::NoiseParameters& p, NoiseTerm t) {
  switch (t) {
    case NoiseTerm::quantization: return p.quantization_u_s;
    case NoiseTerm::angle_random_walk: return p.angle_random_walk_u_rts;
    case NoiseTerm::bias_instability: return p.bias_instability_u;
    case NoiseTerm::rate_random_walk: return p.rate_random_walk_u_per_rts;
    case NoiseTerm::rate_ramp: return p.rate_ramp_u_per_s;
  }
  return p.quantization_u_s;
}

const char* long_term_name(NoiseTerm t) {
  switch (t) {
    case NoiseTerm::quantization: return "quantisation";
    case NoiseTerm::angle_random_walk: return "angle random walk";
    case NoiseTerm::bias_instability: return "bias instability";
    case NoiseTerm::rate_random_walk: return "rate random walk";
    case NoiseTerm::rate_ramp: return "rate ramp";
  }
  return "";
}

// Up to 4 distinct values and the smallest step between them.
void count_levels(NoiseAxis& axis, const std::vector<double>& y) {
  std::vector<double> levels;
  for (double v : y) {
    if (std::find(levels.begin(), levels.end(), v) != levels.end()) continue;
    levels.push_back(v);
    if (levels.size() > 3) break;
  }
  axis.distinct_values = levels.size();
  std::sort(levels.begin(), levels.end());
  axis.level_step = 0;
  for (std::size_t i = 1; i < levels.size(); ++i) {
    const double d = levels[i] - levels[i - 1];
    if (axis.level_step == 0 || d < axis.level_step) axis.level_step = d;
  }
}

// The slope-line readings beside the fit, with an interval each: the χ²
// interval (at the fit's confidence) of the region's point with the most
// edf, applied to the reading (a line through correlated neighbours is
// no better known than its best point).
void compare_slope_lines(NoiseAxis& axis, double confidence) {
  if (!axis.slope_line || !axis.fit) return;
  const analysis::NoiseModelFit& fit = *axis.fit;
  for (NoiseTerm t : analysis::noise_terms) {
    const analysis::ParameterReading& r = line_reading(*axis.slope_line, t);
    if (!r.found) continue;
    double best_edf = 0;
    for (std::size_t i = 0; i < fit.tau_s.size(); ++i)
      if (fit.tau_s[i] >= r.tau_min_s * (1 - 1e-9) && fit.tau_s[i] <= r.tau_max_s * (1 + 1e-9))
        best_edf = std::max(best_edf, fit.edf[i]);
    SlopeLineComparison c{t, r.line_value, r.line_value, r.line_value};
    if (best_edf > 0) {
      const auto ci = analysis::chi2_interval(1.0, best_edf, confidence);
      c.line_low = r.line_value * ci.low;
      c.line_high = r.line_value * ci.high;
    }
    axis.slope_lines.push_back(c);
  }
}

void add_warnings(NoiseAxis& axis) {
  const analysis::NoiseModelFit& fit = *axis.fit;
  const double record_s = static_cast<double>(axis.n_samples) * axis.tau0_s;
  for (NoiseTerm t : analysis::noise_terms) {
    const auto& f = fit[t];
    if (f.fitted && f.points > 0 && f.points < few_points) {
      std::string w = fmt::format("{} ({}) rests on {} tau point{} ({:.3g}..{:.3g} s), fewer than {}", symbol(t),
                                  long_term_name(t), f.points, f.points == 1 ? "" : "s", f.tau_min_s, f.tau_max_s,
                                  few_points);
      if (t == NoiseTerm::rate_random_walk)
        w += fmt::format(": a record of at least {:.3g} s (this one: {:.3g} s) would give it {}", 
                         analysis::record_needed_for_rate_random_walk_s(fit, f.value), record_s, few_points);
      axis.warnings.push_back(w);
    }
  }
  // Rate random walk not seen: say how long a record would show it.
  const auto& k = fit[NoiseTerm::rate_random_walk];
  if (!axis.shows(NoiseTerm::rate_random_walk)) {
    // The largest K the curve allows: the whole variance at the longest τ.
    const double tau_last = fit.tau_s.back();
    const double sigma_last = fit.measured_deviation.back();
    const double k_bound = k.fitted ? std::max(k.high, std::sqrt(3 * sigma_last * sigma_last / tau_last))
                                    : std::sqrt(3 * sigma_last * sigma_last / tau_last);
    // (A K at the bound would show in `needed`; it did not show in this
    // record, so the record it needs is longer than both.)
    const double needed = analysis::record_needed_for_rate_random_walk_s(fit, k_bound);
    axis.warnings.push_back(fmt::format(
        "K (rate random walk) does not show: the curve ends at tau = {:.3g} s (record {:.3g} s) with no +1/2 slope; "
        "K is below about {:.3g} {}, and a rate random walk that small shows only in a record longer than {:.3g} s",
        tau_last, record_s, k_bound, column_unit(axis, NoiseTerm::rate_random_walk), std::max(needed, record_s)));
  }
  if (!axis.shows(NoiseTerm::angle_random_walk))
    axis.warnings.push_back(fmt::format(
        "N (angle random walk) does not show: no -1/2 slope from tau = {:.3g} s on (another term holds the short "
        "tau; a faster sample rate or a longer record may show it)",
        fit.tau_s.front()));
  // Fit against slope line, beyond both intervals.
  for (const SlopeLineComparison& c : axis.slope_lines) {
    const auto& f = fit[c.term];
    if (!f.fitted) {
      axis.warnings.push_back(fmt::format("{}: the slope line reads {:.4g} {} but the fit leaves the term out (the "
                                          "other terms explain that part of the curve)",
                                          symbol(c.term), c.line_value, column_unit(axis, c.term)));
      continue;
    }
    // Beyond both intervals and by more than min_disagreement: a smaller
    // difference, however significant, changes no filter's tuning.
    if ((c.line_high < f.low || c.line_low > f.high) && std::abs(c.line_value / f.value - 1) > min_disagreement)
      axis.warnings.push_back(fmt::format(
          "{}: the fit {:.4g} [{:.4g}, {:.4g}] and the slope line {:.4g} [{:.4g}, {:.4g}] {} disagree beyond their "
          "intervals ({:+.1f} %){}",
          symbol(c.term), f.value, f.low, f.high, c.line_value, c.line_low, c.line_high, column_unit(axis, c.term),
          100 * (c.line_value / f.value - 1),
          c.term == NoiseTerm::bias_instability
              ? ": the slope line's B is the curve's minimum/0.664, raised by the N and K terms beside the floor"
              : ": the terms next to it bend the curve where the slope line reads it"));
  }
  const auto& n = fit[NoiseTerm::angle_random_walk];
  if (n.fitted && std::isfinite(axis.psd_density) && std::abs(axis.psd_density / n.value - 1) > 0.1)
    axis.warnings.push_back(fmt::format(
        "the spectrum's white level over {:.3g}..{:.3g} Hz, {:.4g} {}, differs from the fit's N by {:+.0f} %: the "
        "noise floor is not flat there (a low-pass filter in the sensor, coloured noise), and a filter's N depends "
        "on the band it sees",
        axis.psd_lo_hz, axis.psd_hi_hz, axis.psd_density, column_unit(axis, NoiseTerm::angle_random_walk),
        100 * (axis.psd_density / n.value - 1)));
  if (fit.dof > 0 && fit.chi2 / static_cast<double>(fit.dof) > 4)
    axis.warnings.push_back(fmt::format(
        "the model fits the curve poorly (chi2 {:.3g} for {} degrees of freedom): the record holds noise the five "
        "IEEE 952 terms do not describe (a temperature drift, a periodic term, a Gauss-Markov bump); the intervals "
        "are then too narrow",
        fit.chi2, fit.dof));
}

}  // namespace

const char* name(AxisKind k) noexcept {
  switch (k) {
    case AxisKind::noise: return "noise";
    case AxisKind::constant: return "constant";
    case AxisKind::quantization_only: return "quantization_only";
  }
  return "";
}

bool NoiseAxis::shows(NoiseTerm t) const { return fit && (*fit)[t].fitted && (*fit)[t].points > 0; }

double si_factor(const NoiseAxis& axis) { return axis.rad_s_per_unit; }

double customary_factor(const NoiseAxis& axis, NoiseTerm t) {
  const double dph = axis.rad_s_per_unit * deg_per_rad * 3600;  // one unit in °/h
  return dph * analysis::deg_per_hour_factor(t);
}

const char* si_unit(NoiseTerm t) {
  switch (t) {
    case NoiseTerm::quantization: return "rad";
    case NoiseTerm::angle_random_walk: return "rad/s/sqrt(Hz)";
    case NoiseTerm::bias_instability: return "rad/s";
    case NoiseTerm::rate_random_walk: return "rad/s^2/sqrt(Hz)";
    case NoiseTerm::rate_ramp: return "rad/s^2";
  }
  return "";
}

const char* customary_unit(NoiseTerm t) { return analysis::deg_per_hour_ascii_unit(t); }

namespace {

// The axis's unit as printed (its suffix or description), `unknown` when
// nothing is known of it.
std::string unit_or(const NoiseAxis& axis, const char* unknown) {
  return axis.unit == model::RateUnitLabel{} ? unknown : model::suffix(axis.unit);
}

}  // namespace

std::string column_unit(const NoiseAxis& axis, NoiseTerm t) {
  const std::string u = unit_or(axis, "unit");
  switch (t) {
    case NoiseTerm::quantization: return u + "*s";
    case NoiseTerm::angle_random_walk: return u + "*sqrt(s)";
    case NoiseTerm::bias_instability: return u;
    case NoiseTerm::rate_random_walk: return u + "/sqrt(s)";
    case NoiseTerm::rate_ramp: return u + "/s";
  }
  return u;
}

void check_noise_axis(NoiseAxis& axis, double confidence) {
  axis.slope_lines.clear();
  axis.warnings.clear();
  if (!axis.fit) return;
  compare_slope_lines(axis, confidence);
  add_warnings(axis);
}

NoiseAxis analyse_noise_axis(RateRecord record, double confidence) {
  NoiseAxis axis;
  axis.column = record.column;
  axis.unit = record.unit;
  axis.rad_s_per_unit = core::conversion_factor(record.unit.unit, core::RateUnit::rad_per_s);
  axis.n_samples = record.y.size();
  axis.tau0_s = record.tau0_s;
  axis.tau0_source = record.tau0_source;
  if (axis.n_samples < 12)
    throw io::DataError(fmt::format("{}: column '{}': {} samples: the noise fit needs at least 12 (three octave "
                                    "tau points up to a quarter of the record)",
                                    io::shown_path(record.path), record.column, axis.n_samples));
  count_levels(axis, record.y);
  if (axis.distinct_values == 1) {
    axis.kind = AxisKind::constant;
    axis.constant_value = record.y.front();
    return axis;
  }
  {
    analysis::WelchOptions w;
    w.segment = 16;
    while (2 * w.segment <= std::min<std::size_t>(4096, axis.n_samples / 8)) w.segment *= 2;
    const double rate_hz = 1 / record.tau0_s;
    axis.psd = analysis::welch_psd(record.y, rate_hz, w);
    axis.psd_lo_hz = rate_hz / 40;
    axis.psd_hi_hz = rate_hz / 4;
    axis.psd_density = analysis::white_density(axis.psd, axis.psd_lo_hz, axis.psd_hi_hz);
  }
  axis.curve = analysis::deviation(analysis::Statistic::oadev, record.y, record.tau0_s);
  record.y = {};
  // A τ whose σ is 0 (a readout that repeats a level for whole blocks) has
  // nothing to fit: left out.
  analysis::DeviationResult curve;
  curve.statistic = axis.curve.statistic;
  curve.tau0_s = axis.curve.tau0_s;
  for (std::size_t i = 0; i < axis.curve.tau_s.size(); ++i) {
    if (!(axis.curve.deviation[i] > 0)) continue;
    curve.m.push_back(axis.curve.m[i]);
    curve.tau_s.push_back(axis.curve.tau_s[i]);
    curve.deviation.push_back(axis.curve.deviation[i]);
    curve.n_terms.push_back(axis.curve.n_terms[i]);
  }
  if (curve.tau_s.size() < 3)
    throw io::DataError(fmt::format("{}: column '{}': {} tau points with a non-zero deviation: the noise fit needs "
                                    "at least 3 (a record of at least 12 samples that varies)",
                                    io::shown_path(record.path), record.column, curve.tau_s.size()));
  axis.minimum = analysis::curve_minimum(curve);
  analysis::NoiseModelFitOptions options;
  options.confidence = confidence;
  axis.fit = analysis::fit_noise_model(curve, axis.n_samples, options);
  axis.slope_line = analysis::read_noise_parameters(curve);
  bool only_q = true;
  for (NoiseTerm t : analysis::noise_terms)
    if (t != NoiseTerm::quantization && (*axis.fit)[t].fitted) only_q = false;
  if (axis.distinct_values <= 3 || only_q) axis.kind = AxisKind::quantization_only;
  check_noise_axis(axis, confidence);
  return axis;
}

namespace {

void check_request(const NoiseRequest& request) {
  if (request.columns.empty()) throw RequestError("give the gyro columns: --col a,b,c");
  if (!(request.confidence > 0 && request.confidence < 1)) throw RequestError("the confidence must be in (0, 1)");
}

}  // namespace

NoiseAnalysis analyse_noise(const NoiseRequest& request) {
  check_request(request);
  return analyse_noise(request, read_rate_input(request.source, request.columns));  // a CSV file or a ULog topic
}

NoiseAnalysis analyse_noise(const NoiseRequest& request, std::vector<RateRecord> records) {
  check_request(request);
  if (records.size() != request.columns.size()) throw RequestError("one record per column is needed");
  NoiseAnalysis a;
  a.request = request;
  a.input = records.empty() ? request.source.input : records.front().path;
  for (RateRecord& r : records) a.axes.push_back(analyse_noise_axis(std::move(r), request.confidence));
  return a;
}

namespace {

std::string interval_text(double v, double lo, double hi) { return fmt::format("{:.4g} [{:.4g}, {:.4g}]", v, lo, hi); }

}  // namespace

std::string noise_text(const NoiseAnalysis& a) {
  std::string out;
  for (const NoiseAxis& axis : a.axes) {
    out += fmt::format("column '{}' ({}) of {}: {} samples, tau0 = {:.6g} s (from {}), record {:.6g} s\n", axis.column,
                       unit_or(axis, "unit unknown"), io::shown_path(a.input),
                       axis.n_samples, axis.tau0_s, axis.tau0_source,
                       static_cast<double>(axis.n_samples) * axis.tau0_s);
    if (axis.kind == AxisKind::constant) {
      out += fmt::format("  constant: every sample is {}: no noise to measure (a stuck or saturated axis?)\n\n",
                         axis.constant_value);
      continue;
    }
    if (axis.kind == AxisKind::quantization_only)
      out += fmt::format("  quantisation only: {} the readout's resolution is all the curve shows (its noise is "
                         "below one step{}); the figures below are the quantiser's, not the sensor's\n",
                         axis.distinct_values <= 3 ? fmt::format("the samples take {} values;", axis.distinct_values)
                                                   : std::string("only the quantisation term fits;"),
                         axis.level_step > 0 ? fmt::format(", {:.4g} {}", axis.level_step, model::suffix(axis.unit))
                                             : "");
    const analysis::NoiseModelFit& fit = *axis.fit;
    out += fmt::format("  model fit to the whole overlapping Allan variance curve ({} tau, chi2 {:.3g} for {} dof); "
                       "{:g} % intervals\n",
                       fit.tau_s.size(), fit.chi2, fit.dof, 100 * fit.confidence);
    for (NoiseTerm t : analysis::noise_terms) {
      const auto& f = fit[t];
      out += fmt::format("  {} {:<18}", symbol(t), name(t));
      if (!f.fitted) {
        out += " not in the fit\n";
        continue;
      }
      out += fmt::format(" {} {}", interval_text(f.value, f.low, f.high), column_unit(axis, t));
      const double si = si_factor(axis);
      if (si > 0) {
        out += fmt::format(" = {} {}", interval_text(f.value * si, f.low * si, f.high * si), si_unit(t));
        const double c = customary_factor(axis, t);
        out += fmt::format(" = {:.4g} {}", f.value * c, customary_unit(t));
      }
      out += f.points > 0 ? fmt::format("   (tau {:.3g}..{:.3g} s, {} points)", f.tau_min_s, f.tau_max_s, f.points)
                          : std::string("   (holds no tau: below the other terms everywhere)");
      for (const SlopeLineComparison& c : axis.slope_lines)
        if (c.term == t) out += fmt::format("; slope line {:.4g}", c.line_value);
      out += "\n";
    }
    const double si = si_factor(axis);
    out += fmt::format("  sigma_min {:.4g} {} at tau_min {:.4g} s{} (B read as sigma_min/0.664 = {:.4g} {})\n",
                       axis.minimum.sigma, unit_or(axis, "unit"), axis.minimum.tau_s,
                       si > 0 ? fmt::format(" = {:.4g} rad/s = {:.4g} deg/h", axis.minimum.sigma * si,
                                            axis.minimum.sigma * customary_factor(axis, NoiseTerm::bias_instability))
                              : "",
                       axis.minimum.sigma / 0.664, unit_or(axis, "unit"));
    out += fmt::format("  PSD (Welch, Hann, {} segments of {} samples, {:.4g} Hz bins): white level sqrt(S/2) over "
                       "{:.3g}..{:.3g} Hz = {:.4g} {}{}\n",
                       axis.psd.segments, axis.psd.segment, axis.psd.resolution_hz, axis.psd_lo_hz, axis.psd_hi_hz,
                       axis.psd_density, column_unit(axis, NoiseTerm::angle_random_walk),
                       si > 0 ? fmt::format(" = {:.4g} rad/s/sqrt(Hz)", axis.psd_density * si) : "");
    for (const std::string& w : axis.warnings) out += "  warning: " + w + "\n";
    out += "\n";
  }
  return out;
}

std::string noise_json(const NoiseAnalysis& a) {
  nlohmann::json doc;
  doc["input"] = a.input;
  doc["confidence"] = a.request.confidence;
  doc["method"] =
      "noise model 3Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2 (IEEE Std 952-1997 Annex C) "
      "fitted to the octave overlapping Allan variance by generalised least squares with non-negative terms and the "
      "estimates' covariance under the fitted model (AVLR, Jurado, Kabban and Raquet, NAVIGATION 2019); slope-line "
      "readings as IEEE Std 952 Annex C";
  nlohmann::json axes = nlohmann::json::array();
  for (const NoiseAxis& axis : a.axes) {
    nlohmann::json j;
    j["column"] = axis.column;
    j["unit"] = model::suffix(axis.unit);
    j["n_samples"] = axis.n_samples;
    j["tau0_s"] = axis.tau0_s;
    j["tau0_from"] = axis.tau0_source;
    j["kind"] = name(axis.kind);
    if (axis.kind == AxisKind::constant) {
      j["constant_value"] = axis.constant_value;
      axes.push_back(j);
      continue;
    }
    j["distinct_values"] = axis.distinct_values;  // (counted up to 4)
    const analysis::NoiseModelFit& fit = *axis.fit;
    j["tau_s"] = fit.tau_s;
    j["deviation"] = fit.measured_deviation;
    j["model_deviation"] = fit.model_deviation;
    j["edf"] = fit.edf;
    j["chi2"] = fit.chi2;
    j["dof"] = fit.dof;
    j["sigma_min"] = axis.minimum.sigma;
    j["tau_min_s"] = axis.minimum.tau_s;
    if (si_factor(axis) > 0) j["sigma_min_rad_s"] = axis.minimum.sigma * si_factor(axis);
    nlohmann::json terms;
    for (NoiseTerm t : analysis::noise_terms) {
      const auto& f = fit[t];
      nlohmann::json e;
      e["symbol"] = symbol(t);
      e["fitted"] = f.fitted;
      e["shows"] = axis.shows(t);
      if (f.fitted) {
        e["value"] = f.value;
        e["low"] = f.low;
        e["high"] = f.high;
        e["unit"] = column_unit(axis, t);
        e["points"] = f.points;
        if (f.points > 0) {
          e["tau_min_s"] = f.tau_min_s;
          e["tau_max_s"] = f.tau_max_s;
        }
        const double si = si_factor(axis);
        if (si > 0) {
          e["si"] = {{"value", f.value * si}, {"low", f.low * si}, {"high", f.high * si}, {"unit", si_unit(t)}};
          const double c = customary_factor(axis, t);
          e["customary"] = {{"value", f.value * c}, {"low", f.low * c}, {"high", f.high * c}, {"unit", customary_unit(t)}};
        }
      }
      for (const SlopeLineComparison& c : axis.slope_lines)
        if (c.term == t) e["slope_line"] = {{"value", c.line_value}, {"low", c.line_low}, {"high", c.line_high}};
      terms[std::string(name(t))] = e;
    }
    j["terms"] = terms;
    j["psd"] = {{"method", "Welch, Hann window, half overlap, one-sided"},
                {"segment", axis.psd.segment},
                {"segments", axis.psd.segments},
                {"frequency_hz", axis.psd.frequency_hz},
                {"psd", axis.psd.psd},
                {"unit", unit_or(axis, "unit") + "^2/Hz"},
                {"white_density", axis.psd_density},
                {"white_band_hz", {axis.psd_lo_hz, axis.psd_hi_hz}}};
    j["warnings"] = axis.warnings;
    axes.push_back(j);
  }
  doc["axes"] = axes;
  return io::json_text(doc) + "\n";
}

namespace {

// gnuplot's enhanced text reads _ as a subscript: gx_dps keeps its underscore as \_.
std::string enhanced_label(const std::string& column) {
  std::string out;
  for (char ch : column) out += ch == '_' ? std::string("\\_") : std::string(1, ch);
  return out;
}

}  // namespace

report::Figure noise_figure(const NoiseAnalysis& a) {
  const auto label = enhanced_label;
  report::DeviationFigureInput in;
  in.statistic = "overlapping Allan deviation and the fitted noise model";
  for (const NoiseAxis& axis : a.axes) {
    if (axis.kind == AxisKind::constant || !axis.fit) continue;
    if (in.curves.empty()) in.rate_unit = unit_or(axis, "column unit");
    const analysis::NoiseModelFit& fit = *axis.fit;
    report::DeviationCurve c;
    c.label = label(axis.column);
    c.tau_s = fit.tau_s;
    c.deviation = fit.measured_deviation;
    for (std::size_t i = 0; i < fit.tau_s.size(); ++i) {
      const auto ci = analysis::chi2_interval(fit.measured_deviation[i], fit.edf[i], analysis::stable32_confidence);
      c.lower.push_back(ci.low);
      c.upper.push_back(ci.high);
    }
    in.curves.push_back(c);
    // The model on 8 points an octave between the curve's ends.
    std::array<double, analysis::noise_term_count> coef{};
    for (std::size_t k = 0; k < coef.size(); ++k) coef[k] = fit.terms[k].coefficient;
    report::SlopeLine model;
    model.label = label(axis.column) + " model";
    for (double tau = fit.tau_s.front(); tau <= fit.tau_s.back() * (1 + 1e-9); tau *= std::pow(2.0, 0.125)) {
      model.tau_s.push_back(tau);
      model.deviation.push_back(std::sqrt(analysis::model_allan_variance(coef, tau)));
    }
    in.slopes.push_back(model);
  }
  if (in.curves.empty())
    throw io::DataError(
        fmt::format("{}: every axis is constant: no curve to draw", io::shown_path(a.input)));
  report::Figure fig = report::deviation_figure(in);
  fig.caption = "Overlapping Allan deviation of each axis with its 68 % confidence band, and the noise model fitted "
                "to it (dashed; IEEE Std 952 Annex C terms, generalised least squares).";
  return fig;
}

report::Figure noise_psd_figure(const NoiseAnalysis& a) {
  report::SpectrumFigureInput in;
  for (const NoiseAxis& axis : a.axes) {
    if (axis.kind == AxisKind::constant || axis.psd.psd.empty()) continue;
    if (in.curves.empty()) in.rate_unit = unit_or(axis, "column unit");
    report::SpectrumCurve c;
    c.label = enhanced_label(axis.column);
    c.frequency_hz = axis.psd.frequency_hz;
    c.psd = axis.psd.psd;
    // The Allan fit's N, which the filter files take; the spectrum's own level where N was not fitted.
    const bool fitted = axis.fit && (*axis.fit)[NoiseTerm::angle_random_walk].fitted;
    c.level = fitted ? (*axis.fit)[NoiseTerm::angle_random_walk].value : axis.psd_density;
    const std::string unit = axis.unit == model::RateUnitLabel{} ? "" : " " + model::suffix(axis.unit) + "/√Hz";
    c.level_label = c.label + " N = " + fmt::format("{:.4g}", c.level) + unit +
                    (fitted ? " (Allan fit)" : " (spectrum's white level)");
    in.curves.push_back(std::move(c));
  }
  if (in.curves.empty())
    throw io::DataError(
        fmt::format("{}: every axis is constant: no spectrum to draw", io::shown_path(a.input)));
  report::Figure fig = report::spectrum_figure(in);
  fig.caption = "Noise density √(S/2) of each axis from its Welch spectrum S (Hann window, half overlap), and the "
                "white-noise density N of the Allan fit (dashed) where white rate noise sits.";
  return fig;
}

}  // namespace resotherm::workflow
