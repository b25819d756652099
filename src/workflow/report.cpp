#include "resotherm/workflow/report.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iterator>
#include <map>
#include <optional>

#include "resotherm/core/rate_unit.hpp"
#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/calib/thermal_lag_fit.hpp"
#include "resotherm/analysis/bias_stability.hpp"
#include "resotherm/analysis/confidence.hpp"
#include "resotherm/analysis/noise_identification.hpp"
#include "resotherm/analysis/noise_parameters.hpp"
#include "resotherm/core/compensator.hpp"
#include "resotherm/io/column_table.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/io/staging_directory.hpp"
#include "resotherm/io/time_order.hpp"
#include "resotherm/report/decimation.hpp"
#include "resotherm/report/figures.hpp"
#include "resotherm/report/gnuplot_figure.hpp"
#include "resotherm/report/html_report.hpp"
#include "resotherm/report/limits.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/version.hpp"
#include "resotherm/workflow/calibrate.hpp"
#include "resotherm/workflow/noise_analysis.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t envelope_buckets = 2000;  // a band 2000 wide is smooth at 1000 px
constexpr std::size_t max_scatter_points = 4000;

std::string sig(double v, int digits = 4) { return fmt::format("{:.{}g}", v, digits); }

// ---- the calibration side -------------------------------------------------

struct CalibrationFigures {
  report::ThermometerFigureInput thermometer;
  report::BiasFigureInput bias;
  bool frequency_thermometer = true;  // else no thermometer figure (sensor or none kind)
  std::size_t log_rows = 0;
  std::size_t plateaus = 0;
};

std::size_t samples_per_tau(double tau_s, double tau0_s) {
  if (!(tau0_s > 0)) return 1;
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(tau_s / tau0_s)));
}

// Below this chamber rate a ramp log is soaking, not heating or cooling.
constexpr double soak_c_per_min = 0.05;

CalibrationFigures calibration_figures(const model::GyroModel& model, const model::AxisModel& axis,
                                       const ReportRequest& req, const std::string& unit) {
  CalibrationFigures out;
  const auto kind = axis.thermometer.kind;
  out.frequency_thermometer = kind == model::ThermometerKind::frequency;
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
  // x of the bias fit from a row's frequency (and sensor) values.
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
  // The calibration points the model was fitted to.
  out.plateaus = axis.points.size();
  for (const auto& p : axis.points) {
    th.plateau_temp_c.push_back(p.temp_c);
    th.plateau_freq_hz.push_back(p.freq_hz);
    bi.plateau_temp_c.push_back(std::isfinite(p.temp_hat_c) ? p.temp_hat_c : x_of(p.freq_hz, p.temp_c));
    bi.plateau_bias.push_back(p.rate);
  }
  if (!req.chamber_path.empty()) {
    const auto& c = req.columns;
    // Each axis has its own rate (and frequency, sensor) column; the request's names are the defaults.
    const std::string rate_col = axis.rate_col.empty() ? c.rate : axis.rate_col;
    const std::string freq_col = axis.freq_col.empty() ? c.freq : axis.freq_col;
    std::vector<std::string> cols = {c.time, freq_col, rate_col, c.chamber_temp};
    const bool sensor = kind == model::ThermometerKind::sensor;
    if (sensor) cols[1] = axis.sensor_col;  // a sensor model may have no frequency column
    const auto table = io::read_columns(req.chamber_path, cols, {.increasing = c.time, .min_rows = 2, .delimiter = io::delimiter_option(req.delimiter)});
    out.log_rows = table.rows();
    const auto& time = table.values[0];
    const auto& freq = table.values[1];
    const auto& rate = table.values[2];
    const auto& temp = table.values[3];
    if (!sensor) {
      // A ramp's thermometer was fitted against the chamber temperature
      // through the identified lags (calib/thermal_lag_fit.hpp): drawn
      // against the same, or the fit would cut a hysteresis loop.
      std::vector<double> lagged;
      const auto& lags = axis.thermometer.lag_time_constants_s;
      if (lags.size() == 2) {
        lagged.resize(temp.size());
        calib::two_pole_lag(time, temp, lags[0], lags[1], lagged);
        th.x_label = "Chamber temperature through the lags, T_{res} (°C)";
        th.x_note = "The chamber temperature is drawn through the identified thermal lags τ1 = " + sig(lags[0], 4) +
                    " s and τ2 = " + sig(lags[1], 4) + " s in cascade, as the thermometer was fitted.";
      }
      auto thin = report::stride_sample(lagged.empty() ? temp : lagged, freq, max_scatter_points);
      th.log_temp_c = std::move(thin.x);
      th.log_freq_hz = std::move(thin.y);
    }
    // Bias against x: τ-averages, or the rate noise hides the curve.
    const double tau0 = (time.back() - time.front()) / static_cast<double>(time.size() - 1);
    std::vector<double> x(freq.size());
    for (std::size_t i = 0; i < freq.size(); ++i) x[i] = sensor ? freq[i] : x_of(freq[i], 0.0);
    const std::size_t m = samples_per_tau(req.tau_s, tau0);
    const auto averaged = report::block_averages(x, rate, m);
    const std::size_t stride = std::max<std::size_t>(1, (averaged.size() + max_scatter_points - 1) / max_scatter_points);
    for (std::size_t i = 0; i < averaged.size(); i += stride) {
      bi.log_temp_c.push_back(averaged.x[i]);
      bi.log_bias.push_back(averaged.y[i]);
    }
    if (model.method == "ramp") {
      // Heating or cooling by the chamber's τ-averaged rate, °C/min.
      const auto chamber = report::block_averages(time, temp, m);
      for (std::size_t i = 0; i < averaged.size(); i += stride) {
        const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, chamber.size() - 1);
        const double dt_min = (chamber.x[b] - chamber.x[a]) / 60.0;
        const double r = dt_min > 0 ? (chamber.y[b] - chamber.y[a]) / dt_min : 0.0;
        bi.log_direction.push_back(std::abs(r) < soak_c_per_min ? 0.0 : (r > 0 ? 1.0 : -1.0));
      }
    }
  }
  return out;
}

// ---- the run side -----------------------------------------------------------

struct RunData {
  std::size_t samples = 0;
  double tau0_s = 0.0;
  std::size_t m = 1;  // samples per τ
  std::vector<double> time_s, raw, comp;  // every sample (ADEV, envelopes)
  std::vector<double> case_comp, ideal_comp;  // every sample, when the run has the columns
  report::BlockAverager temp_hat, case_temp, true_temp;  // for the figure only
  bool has_case = false, has_true_temp = false, has_ideal = false;
  std::string ideal_label;
  unsigned long long out_of_range = 0;
};

std::optional<std::size_t> optional_column(const io::CsvReader& reader, const std::string& given,
                                           std::initializer_list<const char*> usual) {
  if (!given.empty()) return reader.column(given);  // named by the user: must exist
  for (const char* name : usual)
    if (reader.has_column(name)) return reader.column(name);
  return std::nullopt;
}

