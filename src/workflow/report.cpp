#include "resotherm/workflow/report.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <optional>
#include <type_traits>

#include "resotherm/core/rate_unit.hpp"
#include "resotherm/analysis/allan_deviation.hpp"
#include "resotherm/calib/thermal_lag_fit.hpp"
#include "resotherm/analysis/bias_stability.hpp"
#include "resotherm/analysis/confidence.hpp"
#include "resotherm/analysis/noise_identification.hpp"
#include "resotherm/analysis/noise_parameters.hpp"
#include "resotherm/core/compensator.hpp"
#include "resotherm/core/polynomial.hpp"
#include "resotherm/io/column_table.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/output_file.hpp"
#include "resotherm/io/staging_directory.hpp"
#include "resotherm/io/time_order.hpp"
#include "resotherm/model/rate_unit_label.hpp"
#include "resotherm/report/decimation.hpp"
#include "resotherm/report/gnuplot_figure.hpp"
#include "resotherm/report/unit_report.hpp"
#include "resotherm/report/limits.hpp"
#include "resotherm/text/escape.hpp"
#include "resotherm/version.hpp"
#include "resotherm/workflow/calibrate.hpp"
#include "resotherm/workflow/log_record.hpp"
#include "resotherm/workflow/noise_analysis.hpp"
#include "resotherm/workflow/request_error.hpp"
#include "resotherm/workflow/topic_option.hpp"
#include "resotherm/workflow/ulog_topic.hpp"

namespace resotherm::workflow {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t envelope_buckets = 2000;  // a band 2000 wide is smooth at 1000 px
constexpr std::size_t max_scatter_points = 4000;


std::size_t samples_per_tau(double tau_s, double tau0_s) {
  if (!(tau0_s > 0)) return 1;
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(tau_s / tau0_s)));
}

// Below this chamber rate a ramp log is soaking, not heating or cooling.
constexpr double soak_c_per_min = 0.05;

// The chamber log of one axis, reduced for the calibration figures: the
// frequency against the chamber temperature (through a ramp model's lags),
// and the bias against the model's x as τ-averages (heating and cooling
// apart for a ramp model).
// `log`: the chamber log's ULog topic in memory (null: the CSV file).
report::ChamberCurves chamber_curves(const model::GyroModel& model, const model::AxisModel& axis,
                                     const ReportRequest& req, const LogRecord* log) {
  report::ChamberCurves out;
  const auto kind = axis.thermometer.kind;
  const auto thermometer = io::to_core<double>(axis).thermometer;
  const auto& c = req.columns;
  // Each axis has its own rate (and frequency, sensor) column; the request's names are the defaults.
  const std::string rate_col = axis.rate_col.empty() ? c.rate : axis.rate_col;
  const std::string freq_col = axis.freq_col.empty() ? c.freq : axis.freq_col;
  std::vector<std::string> cols = {c.time, freq_col, rate_col, c.chamber_temp};
  const bool sensor = kind == model::ThermometerKind::sensor;
  if (sensor) cols[1] = axis.sensor_col;  // a sensor model may have no frequency column
  const auto table = log ? select_columns(*log, cols, {.increasing = c.time, .min_rows = 2})
                         : io::read_columns(req.chamber_path, cols, {.increasing = c.time, .min_rows = 2, .delimiter = io::delimiter_option(req.delimiter)});
  out.rows = table.rows();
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
      out.through_lags = true;
    }
    out.thermometer = report::stride_sample(lagged.empty() ? temp : lagged, freq, max_scatter_points);
  }
  // Bias against x: τ-averages, or the rate noise hides the curve.
  const double tau0 = (time.back() - time.front()) / static_cast<double>(time.size() - 1);
  std::vector<double> x(freq.size());
  for (std::size_t i = 0; i < freq.size(); ++i)
    x[i] = sensor ? freq[i]
           : kind == model::ThermometerKind::frequency ? thermometer.temperature_c(freq[i])
                                                       : freq[i] - axis.thermometer.freq_ref_hz;
  const std::size_t m = samples_per_tau(req.tau_s, tau0);
  const auto averaged = report::block_averages(x, rate, m);
  const std::size_t stride = std::max<std::size_t>(1, (averaged.size() + max_scatter_points - 1) / max_scatter_points);
  for (std::size_t i = 0; i < averaged.size(); i += stride) {
    out.bias.x.push_back(averaged.x[i]);
    out.bias.y.push_back(averaged.y[i]);
  }
  if (model.method == "ramp") {
    // Heating or cooling by the chamber's τ-averaged rate, °C/min.
    const auto chamber = report::block_averages(time, temp, m);
    for (std::size_t i = 0; i < averaged.size(); i += stride) {
      const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, chamber.size() - 1);
      const double dt_min = (chamber.x[b] - chamber.x[a]) / 60.0;
      const double r = dt_min > 0 ? (chamber.y[b] - chamber.y[a]) / dt_min : 0.0;
      out.direction.push_back(std::abs(r) < soak_c_per_min ? 0.0 : (r > 0 ? 1.0 : -1.0));
    }
  }
  return out;
}

