#include "resotherm/report/unit_report.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "resotherm/io/model_json.hpp"
#include "resotherm/report/model_tables.hpp"

#include "significant_digits.hpp"

namespace resotherm::report {

namespace {

FigureEntry entry_for(const Figure& fig) {
  FigureEntry e;
  e.svg_file = fig.name + ".svg";
  e.caption = fig.caption;
  e.script_file = fig.name + ".gp";
  for (const auto& d : fig.data) e.data_files.push_back(data_file_name(fig.name, d.name));
  return e;
}

// A figure drawn twice, wide and narrow (FigureLayout): the narrow one
// reads the wide one's data files, so the data are written once.
template <class Draw>
void add_figure(std::vector<Figure>& figures, Section& section, Draw draw) {
  figures.push_back(draw(FigureLayout{}));
  FigureEntry e = entry_for(figures.back());
  Figure narrow = draw(narrow_layout());
  narrow.name += "_narrow";
  narrow.data.clear();
  e.narrow_svg_file = narrow.name + ".svg";
  figures.push_back(std::move(narrow));
  section.figures.push_back(std::move(e));
}

// A file-name word: letters, digits, '-' and '_' kept, the rest '_'.
std::string file_word(const std::string& text) {
  std::string out;
  for (unsigned char c : text) out += (std::isalnum(c) || c == '-' || c == '_') ? static_cast<char>(c) : '_';
  return out;
}

// The figure under NAME+tag: its files and the names its script reads.
Figure renamed(Figure fig, const std::string& tag) {
  if (tag.empty()) return fig;
  const std::string from = "'" + fig.name + "_", to = "'" + fig.name + tag + "_";
  for (std::size_t at = fig.body.find(from); at != std::string::npos; at = fig.body.find(from, at + to.size()))
    fig.body.replace(at, from.size(), to);
  fig.name += tag;
  return fig;
}

// ---- the calibration side -------------------------------------------------

struct CalibrationFigures {
  ThermometerFigureInput thermometer;
  BiasFigureInput bias;
};

// The calibration points of the model, its calibrated range and, when given,
// the chamber log, as the thermometer and bias figures draw them.
CalibrationFigures calibration_figures(const model::AxisModel& axis, const std::optional<ChamberCurves>& chamber,
                                       const std::string& unit) {
  CalibrationFigures out;
  const auto kind = axis.thermometer.kind;
  const auto thermometer = io::to_core<double>(axis).thermometer;
  auto& th = out.thermometer;
  th.k_hz_per_c = axis.thermometer.k_hz_per_c;
  th.f0_hz = axis.thermometer.f0_hz;
  auto& bi = out.bias;
  bi.coefficients = axis.bias.coefficients;
  bi.rate_unit = unit;
  bi.covariance = axis.bias.covariance;
  bi.residual_sd = axis.bias.residual_sd;
  if (axis.bias.rate_term)
    bi.caption_note = "The residuals are of q alone: the loop between heating and cooling is the dT/dt term, d = " +
                      sig(axis.bias.rate_term->coefficient, 4) + " " + unit + " per " +
                      (kind == model::ThermometerKind::none ? "Hz" : "°C") + "/min, which the model removes too (d·dx/dt).";
  if (kind == model::ThermometerKind::sensor) bi.x_label = "Sensor temperature T_{sensor} (°C)";
  if (kind == model::ThermometerKind::none) bi.x_label = "f − f_{ref} (Hz)";
  // x of the bias fit from a point's frequency (and sensor) values.
  auto x_of = [&](double freq_hz, double sensor_c) {
    switch (kind) {
      case model::ThermometerKind::frequency: return thermometer.temperature_c(freq_hz);
      case model::ThermometerKind::sensor: return sensor_c;
      case model::ThermometerKind::none: return freq_hz - axis.thermometer.freq_ref_hz;
    }
    return std::nan("");
  };
  const model::ModelRange& range = axis.range;
  if (std::isfinite(range.temp_hat_min_c) && std::isfinite(range.temp_hat_max_c) && kind != model::ThermometerKind::none) {
    bi.range_min_c = range.temp_hat_min_c;
    bi.range_max_c = range.temp_hat_max_c;
  } else if (kind == model::ThermometerKind::frequency && range.recorded() && range.freq_max_hz > range.freq_min_hz) {
    const double a = thermometer.temperature_c(range.freq_min_hz);
    const double b = thermometer.temperature_c(range.freq_max_hz);
    bi.range_min_c = std::min(a, b);
    bi.range_max_c = std::max(a, b);
  }
  for (const auto& p : axis.points) {
    th.plateau_temp_c.push_back(p.temp_c);
    th.plateau_freq_hz.push_back(p.freq_hz);
    bi.plateau_temp_c.push_back(std::isfinite(p.temp_hat_c) ? p.temp_hat_c : x_of(p.freq_hz, p.temp_c));
    bi.plateau_bias.push_back(p.rate);
  }
  if (chamber) {
    if (chamber->through_lags) {
      const auto& lags = axis.thermometer.lag_time_constants_s;
      th.x_label = "Chamber temperature through the lags, T_{res} (°C)";
      th.x_note = "The chamber temperature is drawn through the identified thermal lags τ1 = " + sig(lags[0], 4) +
                  " s and τ2 = " + sig(lags[1], 4) + " s in cascade, as the thermometer was fitted.";
    }
    th.log_temp_c = chamber->thermometer.x;
    th.log_freq_hz = chamber->thermometer.y;
    bi.log_temp_c = chamber->bias.x;
    bi.log_bias = chamber->bias.y;
    bi.log_direction = chamber->direction;
  }
  return out;
}

// One calibration section per axis: the model, its fit quality, the figures.
Section calibration_section(const UnitPageInput& in, std::size_t ai, std::vector<Figure>& figures) {
  const model::GyroModel& model = in.model;
  const model::AxisModel& ax = model.axes[ai];
  const std::string& unit = in.rate_unit;
  const std::optional<ChamberCurves> none;
  const auto& chamber = ai < in.chambers.size() ? in.chambers[ai] : none;
  const auto calib = calibration_figures(ax, chamber, unit);
  const std::size_t log_rows = chamber ? chamber->rows : 0, plateaus = ax.points.size();
  Section s;
  s.heading = model.axes.size() > 1 ? "Calibration, axis " + axis_label(ax, ai) : "Calibration";
  s.tables.push_back(model_table(ax, unit));
  if (auto q = quality_table(ax, unit, model.provenance)) s.tables.push_back(*q);
  if (log_rows == 0 && plateaus == 0) {
    s.paragraphs.push_back("No chamber log was given (--chamber) and the model holds no points: the thermometer "
                           "and bias figures are left out.");
    return s;
  }
  s.paragraphs.push_back(
      plateaus ? fmt::format("{} {}{}.", plateaus,
                             model.method == "points" ? "calibration points" : "soaked plateaus from the calibration",
                             log_rows ? fmt::format(", over the chamber log ({} rows)", log_rows) : "")
               : fmt::format("The chamber log ({} rows); the model holds no point list, so the figures "
                             "show the log itself (bias as τ = {} s averages).",
                             log_rows, sig(in.tau_s)));
  // Each axis' figures under their own names (bias, bias_gyro_y, ...).
  const std::string tag = ai == 0 ? "" : "_" + file_word(axis_label(ax, ai));
  if (ax.thermometer.kind == model::ThermometerKind::frequency)
    add_figure(figures, s, [&](const FigureLayout& l) { return renamed(thermometer_figure(calib.thermometer, l), tag); });
  add_figure(figures, s, [&](const FigureLayout& l) { return renamed(bias_figure(calib.bias, l), tag); });
  if (ax.scale_factor && !ax.scale_factor->coefficients_ppm.empty() && calib.bias.range_max_c > calib.bias.range_min_c) {
    ScaleFactorFigureInput sf{ax.scale_factor->coefficients_ppm, ax.scale_factor->std_errors_ppm,
                              calib.bias.range_min_c, calib.bias.range_max_c};
    if (!calib.bias.x_label.empty()) sf.x_label = calib.bias.x_label;
    add_figure(figures, s, [&](const FigureLayout& l) { return renamed(scale_factor_figure(sf, l), tag); });
  }
  return s;
}

// ---- the run side -----------------------------------------------------------

// What gave the ideal compensation, as the comparison's text names it.
std::string ideal_description(IdealSource source) {
  switch (source) {
    case IdealSource::true_temperature_polynomial: return "true resonator temperature";
    case IdealSource::true_bias: return "true bias removed";
    case IdealSource::model_at_true_temperature: break;
  }
  return "model at the true resonator temperature";
}

std::string ideal_label(IdealSource source) { return "ideal (" + ideal_description(source) + ")"; }

bool sensor_model(const UnitPageInput& in) { return in.model.axis().thermometer.kind == model::ThermometerKind::sensor; }

// Before and after over time.
Section run_section(const UnitPageInput& in, std::vector<Figure>& figures) {
  const RunPage& run = *in.run;
  const bool sensor = sensor_model(in);
  TimeSeriesFigureInput ts;
  ts.raw = run.raw;
  ts.compensated = run.compensated;
  ts.raw_averages = run.raw_averages;
  ts.compensated_averages = run.compensated_averages;
  ts.temperatures.push_back({sensor ? "sensor temperature" : "T̂ from the resonance frequency", run.temp_hat});
  if (run.case_temp) ts.temperatures.push_back({"case sensor", *run.case_temp});
  if (run.true_temp) ts.temperatures.push_back({"resonator (truth)", *run.true_temp});
  ts.tau_s = run.tau_s;
  ts.rate_unit = in.rate_unit;
  Section s;
  s.heading = "Run: before and after compensation";
  const double samples = static_cast<double>(run.samples);
  s.paragraphs.push_back(fmt::format(
      "{}: {} samples every {} s ({} h). {} of them ({:.2f} %) lie outside the calibrated {} range "
      "(compensated all the same, by extrapolation).",
      run.path, run.samples, sig(run.tau0_s, 6), sig(samples * run.tau0_s / 3600.0, 4), run.out_of_range,
      100.0 * static_cast<double>(run.out_of_range) / samples, sensor ? "sensor temperature" : "frequency"));
  add_figure(figures, s, [&](const FigureLayout& l) { return time_series_figure(ts, l); });
  return s;
}

std::string change_text(double before, double v) {
  return before > 0 ? fmt::format("{:+.1f} %", 100.0 * (v - before) / before) : "";
}

// Bias and bias stability of each compensation.
Table stability_table(const UnitPageInput& in) {
  const RunPage& run = *in.run;
  const std::string& unit = in.rate_unit;
  Table st;
  st.caption = fmt::format("Bias and bias stability at τ = {} s", sig(run.after.tau_s));
  st.header = {"rate", "bias, mean (" + unit + ")", "stability 1σ (" + unit + ")", "windows", "change"};
  auto row = [&](const std::string& name, const analysis::BiasStability& b, bool with_change) {
    st.rows.push_back({name, sig(b.mean), sig(b.stability), std::to_string(b.n_windows),
                       with_change ? change_text(run.before.stability, b.stability) : ""});
  };
  row("before compensation", run.before, false);
  row(sensor_model(in) ? "after compensation (die sensor)" : "after compensation (sensorless)", run.after, true);
  if (run.case_sensor) row("after, case sensor", run.case_sensor->stability, true);
  if (run.ideal) row("after, " + ideal_label(run.ideal_source), run.ideal->stability, true);
  st.note = "Bias: mean of all samples. Bias stability: 1σ (n−1) of the means of non-overlapping τ windows "
            "(GJB 2426A-2004 bias stability; seed paper Zheng et al. 2017, § 4).";
  return st;
}

// The stability figure: each requested statistic before and after, one band pair.
DeviationFigureInput deviation_input(const RunPage& run, const std::string& unit) {
  DeviationFigureInput dv;
  dv.rate_unit = unit;
  std::string stat_names;
  for (const auto& c : run.statistics) stat_names += (stat_names.empty() ? "" : ", ") + std::string(analysis::name(c.statistic));
  const bool one = run.statistics.size() == 1;
  dv.statistic = one && run.statistics[0].statistic == analysis::Statistic::oadev ? "overlapping Allan deviation" : stat_names;
  bool oadev = false;
  for (std::size_t i = 0; i < run.statistics.size(); ++i) {
    const auto stat = run.statistics[i].statistic;
    oadev = oadev || stat == analysis::Statistic::oadev;
    const std::string suffix = one ? "" : std::string(", ") + std::string(analysis::name(stat));
    const std::string unit_note = stat == analysis::Statistic::tdev ? " (" + unit + "·s)" : "";
    auto cb = deviation_curve("before" + suffix + unit_note, run.statistics[i].before);
    auto ca = deviation_curve("after" + suffix + unit_note, run.statistics[i].after);
    if (i > 0) cb.lower.clear(), cb.upper.clear(), ca.lower.clear(), ca.upper.clear();  // one band pair
    if (one) cb.label = "before compensation", ca.label = "after compensation";
    dv.curves.push_back(cb);
    dv.curves.push_back(ca);
  }
  if (oadev) add_slope_lines(dv, run.allan_after, "after");
  return dv;
}

// Stability and noise: the tables and the Allan deviation with χ²
// confidence bands and the noise parameters of IEEE Std 952 Annex C; the
// headline rows of the run go to `headline`.
Section stability_section(const UnitPageInput& in, Table& headline, std::vector<Figure>& figures) {
  const RunPage& run = *in.run;
  const std::string& unit = in.rate_unit;
  headline.caption = fmt::format("Bias stability at τ = {} s", sig(run.after.tau_s));
  headline.header = {"", "before", "after", "change", "unit"};
  headline.rows.push_back({"bias stability (1σ of τ-averages)", sig(run.before.stability), sig(run.after.stability),
                           change_text(run.before.stability, run.after.stability), unit});
  headline.rows.push_back({"bias (mean)", sig(run.before.mean), sig(run.after.mean), "", unit});
  Section a;
  a.heading = "Stability and noise";
  a.tables.push_back(stability_table(in));
  const DeviationFigureInput dv = deviation_input(run, unit);
  add_figure(figures, a, [&](const FigureLayout& l) { return deviation_figure(dv, l); });
  const auto rows = noise_rows(run.allan_before, run.allan_after, unit, run.deg_per_hour);
  a.tables.push_back(noise_table(rows));
  // N and B in the headline too (they are what a datasheet quotes).
  for (const NoiseRow& r : rows)
    if (r.term == analysis::NoiseTerm::angle_random_walk || r.term == analysis::NoiseTerm::bias_instability)
      headline.rows.push_back({r.name, r.before, r.after, "", r.unit});
  if (auto nf = noise_fit_table(run.noise_fit, unit); !nf.rows.empty()) a.tables.push_back(nf);
  a.tables.push_back(allan_table(run.allan_before, run.allan_after, unit));
  return a;
}

// The compensations by temperature source side by side (when the run has a
// case sensor or the truth).
std::optional<Section> comparison_section(const UnitPageInput& in, std::vector<Figure>& figures) {
  const RunPage& run = *in.run;
  if (!run.case_sensor && !run.ideal) return std::nullopt;
  const bool sensor = sensor_model(in);
  ComparisonFigureInput cf;
  cf.curves.push_back({sensor ? "die sensor" : "sensorless (resonance frequency)", run.compensated_averages});
  if (run.case_sensor) cf.curves.push_back({"case sensor", run.case_sensor->averages});
  if (run.ideal) cf.curves.push_back({ideal_label(run.ideal_source), run.ideal->averages});
  cf.reference = run.ideal ? static_cast<int>(cf.curves.size()) - 1 : -1;
  cf.tau_s = run.tau_s;
  cf.rate_unit = in.rate_unit;
  Section c;
  c.heading = sensor ? "Die sensor against case sensor against ideal" : "Sensorless against case sensor against ideal";
  c.paragraphs.push_back(
      std::string("The run compensated from three temperatures: ") +
      (sensor ? "the die sensor the model was calibrated against (" + in.model.axis().sensor_col + "), "
              : std::string("T̂ from the resonance frequency (sensorless), ")) +
      "the case sensor (which lags the resonator and misses its self-heating), and the truth where "
      "the run carries it (a simulated run). " +
      (run.case_polynomial_fitted
           ? "The case sensor drives a bias polynomial fitted against the case sensor over the same plateaus."
           : "The case sensor drives the model's own bias polynomial.") +
      (run.ideal ? " Ideal: " + ideal_description(run.ideal_source) + "." : std::string()));
  add_figure(figures, c, [&](const FigureLayout& l) { return comparison_figure(cf, l); });
  return c;
}

Section verdict_section(const UnitPageInput& in) {
  Section v;
  v.heading = "Verdict against limits";
  v.verdicts = in.verdicts;
  const auto count = [&](Verdict::Status status) {
    return std::count_if(in.verdicts.begin(), in.verdicts.end(), [&](const Verdict& x) { return x.status == status; });
  };
  const auto failed = count(Verdict::Status::fail);
  v.paragraphs.push_back(fmt::format("{} of {} limits met{} (limits: {}).", count(Verdict::Status::pass),
                                     in.verdicts.size(), failed ? fmt::format(", {} failed", failed) : "",
                                     in.limits_path));
  return v;
}

}  // namespace

UnitPage unit_page(const UnitPageInput& in) {
  UnitPage page;
  auto& figures = page.figures;
  std::vector<Section> sections;
  for (std::size_t ai = 0; ai < in.model.axes.size(); ++ai) sections.push_back(calibration_section(in, ai, figures));
  if (in.model.axes.size() > 1) sections.insert(sections.begin(), axes_section(in.model, in.rate_unit));
  Table headline;  // the numbers a reader wants first (run only)
  if (in.run) {
    sections.push_back(run_section(in, figures));
    sections.push_back(stability_section(in, headline, figures));
    if (auto c = comparison_section(in, figures)) sections.push_back(std::move(*c));
  }
  Section m;
  m.heading = "Model JSON";
  m.preformatted = io::model_to_json(in.model);
  sections.push_back(std::move(m));
  if (!headline.rows.empty()) {
    Section top;
    top.heading = "Summary";
    top.tables.push_back(headline);
    sections.insert(sections.begin(), std::move(top));
  }
  if (!in.verdicts.empty()) sections.insert(sections.begin(), verdict_section(in));

  HtmlReport& html = page.html;
  html.title = in.title;
  html.generator = in.generator;
  html.commands = in.commands;
  html.sections = std::move(sections);
  html.facts = provenance_facts(in.model);
  html.facts.emplace_back("report by", in.generator);
  html.files = in.files;
  html.subtitle = "Model " + (in.model_path.empty() ? std::string("from calibrate") : in.model_path) +
                  (in.chamber_path.empty() ? "" : ", chamber log " + in.chamber_path) +
                  (in.run_path.empty() ? "" : ", run " + in.run_path);
  return page;
}

}  // namespace resotherm::report