RunData read_run(const model::AxisModel& axis, const ReportRequest& req) {
  const auto core_model = io::to_core<double>(axis);
  core::Compensator<double> compensate(core_model);
  io::CsvReader reader(req.run_path, {.delimiter = io::delimiter_option(req.delimiter)});
  const auto& c = req.columns;
  const std::size_t i_time = reader.column(c.time);
  // The thermometer input of each sample: the frequency, or a sensor
  // model's own temperature column.
  const bool sensor = axis.thermometer.kind == model::ThermometerKind::sensor;
  // The axis's own columns where the model records them, as for the chamber log.
  const std::size_t i_freq = reader.column(sensor ? axis.sensor_col : axis.freq_col.empty() ? c.freq : axis.freq_col);
  const std::size_t i_rate = reader.column(axis.rate_col.empty() ? c.rate : axis.rate_col);
  const auto i_case = optional_column(reader, c.case_temp, {"case_temp_c"});
  const auto i_true_temp = optional_column(reader, c.true_temp, {"resonator_temp_c", "true_temp_c", "true_resonator_temp_c"});
  const auto i_true_bias = optional_column(reader, c.true_bias, {"true_bias_dph", "bias_true_dph", "true_bias"});

  RunData run;
  run.has_case = i_case.has_value();
  run.has_true_temp = i_true_temp.has_value();
  run.has_ideal = i_true_bias.has_value() || i_true_temp.has_value();
  const bool ideal_polynomial = i_true_temp && !req.ideal_bias_coefficients.empty();
  run.ideal_label = ideal_polynomial ? "ideal (true resonator temperature)"
                    : i_true_bias    ? "ideal (true bias removed)"
                                     : "ideal (model at the true resonator temperature)";
  auto polynomial = [](const std::vector<double>& coeffs, double x) {
    return core::evaluate_polynomial(coeffs.data(), coeffs.size(), x);
  };
  const std::vector<double>& case_coeffs =
      req.case_bias_coefficients.empty() ? axis.bias.coefficients : req.case_bias_coefficients;

  std::uint64_t total_bytes = 0;
  if (req.run_path != "-") {
    std::error_code ec;
    total_bytes = fs::file_size(req.run_path, ec);
    if (ec) total_bytes = 0;
  }
  const bool progress = req.progress && total_bytes;
  const std::string progress_label = "reading " + fs::path(req.run_path).filename().string();
  std::uint64_t bytes = 0;
  // Reserved once the first rows tell the bytes per row, instead of
  // doubling (and copying) through 10^7 samples.
  auto reserve_for_file = [&] {
    if (!total_bytes || !bytes) return;
    const double rows = 1.02 * static_cast<double>(total_bytes) * static_cast<double>(run.samples) /
                        static_cast<double>(bytes);
    const auto n = static_cast<std::size_t>(rows) + 16;
    run.time_s.reserve(n);
    run.raw.reserve(n);
    run.comp.reserve(n);
    if (run.has_case) run.case_comp.reserve(n);
    if (run.has_ideal) run.ideal_comp.reserve(n);
  };

  // What the τ-averagers take per row; held for the first row until the
  // second gives the sample interval (and so m).
  struct Extras {
    double t, temp_hat, case_temp, true_temp, case_comp, ideal_comp;
  };
  auto add_extras = [&run](const Extras& e) {
    run.temp_hat.add(e.t, e.temp_hat);
    if (run.has_case) run.case_temp.add(e.t, e.case_temp);
    if (run.has_true_temp) run.true_temp.add(e.t, e.true_temp);
  };
  std::optional<Extras> first;
  io::TimeOrder order;
  double previous_time = 0.0;
  while (reader.next()) {
    bytes += reader.line().size() + 1;
    if (progress) req.progress(progress_label, bytes, total_bytes);
    const double t = reader.number(i_time);
    const double f = reader.number(i_freq);
    const double r = reader.number(i_rate);
    order.check(reader, i_time, t);
    // A dT/dt term needs the step; the first sample starts its estimator (dt 0).
    // (f is the sensor temperature for a sensor model.)
    const auto out = compensate.apply(sensor ? 0.0 : f, sensor ? f : 0.0, r, run.samples ? t - previous_time : 0.0);
    // Squares beyond 1e300 overflow the deviations (and their plots).
    if (std::abs(r) > 1e150) reader.fail(i_rate, "too large for the statistics (|value| > 1e150: its squares overflow)");
    if (std::abs(out.rate) > 1e150)
      reader.fail(i_freq, fmt::format("the compensated rate {} is too large for the statistics (|value| > 1e150): "
                                      "the {} is far outside the calibrated range",
                                      out.rate, sensor ? "sensor temperature" : "frequency"));
    Extras e{t, out.temp_c, 0.0, 0.0, 0.0, 0.0};
    if (i_case) {
      e.case_temp = reader.number(*i_case);
      e.case_comp = r - polynomial(case_coeffs, e.case_temp);
    }
    if (i_true_temp) e.true_temp = reader.number(*i_true_temp);
    if (ideal_polynomial) e.ideal_comp = r - polynomial(req.ideal_bias_coefficients, e.true_temp);
    else if (i_true_bias) e.ideal_comp = r - reader.number(*i_true_bias);
    else if (i_true_temp) e.ideal_comp = r - core_model.bias(e.true_temp);
    if (run.samples == 0) {
      first = e;
    } else {
      if (run.samples == 1) {
        run.m = samples_per_tau(req.tau_s, t - previous_time);
        for (auto* a : {&run.temp_hat, &run.case_temp, &run.true_temp})
          *a = report::BlockAverager(run.m);
        add_extras(*first);
      }
      add_extras(e);
    }
    previous_time = t;
    if (run.samples == 1000) reserve_for_file();
    run.time_s.push_back(t);
    run.raw.push_back(r);
    run.comp.push_back(out.rate);
    if (run.has_case) run.case_comp.push_back(e.case_comp);
    if (run.has_ideal) run.ideal_comp.push_back(e.ideal_comp);
    ++run.samples;
  }
  if (progress) req.progress(progress_label, total_bytes, total_bytes);
  if (run.samples < 4) throw io::DataError(reader.path() + ": a run needs at least 4 rows, found " + std::to_string(run.samples));
  run.tau0_s = (run.time_s.back() - run.time_s.front()) / static_cast<double>(run.samples - 1);
  run.out_of_range = compensate.out_of_range();
  return run;
}

// ---- the folder ---------------------------------------------------------------

// Files are made in DIR/.report-PID and moved into DIR on success (index.html
// last), so a failed run leaves DIR as it was.
report::FigureEntry entry_for(const report::Figure& fig) {
  report::FigureEntry e;
  e.svg_file = fig.name + ".svg";
  e.caption = fig.caption;
  e.script_file = fig.name + ".gp";
  for (const auto& d : fig.data) e.data_files.push_back(report::data_file_name(fig.name, d.name));
  return e;
}

std::optional<double> given(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }
std::string or_blank(std::optional<double> v, int digits = 3) { return v ? sig(*v, digits) : std::string(); }

std::string axis_label(const model::AxisModel& a, std::size_t index) {
  if (!a.name.empty()) return a.name;
  if (!a.rate_col.empty()) return a.rate_col;
  return std::to_string(index + 1);
}

// A file-name word: letters, digits, '-' and '_' kept, the rest '_'.
std::string file_word(const std::string& text) {
  std::string out;
  for (unsigned char c : text) out += (std::isalnum(c) || c == '-' || c == '_') ? static_cast<char>(c) : '_';
  return out;
}

// The figure under NAME+tag: its files and the names its script reads.
report::Figure renamed(report::Figure fig, const std::string& tag) {
  if (tag.empty()) return fig;
  const std::string from = "'" + fig.name + "_", to = "'" + fig.name + tag + "_";
  for (std::size_t at = fig.body.find(from); at != std::string::npos; at = fig.body.find(from, at + to.size()))
    fig.body.replace(at, from.size(), to);
  fig.name += tag;
  return fig;
}