// ---- the run ---------------------------------------------------------------

struct RunData {
  std::size_t samples = 0;
  double tau0_s = 0.0;
  std::size_t m = 1;  // samples per τ
  std::vector<double> time_s, raw, comp;  // every sample (ADEV, envelopes)
  std::vector<double> case_comp, ideal_comp;  // every sample, when the run has the columns
  report::BlockAverager temp_hat, case_temp, true_temp;  // for the figure only
  bool has_case = false, has_true_temp = false, has_ideal = false;
  report::IdealSource ideal_source = report::IdealSource::model_at_true_temperature;
  unsigned long long out_of_range = 0;
};

// A log in memory read row by row as io::CsvReader reads a file.
struct RecordRows {
  const LogRecord& log;
  std::size_t row = static_cast<std::size_t>(-1);
  const std::string& path() const noexcept { return log.source; }
  std::size_t column(std::string_view name) const { return log.index(name); }
  bool has_column(std::string_view name) const noexcept { return log.has(name); }
  bool next() noexcept { return ++row < log.rows(); }
  double number(std::size_t index) const { return log.number(index, row); }
  [[noreturn]] void fail(std::size_t index, std::string_view what) const { throw log.error(row, log.names[index], what); }
};

template <class Rows>
std::optional<std::size_t> optional_column(const Rows& reader, const std::string& given,
                                           std::initializer_list<const char*> usual) {
  if (!given.empty()) return reader.column(given);  // named by the user: must exist
  for (const char* name : usual)
    if (reader.has_column(name)) return reader.column(name);
  return std::nullopt;
}

// The run's rows (an io::CsvReader, or RecordRows) compensated and kept.
template <class Rows>
RunData read_run_rows(Rows& reader, const model::AxisModel& axis, const ReportRequest& req) {
  constexpr bool file = std::is_same_v<Rows, io::CsvReader>;
  const auto core_model = io::to_core<double>(axis);
  core::Compensator<double> compensate(core_model);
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
  run.ideal_source = ideal_polynomial ? report::IdealSource::true_temperature_polynomial
                     : i_true_bias    ? report::IdealSource::true_bias
                                      : report::IdealSource::model_at_true_temperature;
  const std::vector<double>& case_coeffs =
      req.case_bias_coefficients.empty() ? axis.bias.coefficients : req.case_bias_coefficients;

  std::uint64_t total_bytes = 0;
  if (file && req.run_path != "-") {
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
    if constexpr (file) bytes += reader.line().size() + 1;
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
      e.case_comp = r - core::evaluate_polynomial(case_coeffs.data(), case_coeffs.size(), e.case_temp);
    }
    if (i_true_temp) e.true_temp = reader.number(*i_true_temp);
    if (ideal_polynomial)
      e.ideal_comp = r - core::evaluate_polynomial(req.ideal_bias_coefficients.data(), req.ideal_bias_coefficients.size(), e.true_temp);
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
  if (run.samples < 4) throw io::DataError(fmt::format("{}: a run needs at least 4 rows, found {}", reader.path(), run.samples));
  run.tau0_s = (run.time_s.back() - run.time_s.front()) / static_cast<double>(run.samples - 1);
  run.out_of_range = compensate.out_of_range();
  return run;
}