// Every axis side by side: the numbers to compare across axes.
report::Section axes_section(const model::GyroModel& model, const std::string& unit) {
  report::Section s;
  s.heading = "Axes";
  report::Table t;
  t.caption = fmt::format("{} axes", model.axes.size());
  t.header = {"axis", "thermometer", "k (Hz/°C)", "bias order", "bias residual SD (" + unit + ")",
              "dT/dt term d (" + unit + " per °C/min)", "lag τ (s)", "scale factor s1 (ppm/°C)"};
  for (std::size_t i = 0; i < model.axes.size(); ++i) {
    const auto& a = model.axes[i];
    const auto kind = a.thermometer.kind;
    std::string lags;
    for (double l : a.thermometer.lag_time_constants_s) lags += (lags.empty() ? "" : " + ") + sig(l, 4);
    t.rows.push_back({axis_label(a, i),
                      kind == model::ThermometerKind::frequency ? "frequency"
                      : kind == model::ThermometerKind::sensor  ? "sensor " + a.sensor_col
                                                                : "none (bias against f)",
                      kind == model::ThermometerKind::frequency ? sig(a.thermometer.k_hz_per_c, 6) : "",
                      std::to_string(a.bias.order >= 0 ? a.bias.order : static_cast<int>(a.bias.coefficients.size()) - 1),
                      or_blank(given(a.bias.residual_sd), 4),
                      a.bias.rate_term ? sig(a.bias.rate_term->coefficient, 4) : "",
                      lags,
                      a.scale_factor && a.scale_factor->coefficients_ppm.size() > 1 ? sig(a.scale_factor->coefficients_ppm[1], 4)
                                                                                     : ""});
  }
  // A column no axis has a value in is left out.
  for (std::size_t c = t.header.size(); c-- > 1;)
    if (std::all_of(t.rows.begin(), t.rows.end(), [&](const auto& row) { return row[c].empty(); })) {
      t.header.erase(t.header.begin() + static_cast<std::ptrdiff_t>(c));
      for (auto& row : t.rows) row.erase(row.begin() + static_cast<std::ptrdiff_t>(c));
    }
  t.note = "One calibration section per axis follows. Blank: the axis' model has no such term.";
  s.tables.push_back(std::move(t));
  return s;
}

// A figure drawn twice, wide and narrow (FigureLayout): the narrow one
// reads the wide one's data files, so the data are written once.
template <class Draw>
void add_figure(std::vector<report::Figure>& figures, report::Section& section, Draw draw) {
  figures.push_back(draw(report::FigureLayout{}));
  report::FigureEntry e = entry_for(figures.back());
  report::Figure narrow = draw(report::narrow_layout());
  narrow.name += "_narrow";
  narrow.data.clear();
  e.narrow_svg_file = narrow.name + ".svg";
  figures.push_back(std::move(narrow));
  section.figures.push_back(std::move(e));
}


report::Table model_table(const model::AxisModel& axis, const std::string& unit) {
  const model::ThermometerModel& th = axis.thermometer;
  const std::vector<double>& std_errors = axis.bias.std_errors;
  const std::vector<double>& c = axis.bias.coefficients;
  report::Table t;
  t.caption = "The model (MODEL.json)";
  t.header = {"quantity", "value", "std. error", "unit"};
  const bool freq_kind = th.kind == model::ThermometerKind::frequency;
  const char* x_name = th.kind == model::ThermometerKind::sensor ? "T" : th.kind == model::ThermometerKind::none ? "u" : "T̂";
  if (freq_kind) {
    t.rows.push_back({"k, frequency slope", io::format_number(th.k_hz_per_c), or_blank(given(th.k_std_error_hz_per_c)),
                      "Hz/°C"});
    t.rows.push_back({"f0, frequency at 0 °C", io::format_number(th.f0_hz), or_blank(given(th.f0_std_error_hz)), "Hz"});
  } else if (th.kind == model::ThermometerKind::sensor) {
    t.rows.push_back({"thermometer", "sensor column " + axis.sensor_col, "", "°C"});
  } else {
    t.rows.push_back({"f_ref, bias against f − f_ref (no thermometer)", io::format_number(th.freq_ref_hz), "", "Hz"});
  }
  for (std::size_t i = 0; i < th.lag_time_constants_s.size(); ++i)
    t.rows.push_back({fmt::format("τ{}, identified thermal lag", i + 1), sig(th.lag_time_constants_s[i], 5), "", "s"});
  if (axis.bias.rate_term)
    t.rows.push_back({"d, dT/dt term", io::format_number(axis.bias.rate_term->coefficient), "",
                      fmt::format("{} per {}/min", unit, freq_kind || th.kind == model::ThermometerKind::sensor ? "°C" : "Hz")});
  if (axis.scale_factor)
    for (std::size_t i = 0; i < axis.scale_factor->coefficients_ppm.size(); ++i)
      t.rows.push_back({fmt::format("s{} (scale factor, {}^{})", i, x_name, i), io::format_number(axis.scale_factor->coefficients_ppm[i]),
                        i < axis.scale_factor->std_errors_ppm.size() ? sig(axis.scale_factor->std_errors_ppm[i], 3) : "",
                        i == 0 ? "ppm" : fmt::format("ppm/°C^{}", i)});
  for (std::size_t i = 0; i < c.size(); ++i) {
    const std::string u = i == 0 ? unit : (i == 1 ? fmt::format("{}/°C", unit) : fmt::format("{}/°C^{}", unit, i));
    t.rows.push_back({fmt::format("c{} (bias, {}^{})", i, x_name, i), io::format_number(c[i]),
                      i < std_errors.size() ? sig(std_errors[i], 3) : "", u});
  }
  if (axis.range.recorded() && axis.range.freq_max_hz > axis.range.freq_min_hz) {
    t.rows.push_back({"calibrated frequency, min", io::format_number(axis.range.freq_min_hz), "", "Hz"});
    t.rows.push_back({"calibrated frequency, max", io::format_number(axis.range.freq_max_hz), "", "Hz"});
  }
  t.note = th.kind == model::ThermometerKind::sensor
               ? "q(T) = Σ cᵢ·Tⁱ with T the sensor temperature (" + axis.sensor_col + "); compensated rate = rate − q(T)."
           : th.kind == model::ThermometerKind::none
               ? std::string("q(u) = Σ cᵢ·uⁱ with u = f − f_ref (no thermometer); compensated rate = rate − q(u).")
               : std::string("q(T̂) = Σ cᵢ·T̂ⁱ with T̂ = (f − f0)/k (seed paper eqs. (12)–(16)); compensated rate = rate − q(T̂) (eq. (17)).");
  // No standard errors in the model: no empty column.
  if (std::all_of(t.rows.begin(), t.rows.end(), [](const auto& row) { return row[2].empty(); })) {
    t.header.erase(t.header.begin() + 2);
    for (auto& row : t.rows) row.erase(row.begin() + 2);
  }
  return t;
}

// A provenance option's value, "" when not recorded.
std::string provenance_option(const model::Provenance& p, const std::string& name) {
  for (const auto& [k, v] : p.options)
    if (k == name) return v;
  return "";
}

// This axis' part of the `outliers` option ("COL: rows N (...); COL2: ..."),
// or all of it when no part names the axis' rate column.
std::string axis_outliers(const std::string& outliers, const model::AxisModel& axis) {
  for (std::size_t at = 0; at < outliers.size();) {
    const std::size_t end = std::min(outliers.find("; ", at), outliers.size());
    const std::string part = outliers.substr(at, end - at);
    for (const std::string& col : {axis.rate_col, axis.name})
      if (!col.empty() && part.rfind(col + ": ", 0) == 0) return part;
    at = end + 2;
  }
  return outliers;
}

// The fit-quality figures of the calibration, where the model carries them,
// and what the robust rule left out of the fit (provenance options
// `outliers`, `outlier_rule`), where recorded.
std::optional<report::Table> quality_table(const model::AxisModel& axis, const std::string& unit,
                                           const model::Provenance& provenance) {
  const model::ThermometerModel& th = axis.thermometer;
  const model::BiasModel& bi = axis.bias;
  report::Table t;
  t.caption = "Fit quality";
  t.header = {"fit", "figure", "value", "unit"};
  auto add = [&](const char* fit, const char* figure, std::optional<double> v, const std::string& u, double scale = 1.0,
                 int digits = 4) {
    if (v) t.rows.push_back({fit, figure, sig(*v * scale, digits), u});
  };
  add("thermometer", "max |residual|", given(th.max_residual_hz), "mHz", 1e3);
  add("thermometer", "residual SD", given(th.residual_sd_hz), "mHz", 1e3);
  add("thermometer", "non-linearity (max |residual| / span)", given(th.nonlinearity), "");
  add("thermometer", "R²", given(th.r_squared), "", 1.0, 10);
  add("bias", "order", bi.order >= 0 ? std::optional<double>(bi.order) : std::nullopt, "");
  add("bias", "max |residual|", given(bi.max_residual), unit);
  add("bias", "residual SD", given(bi.residual_sd), unit);
  add("bias", "R²", given(bi.r_squared), "", 1.0, 10);
  if (const std::string o = provenance_option(provenance, "outliers"); !o.empty())
    t.rows.push_back({"robust rule", "samples left out", axis_outliers(o, axis), ""});
  if (const std::string r = provenance_option(provenance, "outlier_rule"); !r.empty())
    t.rows.push_back({"robust rule", "rule", r, ""});
  if (t.rows.empty()) return std::nullopt;
  if (!bi.order_criterion.empty()) t.note = "Bias order: " + bi.order_criterion + ".";
  return t;
}

// The rate unit for labels: given, else the model's, else from the column name.
std::string rate_unit_for(const ReportRequest& req, const model::GyroModel& model) {
  if (!req.rate_unit.empty()) return req.rate_unit;
  const std::string& r = model.units.rate;
  if (!r.empty() && r.rfind("unit of column", 0) != 0) return r;
  const std::string from_column = rate_unit_from_column(req.columns.rate);
  return from_column.empty() ? "rate unit" : from_column;
}

// ---- Allan deviation, its confidence band, the noise parameters -------------

struct Allan {
  analysis::DeviationResult dev;
  analysis::ConfidenceCurve ci;
  analysis::NoiseParameters noise;
  bool noise_read = false;
};

Allan allan_of(const std::vector<double>& y, double tau0_s, analysis::Statistic stat = analysis::Statistic::oadev) {
  Allan a;
  a.dev = analysis::deviation(stat, y, tau0_s);
  const auto alpha = analysis::alphas(analysis::identify_noise(y, a.dev.m));
  try {
    a.ci = analysis::confidence_intervals(a.dev, alpha, y.size());
  } catch (const std::exception&) {
    a.ci = {};  // a statistic without intervals: drawn without a band
  }
  // The IEEE 952 reading is defined on the Allan variance.
  // Only where σ > 0 (a record of period 2 has σ = 0 at even m).
  analysis::DeviationResult positive;
  for (std::size_t i = 0; i < a.dev.tau_s.size(); ++i)
    if (a.dev.deviation[i] > 0 && std::isfinite(a.dev.deviation[i])) {
      positive.m.push_back(a.dev.m[i]);
      positive.tau_s.push_back(a.dev.tau_s[i]);
      positive.deviation.push_back(a.dev.deviation[i]);
      positive.n_terms.push_back(a.dev.n_terms[i]);
    }
  if (stat == analysis::Statistic::oadev && positive.tau_s.size() >= 3) {
    positive.statistic = a.dev.statistic;
    positive.tau0_s = a.dev.tau0_s;
    a.noise = analysis::read_noise_parameters(positive);
    a.noise_read = true;
  }
  return a;
}

report::DeviationCurve curve_of(const std::string& label, const Allan& a) {
  report::DeviationCurve c{label, a.dev.tau_s, a.dev.deviation, a.ci.ci_low, a.ci.ci_high};
  if (c.lower.size() != c.tau_s.size()) c.lower.clear(), c.upper.clear();
  return c;
}

// The slope lines of IEEE Std 952 Annex C over the τ range where each term
// showed, from its slope-line reading, and a mark where N (τ = 1 s) and K
// (τ = 3 s) are read when that τ is on the plot.
void add_slope_lines(report::DeviationFigureInput& fig, const Allan& a, const std::string& which) {
  if (!a.noise_read) return;
  const double tau_lo = a.dev.tau_s.front(), tau_hi = a.dev.tau_s.back();
  struct Term {
    const analysis::ParameterReading* r;
    const char* name;
    double slope;       // of log σ against log τ
    double read_tau_s;  // where the standard reads it (0: no single τ)
  };
  const Term terms[] = {{&a.noise.quantization_u_s, "Q, slope −1", -1.0, 0.0},
                        {&a.noise.angle_random_walk_u_rts, "N, slope −1/2", -0.5, 1.0},
                        {&a.noise.bias_instability_u, "B, flat floor 0.664·B", 0.0, 0.0},
                        {&a.noise.rate_random_walk_u_per_rts, "K, slope +1/2", 0.5, 3.0},
                        {&a.noise.rate_ramp_u_per_s, "R, slope +1", 1.0, 0.0}};
  for (const auto& t : terms) {
    if (!t.r->found) continue;
    const double v = t.r->line_value;
    // σ(τ) of each term (Annex C.1): Q √3·Q/τ, N N/√τ, B 0.664·B, K K·√(τ/3), R R·τ/√2.
    auto sigma = [&](double tau) {
      if (t.slope == -1.0) return std::sqrt(3.0) * v / tau;
      if (t.slope == -0.5) return v / std::sqrt(tau);
      if (t.slope == 0.0) return 0.664 * v;
      if (t.slope == 0.5) return v * std::sqrt(tau / 3.0);
      return v * tau / std::sqrt(2.0);
    };
    // Drawn a little past the region, so the line reads as a line.
    const double from = std::max(tau_lo, t.r->tau_min_s / 2.0), to = std::min(tau_hi, t.r->tau_max_s * 2.0);
    report::SlopeLine line{which + ": " + t.name + (t.read_tau_s > 0 ? fmt::format(" (read at τ = {} s)", t.read_tau_s) : ""),
                           {from, to}, {sigma(from), sigma(to)}, 0.0, 0.0};
    if (t.read_tau_s >= tau_lo && t.read_tau_s <= tau_hi) {
      line.mark_tau_s = t.read_tau_s;
      line.mark_deviation = sigma(t.read_tau_s);
    }
    fig.slopes.push_back(line);
  }
}

// σ(τ) of a deviation curve at any τ in its range, interpolated on log-log
// axes (NaN outside it).
double sigma_at(const analysis::DeviationResult& d, double tau_s) {
  const auto& t = d.tau_s;
  for (std::size_t i = 0; i + 1 < t.size(); ++i)
    if (tau_s >= t[i] && tau_s <= t[i + 1] && d.deviation[i] > 0 && d.deviation[i + 1] > 0) {
      const double w = std::log(tau_s / t[i]) / std::log(t[i + 1] / t[i]);
      return std::exp((1 - w) * std::log(d.deviation[i]) + w * std::log(d.deviation[i + 1]));
    }
  if (!t.empty() && tau_s == t.back()) return d.deviation.back();
  return std::nan("");
}