// `log`: the run's ULog topic in memory (null: the CSV file).
RunData read_run(const model::AxisModel& axis, const ReportRequest& req, const LogRecord* log) {
  if (log) {
    RecordRows rows{*log};
    return read_run_rows(rows, axis, req);
  }
  io::CsvReader reader(req.run_path, {.delimiter = io::delimiter_option(req.delimiter)});
  return read_run_rows(reader, axis, req);
}

// The rate unit for labels: given, else the model's, else from the column name.
std::string rate_unit_for(const ReportRequest& req, const model::GyroModel& model) {
  if (!req.rate_unit.empty()) return req.rate_unit;
  const std::string r = model::symbol(model.units.rate);
  if (!r.empty() && r.rfind("unit of column", 0) != 0) return r;
  const std::string from_column = rate_unit_from_column(req.columns.rate);
  return from_column.empty() ? "rate unit" : from_column;
}

// ---- Allan deviation, its confidence band, the noise parameters -------------

report::AllanCurve allan_of(const std::vector<double>& y, double tau0_s,
                            analysis::Statistic stat = analysis::Statistic::oadev) {
  report::AllanCurve a;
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
  }
  return a;
}

// The noise model fitted to the whole overlapping Allan variance curve of
// the rate before and after compensation (workflow/noise_analysis.hpp: AVLR,
// Jurado et al. 2019); in °/√h, °/h, ... when the unit is known.
report::NoiseFitInput noise_fit_input(const std::vector<double>& raw, const std::vector<double>& comp, double tau0_s,
                                      const model::RateUnitLabel& unit) {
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
  report::NoiseFitInput in;
  if (!before && !after) return in;
  auto record = [](const NoiseAxis& a) {
    report::NoiseFitRecord r{*a.fit, a.minimum, {}};
    for (std::size_t i = 0; i < analysis::noise_term_count; ++i) r.shows[i] = a.shows(analysis::noise_terms[i]);
    return r;
  };
  if (before) in.before = record(*before);
  if (after) in.after = record(*after);
  const NoiseAxis& ref = after ? *after : *before;
  for (std::size_t i = 0; i < analysis::noise_term_count; ++i) {
    const analysis::NoiseTerm term = analysis::noise_terms[i];
    in.factor[i] = customary_factor(ref, term);
    in.unit[i] = in.factor[i] > 0 ? customary_unit(term) : column_unit(ref, term);
  }
  return in;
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

// The statistics of analysis::all_statistics by name, in request order
// (empty: oadev).
std::vector<analysis::Statistic> requested_statistics(const std::vector<std::string>& names) {
  if (names.empty()) return {analysis::Statistic::oadev};
  std::vector<analysis::Statistic> out;
  for (const auto& want : names) {
    const analysis::StatisticInfo* s = analysis::statistic_named(want);
    if (!s)
      throw RequestError(fmt::format("report: unknown statistic '{}' (known: {})", want, analysis::statistic_names(", ")));
    if (std::find(out.begin(), out.end(), s->statistic) == out.end()) out.push_back(s->statistic);
  }
  return out;
}

// What each limit quantity measured in this report: value and unit.
using Measured = std::map<std::string, std::pair<double, std::string>>;

std::vector<io::Limit> checked_limits(const std::string& path) {
  if (path.empty()) return {};
  auto limits = io::read_limits(path);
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

// The run compensated and assessed: what its page shows.
// `log`: the run's ULog topic in memory (null: the CSV file).
report::RunPage run_page(const model::AxisModel& axis, const ReportRequest& req, const std::string& unit,
                         const LogRecord* log) {
  RunData run = read_run(axis, req, log);
  report::RunPage page;
  page.path = log ? log->source : req.run_path;
  page.samples = run.samples;
  page.tau0_s = run.tau0_s;
  page.tau_s = static_cast<double>(run.m) * run.tau0_s;
  page.out_of_range = run.out_of_range;
  page.raw = report::min_max_envelope(run.time_s, run.raw, envelope_buckets);
  page.compensated = report::min_max_envelope(run.time_s, run.comp, envelope_buckets);
  page.raw_averages = report::block_averages(run.time_s, run.raw, run.m);
  page.compensated_averages = report::block_averages(run.time_s, run.comp, run.m);
  page.temp_hat = run.temp_hat.averages();
  if (run.has_case) page.case_temp = run.case_temp.averages();
  if (run.has_true_temp) page.true_temp = run.true_temp.averages();

  const analysis::BiasStabilityOptions stab_opt{.tau_s = req.tau_s};
  page.before = analysis::bias_stability(run.raw, run.tau0_s, stab_opt);
  page.after = analysis::bias_stability(run.comp, run.tau0_s, stab_opt);
  if (run.has_case)
    page.case_sensor = report::Compensation{analysis::bias_stability(run.case_comp, run.tau0_s, stab_opt),
                                            report::block_averages(run.time_s, run.case_comp, run.m)};
  if (run.has_ideal)
    page.ideal = report::Compensation{analysis::bias_stability(run.ideal_comp, run.tau0_s, stab_opt),
                                      report::block_averages(run.time_s, run.ideal_comp, run.m)};
  page.ideal_source = run.ideal_source;
  page.case_polynomial_fitted = !req.case_bias_coefficients.empty();
  // The label's unit, parsed once: °/h puts the noise terms in °, °/√h, ...
  const model::RateUnitLabel typed = model::rate_unit_label(unit);
  page.deg_per_hour = typed.unit == core::RateUnit::deg_per_h;

  page.allan_before = allan_of(run.raw, run.tau0_s);
  page.allan_after = allan_of(run.comp, run.tau0_s);
  for (const auto stat : requested_statistics(req.statistics)) {
    const bool oadev = stat == analysis::Statistic::oadev;
    page.statistics.push_back({stat, oadev ? page.allan_before : allan_of(run.raw, run.tau0_s, stat),
                               oadev ? page.allan_after : allan_of(run.comp, run.tau0_s, stat)});
  }
  page.noise_fit = noise_fit_input(run.raw, run.comp, run.tau0_s, typed);
  return page;
}

// What each limit quantity measured: the model's fit and, with a run, its stability and noise.
Measured measured_values(const model::AxisModel& axis, const std::string& unit, const report::RunPage* run) {
  Measured measured;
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
  if (!run) return measured;
  measured["bias_stability_before"] = {run->before.stability, unit};
  measured["bias_stability_after"] = {run->after.stability, unit};
  if (run->after.stability > 0) measured["stability_improvement"] = {run->before.stability / run->after.stability, "×"};
  measured["out_of_range_fraction"] = {static_cast<double>(run->out_of_range) / static_cast<double>(run->samples), ""};
  if (run->allan_after.noise) {
    const analysis::NoiseParameters& after = *run->allan_after.noise;
    if (after.angle_random_walk_u_rts.found)
      measured["arw_after"] =
          run->deg_per_hour
              ? std::pair{analysis::in_deg_per_hour(after).angle_random_walk_deg_per_rth.value,
                          std::string(analysis::deg_per_hour_unit(analysis::NoiseTerm::angle_random_walk))}
              : std::pair{after.angle_random_walk_u_rts.value, unit + "·√s"};
    if (after.bias_instability_u.found) measured["bias_instability_after"] = {after.bias_instability_u.value, unit};
  }
  return measured;
}

// One verdict per limit, in file order, and the lines the summary prints.
std::vector<report::Verdict> verdicts(const std::vector<io::Limit>& limits, const Measured& measured,
                                      ReportSummary& summary) {
  std::vector<report::Verdict> out;
  for (const auto& l : limits) {
    const auto it = measured.find(l.quantity);
    out.push_back(it == measured.end() ? report::judge(l, std::nullopt, "")
                                       : report::judge(l, it->second.first, it->second.second));
    summary.limits_failed += out.back().status == report::Verdict::Status::fail;
    summary.verdicts.push_back(std::string(report::status_word(out.back().status)) + " " + out.back().line);
  }
  return out;
}

// The chamber log and the run when they are ULogs: their topic in memory.
struct UlogLogs {
  std::optional<LogRecord> chamber, run;
};

// The logs that are ULogs read with req.topic, and the time column
// `timestamp` for both unless given: a DataError for a ULog without a topic
// (topic_needed), a RequestError for a topic with neither a ULog
// (ulog_topic_inputs).
UlogLogs read_ulog_logs(ReportRequest& req) {
  const std::vector<bool> ulog = ulog_topic_inputs({req.chamber_path, req.run_path}, req.topic,
                                                   "--topic is for ULog logs (--chamber or --run FILE.ulg)");
  const bool chamber = ulog[0], run = ulog[1];
  if (!chamber && !run) return {};
  if (!req.time_col_given) req.columns.time = "timestamp";
  UlogLogs logs;
  if (chamber) logs.chamber = read_ulog_topic(req.chamber_path, req.topic, req.columns.time);
  if (run) logs.run = read_ulog_topic(req.run_path, req.topic, req.columns.time);
  return logs;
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

ReportSummary write_report(const ReportRequest& request, const fs::path& out_dir) {
  ReportRequest req = request;
  const UlogLogs logs = read_ulog_logs(req);
  if (!req.model && req.model_path.empty()) throw RequestError("report: --model is required (or --db for a fleet report)");
  if (!req.model && req.chamber_path.empty() && req.run_path.empty())
    throw RequestError("report: give --chamber, --run or both (with --model)");
  if (!(req.tau_s > 0)) throw io::DataError("report: tau must be positive");
  if (out_dir.empty()) throw RequestError("report: --out is an empty folder name");
  io::check_output_folder(out_dir);  // before the work, not when it is staged
  report::UnitPageInput in;
  in.model = req.model ? *req.model : io::read_model(req.model_path);
  const model::AxisModel& axis = in.model.axis();
  in.rate_unit = rate_unit_for(req, in.model);
  // Read before any work: a bad limits file leaves nothing behind.
  const std::vector<io::Limit> limits = checked_limits(req.limits_path);
  (void)requested_statistics(req.statistics);  // an unknown name fails before the work

  in.title = req.title;
  in.generator = std::string("resotherm ") + resotherm::version;
  in.commands = req.commands;
  in.tau_s = req.tau_s;
  if (!req.chamber_path.empty())
    for (const auto& ax : in.model.axes)
      in.chambers.push_back(chamber_curves(in.model, ax, req, logs.chamber ? &*logs.chamber : nullptr));
  if (!req.run_path.empty()) in.run = run_page(axis, req, in.rate_unit, logs.run ? &*logs.run : nullptr);

  ReportSummary summary;
  in.limits_path = req.limits_path;
  in.verdicts = verdicts(limits, measured_values(axis, in.rate_unit, in.run ? &*in.run : nullptr), summary);
  in.model_path = req.model_path;
  // A ULog named with its topic ("log.ulg: topic sensor_gyro:0"), linked to the log.
  in.chamber_path = logs.chamber ? logs.chamber->source : req.chamber_path;
  in.run_path = logs.run ? logs.run->source : req.run_path;
  auto file_link = [&](const char* label, const std::string& text, const std::string& path) {
    if (!path.empty()) in.files.push_back({label, text, href_beside(out_dir, path)});
  };
  file_link("model", req.model_path, req.model_path);
  file_link("chamber log", in.chamber_path, req.chamber_path);
  file_link("run", in.run_path, req.run_path);
  const report::UnitPage page = report::unit_page(in);

  io::StagingDirectory staging(out_dir, "index.html");
  report::render_figures(page.figures, staging.dir());
  report::write_html_report(page.html, staging.dir());
  staging.commit({req.model_path, req.chamber_path, req.run_path, req.limits_path});
  summary.index = out_dir / "index.html";
  summary.rate_unit = in.rate_unit;
  summary.figures = page.figures.size() / 2;  // each drawn wide and narrow
  if (in.run) {
    summary.run_samples = in.run->samples;
    summary.stability_before = in.run->before.stability;
    summary.stability_after = in.run->after.stability;
    summary.tau_s = in.run->after.tau_s;
  }
  return summary;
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