// A term read before compensation where the compensated run's σ over the
// same τ is less than half of it: the slope there is the thermal drift that
// compensation removed (a true noise term would remain), so it is not
// reported as that term (a drift looks like rate random walk or ramp).
constexpr double drift_ratio = 2.0;
bool drift_dominated(const analysis::ParameterReading& r, const Allan& before, const Allan& after) {
  if (!r.found) return false;
  const double tau = std::sqrt(r.tau_min_s * r.tau_max_s);
  const double b = sigma_at(before.dev, tau), a = sigma_at(after.dev, tau);
  return std::isfinite(a) && std::isfinite(b) && a > 0 && b > drift_ratio * a;
}

report::Table noise_table(const Allan& allan_before, const Allan& allan_after, const std::string& unit) {
  const analysis::NoiseParameters& before = allan_before.noise;
  const analysis::NoiseParameters& after = allan_after.noise;
  report::Table t;
  t.caption = "Noise parameters from the Allan deviation (IEEE Std 952 Annex C)";
  t.header = {"parameter", "before", "after", "unit", "τ range after (s)"};
  const bool dph = core::rate_unit_from_name(unit) == core::RateUnit::deg_per_h;
  auto cell = [](const analysis::ParameterReading& r, double scale) {
    return r.found ? sig(r.value * scale) : std::string("not seen");
  };
  auto range = [](const analysis::ParameterReading& r) {
    return r.found ? sig(r.tau_min_s, 3) + " – " + sig(r.tau_max_s, 3) : std::string("");
  };
  struct Row {
    const char* name;
    const analysis::ParameterReading analysis::NoiseParameters::*field;
    std::string unit_u;
    double dph_scale;
    const char* dph_unit;
  };
  const Row rows[] = {
      {"Q, quantization (slope −1)", &analysis::NoiseParameters::quantization_u_s, unit + "·s", 1.0 / 3600.0, "°"},
      {"N, angle random walk (slope −½, σ at τ = 1 s)", &analysis::NoiseParameters::angle_random_walk_u_rts,
       unit + "·√s", 1.0 / 60.0, "°/√h"},
      {"B, bias instability (flat minimum / 0.664)", &analysis::NoiseParameters::bias_instability_u, unit, 1.0, "°/h"},
      {"K, rate random walk (slope +½, σ at τ = 3 s)", &analysis::NoiseParameters::rate_random_walk_u_per_rts,
       unit + "/√s", 60.0, "°/h/√h"},
      {"R, rate ramp (slope +1)", &analysis::NoiseParameters::rate_ramp_u_per_s, unit + "/s", 3600.0, "°/h²"}};
  for (const auto& r : rows) {
    const auto& b = before.*(r.field);
    const auto& a = after.*(r.field);
    if (!b.found && !a.found) continue;
    const double scale = dph ? r.dph_scale : 1.0;
    const std::string before_cell = drift_dominated(b, allan_before, allan_after) ? "drift-dominated" : cell(b, scale);
    t.rows.push_back({r.name, before_cell, cell(a, scale), dph ? r.dph_unit : r.unit_u, range(a)});
  }
  if (t.rows.empty()) t.rows.push_back({"(no term showed a region of its slope)", "", "", "", ""});
  t.note = "Values from the combined fit of all terms that showed (σ² = Σ terms); “not seen”: no region of that "
           "slope within the τ range of the run. “drift-dominated”: before compensation, σ over that "
           "term's τ range is more than " + sig(drift_ratio, 2) + "× the compensated σ there, so the slope is the "
           "thermal drift that compensation removes, not that noise term.";
  return t;
}

// The noise model fitted to the whole overlapping Allan variance curve of
// the rate before and after compensation (workflow/noise_analysis.hpp: AVLR,
// Jurado et al. 2019), each term with its 95 % interval and the τ range that
// supports it; in °/√h, °/h, ... when the unit is known. Empty when neither
// record holds a fit (too short, constant).
report::Table noise_fit_table(const std::vector<double>& raw, const std::vector<double>& comp, double tau0_s,
                              const std::string& unit) {
  auto fit = [&](const std::vector<double>& y, const char* which) -> std::optional<NoiseAxis> {
    RateRecord r;
    r.column = which;
    r.unit = unit;
    r.y = y;
    r.tau0_s = tau0_s;
    try {
      NoiseAxis a = analyse_noise_axis(std::move(r), 0.95);
      if (a.fit) return a;
    } catch (const io::DataError&) {
    }
    return std::nullopt;
  };
  const auto before = fit(raw, "before"), after = fit(comp, "after");
  report::Table t;
  if (!before && !after) return t;
  t.caption = "Noise model fitted to the whole Allan variance curve, with 95 % intervals";
  t.header = {"term", "before [95 %]", "after [95 %]", "unit", "τ range after (s)"};
  for (const analysis::NoiseTerm term : analysis::noise_terms) {
    const NoiseAxis& ref = after ? *after : *before;
    const double scale = customary_factor(ref, term);
    const std::string term_unit = scale > 0 ? customary_unit(term) : column_unit(ref, term);
    const double k = scale > 0 ? scale : 1.0;
    auto cell = [&](const std::optional<NoiseAxis>& a) {
      if (!a) return std::string("no fit");
      if (!a->shows(term)) return std::string("does not show");
      const auto& f = (*a->fit)[term];
      return sig(f.value * k) + " [" + sig(f.low * k) + ", " + sig(f.high * k) + "]";
    };
    const bool shows = (before && before->shows(term)) || (after && after->shows(term));
    if (!shows) continue;
    std::string range;
    if (after && after->shows(term)) {
      const auto& f = (*after->fit)[term];
      range = sig(f.tau_min_s, 3) + " – " + sig(f.tau_max_s, 3) + " (" + std::to_string(f.points) + " τ)";
    }
    std::string term_name(analysis::name(term));
    std::replace(term_name.begin(), term_name.end(), '_', ' ');
    t.rows.push_back({std::string(analysis::symbol(term)) + ", " + term_name, cell(before),
                      cell(after), term_unit, range});
  }
  // The curve's minimum: the datasheet's "in-run bias stability".
  auto minimum = [&](const std::optional<NoiseAxis>& a) {
    return a ? sig(a->minimum.sigma) + " at τ = " + sig(a->minimum.tau_s, 3) + " s" : std::string("no fit");
  };
  t.rows.push_back({"σ_min, the curve's minimum", minimum(before), minimum(after), unit, ""});
  t.note = "Generalised least squares of the IEEE Std 952 model on the octave overlapping Allan variance with "
           "the estimates' covariance, non-negative terms (what `resotherm noise` reports); a term shows where it "
           "holds its share of the model's variance at one τ at least. Beside the slope-line table above, which "
           "reads each term on its own region.";
  return t;
}

// The relative href from DIR to `file` when the file is beside the report
// (in DIR, below it, or in the folder that holds DIR), else empty: a link
// that leaves the report's folder would break when the folder is sent on.
std::string href_beside(const fs::path& out_dir, const std::string& file) {
  if (file.empty() || file == "-") return "";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return "";
  const fs::path f = fs::weakly_canonical(fs::absolute(file), ec);
  if (ec) return "";
  const fs::path d = fs::weakly_canonical(fs::absolute(out_dir), ec);
  if (ec) return "";
  const fs::path rel = f.lexically_relative(d);
  if (rel.empty()) return "";
  int ups = 0;
  for (const auto& part : rel) ups += part == "..";
  if (ups > 1 || (ups == 1 && std::distance(rel.begin(), rel.end()) != 2)) return "";
  return text::url_path(rel.generic_string());
}

// The header: where the model came from (model::Provenance, where recorded).
std::vector<std::pair<std::string, std::string>> provenance_facts(const model::GyroModel& m) {
  const model::Provenance& p = m.provenance;
  std::vector<std::pair<std::string, std::string>> facts;
  auto add = [&](const char* label, const std::string& value) {
    if (!value.empty()) facts.emplace_back(label, value);
  };
  add("unit", p.unit_id);
  add("calibrated", p.date);
  add("calibrated by", p.resotherm_version.empty() ? p.made_by
                       : p.made_by.empty()          ? "resotherm " + p.resotherm_version
                                                    : p.made_by + " (resotherm " + p.resotherm_version + ")");
  add("method", m.method);
  add("calibration input", p.input.empty() ? "" : p.input + (p.rows ? fmt::format(" ({} rows)", p.rows) : ""));
  add("input SHA-256", p.input_sha256);
  return facts;
}

// The statistics of analysis::all_statistics by name, in request order
// (empty: oadev).
std::vector<analysis::Statistic> requested_statistics(const std::vector<std::string>& names) {
  if (names.empty()) return {analysis::Statistic::oadev};
  std::vector<analysis::Statistic> out;
  for (const auto& want : names) {
    const analysis::StatisticInfo* s = analysis::statistic_named(want);
    if (!s)
      throw RequestError("report: unknown statistic '" + want + "' (known: " + analysis::statistic_names(", ") + ")");
    if (std::find(out.begin(), out.end(), s->statistic) == out.end()) out.push_back(s->statistic);
  }
  return out;
}

// What each limit quantity measured in this report: value and unit.
using Measured = std::map<std::string, std::pair<double, std::string>>;

std::vector<report::Limit> checked_limits(const std::string& path) {
  if (path.empty()) return {};
  auto limits = report::read_limits(path);
  for (const auto& l : limits) {
    const auto& known = limit_quantities();
    if (std::none_of(known.begin(), known.end(), [&](const LimitQuantity& q) { return l.quantity == q.name; })) {
      std::string names;
      for (const auto& q : known) names += (names.empty() ? "" : ", ") + std::string(q.name);
      throw io::DataError(fmt::format("{}:{}:{}: unknown quantity '{}' (known: {})", path, l.line, l.column,
                                      l.quantity, names));
    }
  }
  return limits;
}

}  // namespace

const std::vector<LimitQuantity>& limit_quantities() {
  static const std::vector<LimitQuantity> q = {
      {"k_hz_per_c", "thermometer slope k, Hz/°C"},
      {"f0_hz", "thermometer frequency at 0 °C, Hz"},
      {"thermometer_residual_sd_hz", "residual SD of the thermometer fit, Hz"},
      {"bias_residual_sd", "residual SD of the bias fit, rate unit"},
      {"bias_max_residual", "largest |residual| of the bias fit, rate unit"},
      {"bias_stability_before", "bias stability of the run before compensation at τ, rate unit"},
      {"bias_stability_after", "bias stability of the run after compensation at τ, rate unit"},
      {"stability_improvement", "bias stability before ÷ after (×)"},
      {"arw_after", "angle random walk N after compensation, °/√h (rate in °/h) or rate unit·√s"},
      {"bias_instability_after", "bias instability B after compensation, rate unit"},
      {"out_of_range_fraction", "share of run samples outside the calibrated frequency range (0…1)"},
  };
  return q;
}

ReportSummary write_report(const ReportRequest& req, const fs::path& out_dir) {
  if (!req.model && req.model_path.empty()) throw RequestError("report: --model is required (or --db for a fleet report)");
  if (!req.model && req.chamber_path.empty() && req.run_path.empty())
    throw RequestError("report: give --chamber, --run or both (with --model)");
  if (!(req.tau_s > 0)) throw io::DataError("report: tau must be positive");
  if (out_dir.empty()) throw RequestError("report: --out is an empty folder name");
  io::check_output_folder(out_dir);  // before the work, not when it is staged
  const model::GyroModel model = req.model ? *req.model : io::read_model(req.model_path);
  const model::AxisModel& axis = model.axis();
  const std::string unit = rate_unit_for(req, model);
  // Read before any work: a bad limits file leaves nothing behind.
  const std::vector<report::Limit> limits = checked_limits(req.limits_path);
  (void)requested_statistics(req.statistics);  // an unknown name fails before the work
  ReportSummary summary;
  Measured measured;
  {
    const auto& th = axis.thermometer;
    const auto& bi = axis.bias;
    auto put = [&](const char* name, double v, const std::string& u) {
      if (std::isfinite(v)) measured[name] = {v, u};
    };
    if (axis.thermometer.kind == model::ThermometerKind::frequency) {
      put("k_hz_per_c", th.k_hz_per_c, "Hz/°C");
      put("f0_hz", th.f0_hz, "Hz");
      put("thermometer_residual_sd_hz", th.residual_sd_hz, "Hz");
    }
    put("bias_residual_sd", bi.residual_sd, unit);
    put("bias_max_residual", bi.max_residual, unit);
  }

  report::HtmlReport html;
  html.title = req.title;
  html.generator = std::string("resotherm ") + resotherm::version;
  html.commands = req.commands;
  std::vector<report::Figure> figures;
  std::vector<report::Section> sections;
  report::Table headline;  // the numbers a reader wants first (run only)

  // Calibration: thermometer and bias, one section per axis.
  for (std::size_t ai = 0; ai < model.axes.size(); ++ai) {
    const model::AxisModel& ax = model.axes[ai];
    const bool several = model.axes.size() > 1;
    const auto calib = calibration_figures(model, ax, req, unit);
    report::Section s;
    s.heading = several ? "Calibration, axis " + axis_label(ax, ai) : "Calibration";
    s.tables.push_back(model_table(ax, unit));
    if (auto q = quality_table(ax, unit, model.provenance)) s.tables.push_back(*q);
    const bool have_data = calib.log_rows > 0 || calib.plateaus > 0;
    // Each axis' figures under their own names (bias, bias_gyro_y, ...).
    const std::string tag = ai == 0 ? "" : "_" + file_word(axis_label(ax, ai));
    if (have_data) {
      s.paragraphs.push_back(
          calib.plateaus ? fmt::format("{} {}{}.", calib.plateaus,
                                       model.method == "points" ? "calibration points" : "soaked plateaus from the calibration",
                                       calib.log_rows ? fmt::format(", over the chamber log ({} rows)", calib.log_rows) : "")
                         : fmt::format("The chamber log ({} rows); the model holds no point list, so the figures "
                                       "show the log itself (bias as τ = {} s averages).",
                                       calib.log_rows, sig(req.tau_s)));
      if (calib.frequency_thermometer)
        add_figure(figures, s, [&](const report::FigureLayout& l) {
          return renamed(report::thermometer_figure(calib.thermometer, l), tag);
        });
      add_figure(figures, s, [&](const report::FigureLayout& l) { return renamed(report::bias_figure(calib.bias, l), tag); });
      if (ax.scale_factor && !ax.scale_factor->coefficients_ppm.empty() && calib.bias.range_max_c > calib.bias.range_min_c) {
        report::ScaleFactorFigureInput sf{ax.scale_factor->coefficients_ppm, ax.scale_factor->std_errors_ppm,
                                          calib.bias.range_min_c, calib.bias.range_max_c};
        if (!calib.bias.x_label.empty()) sf.x_label = calib.bias.x_label;
        add_figure(figures, s, [&](const report::FigureLayout& l) { return renamed(report::scale_factor_figure(sf, l), tag); });
      }
    } else {
      s.paragraphs.push_back("No chamber log was given (--chamber) and the model holds no points: the thermometer "
                             "and bias figures are left out.");
    }
    sections.push_back(std::move(s));
  }
  if (model.axes.size() > 1) sections.insert(sections.begin(), axes_section(model, unit));

  // The run: before/after, stability, Allan deviation, comparison.
  if (!req.run_path.empty()) {
    RunData run = read_run(axis, req);
    summary.run_samples = run.samples;
    const double tau_s = static_cast<double>(run.m) * run.tau0_s;
    summary.tau_s = tau_s;

    report::TimeSeriesFigureInput ts;
    ts.raw = report::min_max_envelope(run.time_s, run.raw, envelope_buckets);
    ts.compensated = report::min_max_envelope(run.time_s, run.comp, envelope_buckets);
    ts.raw_averages = report::block_averages(run.time_s, run.raw, run.m);
    ts.compensated_averages = report::block_averages(run.time_s, run.comp, run.m);
    const bool sensor_model = axis.thermometer.kind == model::ThermometerKind::sensor;
    ts.temperatures.push_back({sensor_model ? "sensor temperature" : "T̂ from the resonance frequency",
                               run.temp_hat.averages()});
    if (run.has_case) ts.temperatures.push_back({"case sensor", run.case_temp.averages()});
    if (run.has_true_temp) ts.temperatures.push_back({"resonator (truth)", run.true_temp.averages()});
    ts.tau_s = tau_s;
    ts.rate_unit = unit;

    const analysis::BiasStabilityOptions stab_opt{.tau_s = req.tau_s};
    const auto before = analysis::bias_stability(run.raw, run.tau0_s, stab_opt);
    const auto after = analysis::bias_stability(run.comp, run.tau0_s, stab_opt);
    summary.stability_before = before.stability;
    summary.stability_after = after.stability;
    measured["bias_stability_before"] = {before.stability, unit};
    measured["bias_stability_after"] = {after.stability, unit};
    if (after.stability > 0) measured["stability_improvement"] = {before.stability / after.stability, "×"};
    measured["out_of_range_fraction"] = {static_cast<double>(run.out_of_range) / static_cast<double>(run.samples), ""};
    summary.tau_s = after.tau_s;

    report::Section s;
    s.heading = "Run: before and after compensation";
    s.paragraphs.push_back(fmt::format(
        "{}: {} samples every {} s ({} h). {} of them ({:.2f} %) lie outside the calibrated {} range "
        "(compensated all the same, by extrapolation).",
        req.run_path, run.samples, sig(run.tau0_s, 6), sig(static_cast<double>(run.samples) * run.tau0_s / 3600.0, 4),
        run.out_of_range, 100.0 * static_cast<double>(run.out_of_range) / static_cast<double>(run.samples),
        sensor_model ? "sensor temperature" : "frequency"));
    add_figure(figures, s, [&](const report::FigureLayout& l) { return report::time_series_figure(ts, l); });

    report::Table st;
    st.caption = fmt::format("Bias and bias stability at τ = {} s", sig(after.tau_s));
    st.header = {"rate", "bias, mean (" + unit + ")", "stability 1σ (" + unit + ")", "windows", "change"};
    auto change = [&](double v) {
      return before.stability > 0 ? fmt::format("{:+.1f} %", 100.0 * (v - before.stability) / before.stability) : "";
    };
    auto row = [&](const std::string& name, const analysis::BiasStability& b, bool with_change) {
      st.rows.push_back({name, sig(b.mean), sig(b.stability), std::to_string(b.n_windows),
                         with_change ? change(b.stability) : ""});
    };
    row("before compensation", before, false);
    row(sensor_model ? "after compensation (die sensor)" : "after compensation (sensorless)", after, true);
    headline.caption = fmt::format("Bias stability at τ = {} s", sig(after.tau_s));
    headline.header = {"", "before", "after", "change", "unit"};
    headline.rows.push_back({"bias stability (1σ of τ-averages)", sig(before.stability), sig(after.stability),
                             change(after.stability), unit});
    headline.rows.push_back({"bias (mean)", sig(before.mean), sig(after.mean), "", unit});
    std::vector<report::NamedSeries> comparison;
    if (run.has_case || run.has_ideal) {
      comparison.push_back({sensor_model ? "die sensor" : "sensorless (resonance frequency)", ts.compensated_averages});
      if (run.has_case) {
        row("after, case sensor", analysis::bias_stability(run.case_comp, run.tau0_s, stab_opt), true);
        comparison.push_back({"case sensor", report::block_averages(run.time_s, run.case_comp, run.m)});
      }
      if (run.has_ideal) {
        row("after, " + run.ideal_label, analysis::bias_stability(run.ideal_comp, run.tau0_s, stab_opt), true);
        comparison.push_back({run.ideal_label, report::block_averages(run.time_s, run.ideal_comp, run.m)});
      }
    }
    st.note = "Bias: mean of all samples. Bias stability: 1σ (n−1) of the means of non-overlapping τ windows "
              "(GJB 2426A-2004 bias stability; seed paper Zheng et al. 2017, § 4).";

    // Allan deviation before and after, with χ² confidence bands and the
    // noise parameters of IEEE Std 952 Annex C.
    report::Section a;
    a.heading = "Stability and noise";
    a.tables.push_back(st);
    const auto allan_raw = allan_of(run.raw, run.tau0_s);
    const auto allan_comp = allan_of(run.comp, run.tau0_s);
    report::DeviationFigureInput dv;
    dv.rate_unit = unit;
    const auto stats = requested_statistics(req.statistics);
    std::string stat_names;
    for (auto st_kind : stats) stat_names += (stat_names.empty() ? "" : ", ") + std::string(analysis::name(st_kind));
    dv.statistic = stats.size() == 1 && stats[0] == analysis::Statistic::oadev ? "overlapping Allan deviation"
                                                                               : stat_names;
    for (std::size_t i = 0; i < stats.size(); ++i) {
      const auto stat = stats[i];
      const std::string suffix = stats.size() > 1 ? std::string(", ") + std::string(analysis::name(stat)) : "";
      const std::string unit_note = stat == analysis::Statistic::tdev ? " (" + unit + "·s)" : "";
      auto stat_before = stat == analysis::Statistic::oadev ? allan_raw : allan_of(run.raw, run.tau0_s, stat);
      auto stat_after = stat == analysis::Statistic::oadev ? allan_comp : allan_of(run.comp, run.tau0_s, stat);
      auto cb = curve_of("before" + suffix + unit_note, stat_before);
      auto ca = curve_of("after" + suffix + unit_note, stat_after);
      if (i > 0) cb.lower.clear(), cb.upper.clear(), ca.lower.clear(), ca.upper.clear();  // one band pair
      if (stats.size() == 1) cb.label = "before compensation", ca.label = "after compensation";
      dv.curves.push_back(cb);
      dv.curves.push_back(ca);
    }
    if (std::find(stats.begin(), stats.end(), analysis::Statistic::oadev) != stats.end())
      add_slope_lines(dv, allan_comp, "after");
    add_figure(figures, a, [&](const report::FigureLayout& l) { return report::deviation_figure(dv, l); });
    a.tables.push_back(noise_table(allan_raw, allan_comp, unit));
    {
      const bool dph = core::rate_unit_from_name(unit) == core::RateUnit::deg_per_h;
      const auto& n = allan_comp.noise.angle_random_walk_u_rts;
      if (n.found) measured["arw_after"] = {n.value * (dph ? 1.0 / 60.0 : 1.0), dph ? "°/√h" : unit + "·√s"};
      const auto& b = allan_comp.noise.bias_instability_u;
      if (b.found) measured["bias_instability_after"] = {b.value, unit};
    }
    {
      // N and B in the headline too (they are what a datasheet quotes).
      const auto& nt = a.tables.back();
      for (const auto& r : nt.rows)
        if (r.size() == 5 && (r[0].rfind("N,", 0) == 0 || r[0].rfind("B,", 0) == 0))
          headline.rows.push_back({r[0], r[1], r[2], "", r[3]});
    }
    if (auto nf = noise_fit_table(run.raw, run.comp, run.tau0_s, unit); !nf.rows.empty()) a.tables.push_back(nf);

    report::Table at;
    at.caption = "Overlapping Allan deviation (NIST SP 1065 eq. (10))";
    at.header = {"τ (s)", "before (" + unit + ")", "after (" + unit + ")", "after, 68.3 % interval (" + unit + ")",
                 "terms"};
    const auto& dr = allan_raw.dev;
    const auto& dc = allan_comp.dev;
    for (std::size_t i = 0; i < dr.tau_s.size() && i < dc.tau_s.size(); ++i)
      at.rows.push_back({sig(dc.tau_s[i]), sig(dr.deviation[i]), sig(dc.deviation[i]),
                         i < allan_comp.ci.ci_low.size()
                             ? sig(allan_comp.ci.ci_low[i]) + " … " + sig(allan_comp.ci.ci_high[i])
                             : "",
                         std::to_string(dc.n_terms[i])});
    at.note = "Octave τ. Intervals: χ² with the equivalent degrees of freedom of Greenhall and Riley (2003) for the "
              "noise type identified at each τ (lag-1 autocorrelation), as Stable32 computes them.";
    a.tables.push_back(at);
    sections.push_back(std::move(s));

    if (!comparison.empty()) {
      report::Section c;
      c.heading = sensor_model ? "Die sensor against case sensor against ideal"
                               : "Sensorless against case sensor against ideal";
      c.paragraphs.push_back(
          std::string("The run compensated from three temperatures: ") +
          (sensor_model ? "the die sensor the model was calibrated against (" + axis.sensor_col + "), "
                        : std::string("T̂ from the resonance frequency (sensorless), ")) +
          "the case sensor (which lags the resonator and misses its self-heating), and the truth where "
          "the run carries it (a simulated run). " +
          (req.case_bias_coefficients.empty()
               ? "The case sensor drives the model's own bias polynomial."
               : "The case sensor drives a bias polynomial fitted against the case sensor over the same plateaus.") +
          (run.has_ideal ? " Ideal: " + run.ideal_label.substr(7, run.ideal_label.size() - 8) + "." : std::string()));
      report::ComparisonFigureInput cf;
      cf.curves = comparison;
      cf.reference = run.has_ideal ? static_cast<int>(comparison.size()) - 1 : -1;
      cf.tau_s = tau_s;
      cf.rate_unit = unit;
      add_figure(figures, c, [&](const report::FigureLayout& l) { return report::comparison_figure(cf, l); });
      sections.push_back(std::move(a));
      sections.push_back(std::move(c));
    } else {
      sections.push_back(std::move(a));
    }
  }

  {
    report::Section m;
    m.heading = "Model JSON";
    m.preformatted = io::model_to_json(model);
    sections.push_back(std::move(m));
  }
  if (!headline.rows.empty()) {
    report::Section top;
    top.heading = "Summary";
    top.tables.push_back(headline);
    sections.insert(sections.begin(), std::move(top));
  }
  if (!limits.empty()) {
    report::Section v;
    v.heading = "Verdict against limits";
    for (const auto& l : limits) {
      const auto it = measured.find(l.quantity);
      const auto verdict = it == measured.end() ? report::judge(l, std::nullopt, "")
                                                : report::judge(l, it->second.first, it->second.second);
      v.verdicts.push_back(verdict);
      const bool fail = verdict.status == report::Verdict::Status::fail;
      summary.limits_failed += fail;
      summary.verdicts.push_back(std::string(report::status_word(verdict.status)) + " " + verdict.line);
    }
    const std::size_t failed = summary.limits_failed;
    v.paragraphs.push_back(fmt::format("{} of {} limits met{} (limits: {}).",
                                       std::count_if(v.verdicts.begin(), v.verdicts.end(),
                                                     [](const auto& x) { return x.status == report::Verdict::Status::pass; }),
                                       limits.size(), failed ? fmt::format(", {} failed", failed) : "",
                                       req.limits_path));
    sections.insert(sections.begin(), std::move(v));
  }
  html.sections = std::move(sections);
  html.facts = provenance_facts(model);
  html.facts.emplace_back("report by", std::string("resotherm ") + resotherm::version);
  auto file_link = [&](const char* label, const std::string& path) {
    if (!path.empty()) html.files.push_back({label, path, href_beside(out_dir, path)});
  };
  file_link("model", req.model_path);
  file_link("chamber log", req.chamber_path);
  file_link("run", req.run_path);
  html.subtitle = "Model " + (req.model_path.empty() ? std::string("from calibrate") : req.model_path) + (req.chamber_path.empty() ? "" : ", chamber log " + req.chamber_path) +
                  (req.run_path.empty() ? "" : ", run " + req.run_path);

  io::StagingDirectory staging(out_dir, "index.html");
  report::render_figures(figures, staging.dir());
  report::write_html_report(html, staging.dir());
  staging.commit({req.model_path, req.chamber_path, req.run_path, req.limits_path});
  summary.index = out_dir / "index.html";
  summary.rate_unit = unit;
  summary.figures = figures.size() / 2;  // each drawn wide and narrow
  return summary;
}

namespace {

ReportRequest calibration_report_request(const CalibrateRun& run, const CalibrationFiles& files) {
  const CalibrateArgs& a = run.args;
  ReportRequest req;
  req.model = run.model;
  req.model_path = files.model_out == "-" ? "" : files.model_out;
  if (!run.points_table && std::filesystem::is_regular_file(a.input)) req.chamber_path = a.input;
  req.delimiter = a.delimiter;
  req.columns.time = a.time_col;
  req.columns.freq = a.freq_col;
  req.columns.rate = a.rate_col;
  req.columns.chamber_temp = a.temp_col;
  req.title = "resotherm calibration report";
  req.commands = {!files.command.empty() ? files.command
                                         : "resotherm calibrate --input " + text::shell_word(a.input) + " --out " +
                                               text::shell_word(files.model_out) + " --report " + text::shell_word(files.report_dir)};
  req.progress = files.progress;
  return req;
}

}  // namespace

CalibrationWritten calibrate_to_files(const CalibrateArgs& args, const CalibrationFiles& files) {
  io::check_output_not_input(files.model_out, {args.input});
  const fs::path dir = files.report_dir;
  if (!dir.empty()) io::check_output_folder(dir);  // before the model is written
  CalibrationWritten w{run_calibration(args), std::nullopt, {}, {}};
  io::write_model(files.model_out, w.run.model);
  if (!dir.empty()) w.report = write_report(calibration_report_request(w.run, files), dir);
  w.summary = calibration_summary(w.run) +
              fmt::format("Model written to {}\n", files.model_out == "-" ? "stdout" : files.model_out);
  if (w.report) w.summary += fmt::format("Report written to {}\n", w.report->index.string());
  w.warnings = calibration_warnings(w.run);
  return w;
}

std::string report_summary_text(const ReportSummary& s) {
  std::string out = fmt::format("report: {} ({} figures", s.index.string(), s.figures);
  if (s.run_samples)
    out += fmt::format("; run of {} samples, bias stability at τ = {:g} s: {:.4g} → {:.4g} {}", s.run_samples, s.tau_s,
                       s.stability_before, s.stability_after, s.rate_unit);
  out += ")\n";
  for (const auto& v : s.verdicts) out += "limits: " + v + "\n";
  return out;
}

}  // namespace resotherm::workflow
