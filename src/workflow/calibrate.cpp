#include "resotherm/workflow/calibrate.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <optional>

#include "resotherm/analysis/bias_stability.hpp"
#include "resotherm/core/rate_unit.hpp"
#include "resotherm/io/column_scan.hpp"
#include "resotherm/io/column_table.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/file_digest.hpp"
#include "resotherm/io/model_json.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/model/rate_unit_label.hpp"
#include "resotherm/version.hpp"
#include "resotherm/calib/log_units.hpp"
#include "resotherm/calib/outlier_rejection.hpp"
#include "resotherm/workflow/column_names.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {

namespace {

// --rate-unit, else the unit the (first) rate column's name ends in, else
// that column's unit described.
model::RateUnitLabel model_rate_unit_of(const CalibrateArgs& args, const std::string& first_rate_col) {
  if (args.rate_unit != core::RateUnit::unknown) return {args.rate_unit, {}};
  if (const core::RateUnit u = core::rate_unit_of_column(first_rate_col); u != core::RateUnit::unknown) return {u, {}};
  return {core::RateUnit::unknown, fmt::format("unit of column '{}'", first_rate_col)};
}

void note_repeated_times(CalibrateRun& run, const io::ColumnTable& table, const std::string& time_col) {
  if (table.repeated_times == 0) return;
  run.notes.push_back(fmt::format("{} of {} rows dropped: their '{}' repeats the row before's (a clock's resolution; "
                                  "the first at line {})",
                                  table.repeated_times, table.rows() + table.repeated_times, time_col,
                                  table.first_repeated_line));
}


std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// The chamber log in the provenance: the file read (a ULog's), with its
// SHA-256 when it is a regular file, or the record's source.
void record_input(model::Provenance& p, const CalibrationSource& source) {
  p.input = source.input;
  p.input_sha256 = source.input_sha256;
}

// The thermometer's and the bias fit's figures as the model records them
// (the order scores differ by method and are added by the caller).
void set_thermometer(model::ThermometerModel& m, const calib::ThermometerFit& t) {
  m.k_hz_per_c = t.k_hz_per_c;
  m.f0_hz = t.f0_hz;
  m.k_std_error_hz_per_c = t.k_std_error;
  m.f0_std_error_hz = t.f0_std_error;
  m.max_residual_hz = t.max_residual_hz;
  m.nonlinearity = t.nonlinearity;
  m.residual_sd_hz = t.residual_sd_hz;
  m.r_squared = t.r_squared;
}

void set_bias(model::BiasModel& m, const calib::BiasFit& b) {
  m.coefficients = b.coefficients;
  m.std_errors = b.std_errors;
  m.order = b.order;
  m.order_forced = b.forced;
  m.order_criterion = b.criterion;
  m.max_residual = b.max_residual;
  m.residual_sd = b.residual_sd;
  m.r_squared = b.r_squared;
}

model::PlateauRecord plateau_record(const calib::Plateau& p) {
  model::PlateauRecord r;
  r.used = p.used;
  r.settled = p.settled;
  r.hold_start_s = p.hold_start_s;
  r.hold_end_s = p.hold_end_s;
  r.chamber_temp_c = p.chamber_temp_c;
  r.chamber_temp_sd_c = p.chamber_temp_sd_c;
  r.freq_hz = p.freq_hz;
  r.freq_sd_hz = p.freq_sd_hz;
  r.rate = p.rate;
  r.rate_sd = p.rate_sd;
  r.samples = p.samples;
  if (p.used) {
    r.tail_start_s = p.start_s;
    r.tail_end_s = p.end_s;
    r.temp_rate_c_per_min = p.max_temp_rate_c_per_min;
  }
  r.note = p.note;
  return r;
}

model::GyroModel make_model(const CalibrateRun& run) {
  const calib::Calibration& c = run.calibration;
  model::GyroModel m;
  model::AxisModel& a = m.axes.emplace_back();
  a.name = a.rate_col = run.args.rate_col;
  a.freq_col = run.args.freq_col;
  const calib::ThermometerFit& t = c.thermometer;
  a.thermometer.kind = model::ThermometerKind::frequency;
  set_thermometer(a.thermometer, t);
  const calib::BiasFit& b = c.bias;
  set_bias(a.bias, b);
  for (const auto& s : b.scores) a.bias.order_scores.push_back({s.order, s.score, s.residual_sd});
  a.range.freq_min_hz = c.freq_min_hz;
  a.range.freq_max_hz = c.freq_max_hz;
  a.range.temp_hat_min_c = c.temp_hat_min_c;
  a.range.temp_hat_max_c = c.temp_hat_max_c;
  a.range.widening = run.points_table ? "none (a points table carries no scatter)"
                                      : "each end widened by 3 SD of that plateau's frequency";
  for (std::size_t i = 0; i < run.points.size(); ++i)
    a.points.push_back({run.points[i].temp_c, run.points[i].freq_hz, run.points[i].rate, b.temp_hat_c[i],
                        t.residuals_hz[i], b.residuals[i]});
  m.units.rate = model_rate_unit_of(run.args, run.args.rate_col);
  m.method = run.points_table ? "points" : "plateaus";
  model::Provenance& p = m.provenance;
  p.unit_id = run.args.unit_id;
  p.date = utc_now_iso8601();
  p.resotherm_version = resotherm::version;
  record_input(p, run.source);
  p.rows = run.rows;
  p.mode = run.points_table ? "points table" : "time series";
  p.columns = {{"time", run.points_table ? "" : run.args.time_col},
               {"freq", run.args.freq_col},
               {"rate", run.args.rate_col},
               {"temp", run.args.temp_col}};
  p.options = {{"bias_order", run.args.bias_order == 0 ? "auto" : std::to_string(run.args.bias_order)}};
  p.options.insert(p.options.end(), run.source.notes.begin(), run.source.notes.end());
  if (!run.points_table) {
    const calib::PlateauOptions& o = run.args.plateau;
    p.options.emplace_back("outliers", fmt::format("{}: rows {} (rate {}, frequency {}, temperature {})",
                                                   run.args.rate_col, run.outliers.rows, run.outliers.rate,
                                                   run.outliers.freq, run.outliers.temperature));
    p.options.emplace_back("window_s", io::format_number(o.window_s));
    p.options.emplace_back("settle_rate_c_per_min", io::format_number(o.max_temp_rate_c_per_min));
    p.options.emplace_back("min_settled_s", io::format_number(o.min_settled_s));
    model::PlateauSummary& ps = m.plateaus.emplace();
    ps.window_s = o.window_s;
    ps.max_chamber_rate_c_per_min = o.max_chamber_rate_c_per_min;
    ps.max_temp_rate_c_per_min = o.max_temp_rate_c_per_min;
    ps.min_settled_s = o.min_settled_s;
    ps.tail_fraction = o.tail_fraction;
    ps.k_rough_hz_per_c = run.plateaus.k_rough_hz_per_c;
    ps.warning = run.plateaus.warning;
    for (const auto& h : run.plateaus.holds) ps.holds.push_back(plateau_record(h));
  }
  return m;
}


// The whole-log calibrations as the typed model (one axis per rate column).
model::GyroModel make_series_model(const CalibrateRun& run, const std::vector<std::string>& rate_cols,
                                   const std::vector<std::string>& freq_cols, const model::RateUnitLabel& rate_unit) {
  model::GyroModel m;
  for (std::size_t i = 0; i < run.axes.size(); ++i) {
    const calib::AxisCalibration& c = run.axes[i];
    model::AxisModel& a = m.axes.emplace_back();
    a.name = a.rate_col = rate_cols[i];
    if (c.kind != core::ThermometerKind::sensor) a.freq_col = freq_cols[freq_cols.size() == 1 ? 0 : i];
    a.sensor_col = run.args.sensor_col;
    a.thermometer.kind = c.kind;
    if (c.kind == core::ThermometerKind::frequency) {
      const calib::ThermometerFit& t = c.thermometer;
      set_thermometer(a.thermometer, t);
      if (c.has_lag) a.thermometer.lag_time_constants_s = {c.lag_tau1_s, c.lag_tau2_s};
    }
    a.thermometer.freq_ref_hz = c.freq_ref_hz;
    const calib::BiasFit& b = c.bias;
    set_bias(a.bias, b);
    a.bias.covariance = c.bias_covariance;
    for (const auto& sc : b.scores) a.bias.order_scores.push_back({sc.order, sc.p_value, sc.residual_sd});
    if (c.rate_term) a.bias.rate_term = model::RateTerm{c.rate_coefficient, c.filter_tau_s};
    if (!c.scale_factor_ppm.empty()) a.scale_factor = model::ScaleFactorModel{c.scale_factor_ppm, c.scale_factor_std_error_ppm};
    if (c.kind != core::ThermometerKind::sensor) {
      a.range.freq_min_hz = c.freq_min_hz;
      a.range.freq_max_hz = c.freq_max_hz;
    }
    if (c.kind != core::ThermometerKind::none) {
      a.range.temp_hat_min_c = c.x_min;
      a.range.temp_hat_max_c = c.x_max;
    }
    a.range.widening = "none (the extremes of the log)";
    for (const auto& p : c.points.empty() ? run.points : c.points) a.points.push_back({p.temp_c, p.freq_hz, p.rate});
  }
  m.units.rate = rate_unit;
  if (run.args.temp_unit == "K") m.units.temperature = "°C (read as K)";
  m.method = run.axes.front().method == calib::Method::plateaus ? "plateaus" : "ramp";
  model::Provenance& p = m.provenance;
  p.unit_id = run.args.unit_id;
  p.date = utc_now_iso8601();
  p.resotherm_version = resotherm::version;
  record_input(p, run.source);
  p.rows = run.rows;
  p.mode = "time series";
  p.columns = {{"time", run.args.time_col}, {"freq", run.args.freq_col}, {"rate", run.args.rate_col},
               {"temp", run.args.temp_col}, {"sensor", run.args.sensor_col}, {"ref_rate", run.args.ref_rate_col}};
  p.options = {{"bias_order", run.args.bias_order == 0 ? "auto" : std::to_string(run.args.bias_order)},
               {"method", run.args.method},
               {"no_reference", run.args.no_reference ? "true" : "false"},
               {"strict", run.args.strict ? "true" : "false"},
               {"filter_tau_s", run.args.series.filter_tau_s > 0 ? io::format_number(run.args.series.filter_tau_s) : "auto"},
               {"bins", std::to_string(run.args.series.bins)},
               {"time_unit", run.args.time_unit},
               {"freq_unit", run.args.freq_unit},
               {"temp_unit", run.args.temp_unit},
               {"rate_unit", std::string(core::suffix(run.args.rate_unit))}};
  p.options.insert(p.options.end(), run.source.notes.begin(), run.source.notes.end());
  // The robust rule and what it left out, per axis (rows flagged in any column).
  const calib::OutlierOptions& oo = run.args.series.outliers;
  p.options.emplace_back("outlier_rule", fmt::format("running median of {} samples; |deviation| >= {:g} MAD-sigma and "
                                                     "an octave above the noise's tail; refused above {:g} %",
                                                     oo.window, oo.threshold, 100 * oo.max_fraction));
  std::string counts;
  for (std::size_t i = 0; i < run.axes.size(); ++i) {
    const calib::OutlierCounts& c = run.axes[i].outliers;
    counts += fmt::format("{}{}: rows {} (rate {}, frequency {}, temperature {})", i ? "; " : "", rate_cols[i], c.rows,
                          c.rate, c.freq, c.temperature);
  }
  p.options.emplace_back("outliers", counts);
  return m;
}

// The log's rate (minus the table's, with a rate table) compensated by the
// run's model, and its bias stability at τ = 10 s: what the model leaves of
// the thermal bias over the calibration itself. Columns in s, Hz, °C.
void measure_stability_after(CalibrateRun& run, std::span<const double> time_s, std::span<const double> freq_hz,
                             std::span<const double> sensor_c, std::span<const double> rate,
                             std::span<const double> ref_rate = {}) {
  if (rate.size() < 2) return;
  // The samples the fit left out are glitches, not thermal bias: each column
  // cleaned by the same robust rule before the compensation (a 1e80 Hz word
  // would give 1e159 °/h through q(T̂), and the rate term's causal filter
  // would smear it over thousands of samples). Only when the fit found some
  // (a clean log pays no second scan), and a column copied only when the
  // rule flags something in it.
  bool any_flagged = run.outliers.rows > 0;
  for (const auto& a : run.axes) any_flagged = any_flagged || a.outliers.rows > 0;
  std::vector<std::vector<double>> cleaned;
  cleaned.reserve(4);
  const auto clean = [&](std::span<const double> column) -> std::span<const double> {
    if (column.empty() || !any_flagged || !run.args.series.outliers.enabled) return column;
    const calib::OutlierScan sc = calib::scan_outliers(column, run.args.series.outliers, time_s);
    if (sc.count() == 0) return column;
    cleaned.emplace_back(column.begin(), column.end());
    calib::interpolate_flagged(cleaned.back(), sc.flagged);
    return cleaned.back();
  };
  freq_hz = clean(freq_hz);
  sensor_c = clean(sensor_c);
  rate = clean(rate);
  ref_rate = clean(ref_rate);
  std::vector<double> out(rate.size());
  calib::compensate_series(io::to_core<double, 8>(run.model.axis()), time_s, freq_hz, sensor_c, rate, out);
  for (std::size_t i = 0; i < ref_rate.size(); ++i) out[i] -= ref_rate[i];
  const double tau0_s = (time_s.back() - time_s.front()) / static_cast<double>(time_s.size() - 1);
  try {
    const analysis::BiasStability b = analysis::bias_stability(out, tau0_s);
    run.stability_after = b.stability;
    run.stability_tau_s = b.tau_s;
  } catch (const io::DataError&) {  // fewer than two windows: unknown
  }
}

// A model whose standard errors cannot be computed (as many points as
// coefficients: a two-point table) is refused, never written: compensate,
// export and the bindings refuse its NaN.
void refuse_unknown_std_errors(const calib::Calibration& c, std::size_t points, const std::string& path) {
  const calib::ThermometerFit& t = c.thermometer;
  if (!std::isfinite(t.k_std_error) || !std::isfinite(t.f0_std_error))
    throw io::DataError(fmt::format("{}: {} points leave the thermometer f = k·T + f0 no residual degree of freedom: "
                                    "its standard errors cannot be computed; give at least 3 points",
                                    path, points));
  for (double e : c.bias.std_errors)
    if (!std::isfinite(e))
      throw io::DataError(fmt::format("{}: {} points for a bias of order {} ({} coefficients) leave no residual "
                                      "degree of freedom: its standard errors cannot be computed; give more points "
                                      "or a lower --bias-order",
                                      path, points, c.bias.order, c.bias.coefficients.size()));
}
// A table of pre-averaged points for a sensor thermometer or several axes
// (CalibrationLayout::point_series): one row per temperature, the sensor (or
// chamber) temperature, the frequency (not for a sensor) and each rate column.
void run_point_series(CalibrateRun& run, io::ColumnTable& table, const CalibrationColumns& cols,
                      const model::RateUnitLabel& rate_unit) {
  const CalibrateArgs& a = run.args;
  const bool sensor = !a.sensor_col.empty();
  const std::vector<std::string>& rate_cols = cols.rate;
  const std::vector<std::string>& freq_cols = cols.freq;
  const std::size_t first_rate = sensor ? 1 : 1 + freq_cols.size();
  run.rows = table.rows();
  calib::convert(table.values[0], *calib::temp_unit(a.temp_unit));
  if (!sensor)
    for (std::size_t i = 0; i < freq_cols.size(); ++i) calib::convert(table.values[1 + i], *calib::freq_unit(a.freq_unit));
  calib::SeriesOptions o = a.series;
  o.bias_order = a.bias_order;
  for (std::size_t i = 0; i < rate_cols.size(); ++i) {
    std::vector<calib::CalibrationPoint> pts;
    const auto& f = sensor ? table.values[0] : table.values[1 + (freq_cols.size() == 1 ? 0 : i)];
    for (std::size_t k = 0; k < table.rows(); ++k)
      pts.push_back({table.values[0][k], sensor ? 0.0 : f[k], table.values[first_rate + i][k], 0.0});
    calib::AxisCalibration c = calib::calibrate_points(pts, sensor ? core::ThermometerKind::sensor
                                                                     : core::ThermometerKind::frequency, o);
    const std::string axis = rate_cols.size() > 1 ? fmt::format("axis {}: ", rate_cols[i]) : "";
    if (!c.ok()) throw io::DataError(fmt::format("{}: {}{}", run.source.shown, axis, c.message));
    if (i == 0) run.points = pts;
    c.points = std::move(pts);
    run.axes.push_back(std::move(c));
  }
  run.model = make_series_model(run, rate_cols, freq_cols, rate_unit);
  run.model.method = "points";
  run.model.provenance.mode = "points table";
  run.model.provenance.columns.front().second = "";  // no time column
  for (auto& ax : run.model.axes) ax.range.widening = "none (a points table carries no scatter)";
}

// The whole-log path (CalibrationLayout::series): every rate column
// calibrated over the whole log.
void run_series(CalibrateRun& run, io::ColumnTable& table, const CalibrationColumns& cols,
                const model::RateUnitLabel& rate_unit) {
  const CalibrateArgs& a = run.args;
  const std::vector<std::string>& rate_cols = cols.rate;
  const std::vector<std::string>& freq_cols = cols.freq;
  const bool sensor = !a.sensor_col.empty();
  const bool freq_kind = !sensor && !a.no_reference;
  const std::size_t first_freq = freq_kind || sensor ? 2 : 1;
  const std::size_t first_rate = sensor ? first_freq : first_freq + freq_cols.size();
  note_repeated_times(run, table, a.time_col);
  run.rows = table.rows();
  calib::convert(table.values[0], *calib::time_unit(a.time_unit));
  if (freq_kind || sensor) calib::convert(table.values[1], *calib::temp_unit(a.temp_unit));
  if (!sensor)
    for (std::size_t i = 0; i < freq_cols.size(); ++i) calib::convert(table.values[first_freq + i], *calib::freq_unit(a.freq_unit));
  calib::SeriesOptions o = a.series;
  o.method = a.method == "ramp" ? calib::Method::ramp : a.method == "plateaus" ? calib::Method::plateaus
                                                                               : calib::Method::automatic;
  o.thermometer = sensor ? core::ThermometerKind::sensor
                  : a.no_reference ? core::ThermometerKind::none
                                   : core::ThermometerKind::frequency;
  o.bias_order = a.bias_order;
  o.strict = a.strict;
  o.plateau = a.plateau;
  for (std::size_t i = 0; i < rate_cols.size(); ++i) {
    calib::SeriesInput in;
    in.time_s = table.values[0];
    if (freq_kind) in.chamber_temp_c = table.values[1];
    if (sensor) in.sensor_temp_c = table.values[1];
    if (!sensor) in.freq_hz = table.values[first_freq + (freq_cols.size() == 1 ? 0 : i)];
    in.rate = table.values[first_rate + i];
    if (!a.ref_rate_col.empty()) in.ref_rate = table.values.back();
    calib::AxisCalibration c = calib::calibrate_series(in, o);
    const std::string axis = rate_cols.size() > 1 ? fmt::format("axis {}: ", rate_cols[i]) : "";
    if (!c.ok()) throw io::DataError(fmt::format("{}: {}{}", run.source.shown, axis, c.message));
    for (const auto& w : c.warnings) run.warnings.push_back(axis + w);
    run.axes.push_back(std::move(c));
  }
  run.model = make_series_model(run, rate_cols, freq_cols, rate_unit);
  measure_stability_after(run, table.values[0], sensor ? std::span<const double>{} : table.values[first_freq],
                          sensor ? table.values[1] : std::span<const double>{}, table.values[first_rate],
                          a.ref_rate_col.empty() ? std::span<const double>{} : table.values.back());
}

// The points table of one axis (CalibrationLayout::points): temperature,
// frequency, rate; the thermometer f = k·T + f0 and the bias.
void run_points(CalibrateRun& run, const io::ColumnTable& table) {
  run.rows = table.rows();
  for (std::size_t i = 0; i < table.rows(); ++i)
    run.points.push_back({table.values[0][i], table.values[1][i], table.values[2][i], 0.0});
  calib::CalibrationOptions options;
  options.bias_order = run.args.bias_order;
  options.range_widening_sd = 0.0;
  run.calibration = calib::calibrate(run.points, options);
  if (!run.calibration.ok()) throw io::DataError(fmt::format("{}: {}", run.source.shown, run.calibration.message));
  refuse_unknown_std_errors(run.calibration, run.points.size(), run.source.shown);
  run.model = make_model(run);
}

// Glitches (calib/outlier_rejection.hpp) interpolated before the plateau
// detection: one full-scale word moves a plateau's mean, a dropout to 0 Hz
// breaks a settled stretch. Returns temperature, frequency, rate cleaned.
std::vector<std::vector<double>> cleaned_for_plateaus(CalibrateRun& run, const io::ColumnTable& table) {
  const CalibrateArgs& args = run.args;
  std::vector<std::vector<double>> clean;
  std::vector<char> flagged_row(table.rows(), 0);
  for (std::size_t c = 1; c <= 3; ++c) {
    const calib::OutlierScan sc = calib::scan_outliers(table.values[c], args.series.outliers, table.values[0]);
    (c == 1 ? run.outliers.temperature : c == 2 ? run.outliers.freq : run.outliers.rate) += sc.count();
    for (std::size_t i = 0; i < table.rows(); ++i) flagged_row[i] |= sc.flagged[i];
    clean.emplace_back(table.values[c].begin(), table.values[c].end());
    calib::interpolate_flagged(clean.back(), sc.flagged);
  }
  run.outliers.rows = static_cast<std::size_t>(std::count(flagged_row.begin(), flagged_row.end(), 1));
  if (static_cast<double>(run.outliers.rows) > args.series.outliers.max_fraction * static_cast<double>(table.rows()))
    throw io::DataError(fmt::format("{}: {} of {} rows hold outliers (rate {}, frequency {}, temperature {}): more "
                                    "than {:g} % is not a log with a few glitches",
                                    run.source.shown, run.outliers.rows, table.rows(), run.outliers.rate,
                                    run.outliers.freq, run.outliers.temperature,
                                    100 * args.series.outliers.max_fraction));
  return clean;
}

// Settled plateaus at distinct temperatures.
std::size_t distinct_settled(const CalibrateRun& run) {
  std::vector<double> temps;
  if (run.plateaus.ok())
    for (const auto& p : run.plateaus.holds)
      if (p.used && p.settled) temps.push_back(p.chamber_temp_c);
  std::sort(temps.begin(), temps.end());
  std::size_t settled = 0;
  for (std::size_t i = 0; i < temps.size(); ++i)
    if (i == 0 || temps[i] - temps[i - 1] >= run.args.plateau.distinct_temp_c) ++settled;
  return settled;
}

// Method auto with fewer settled plateaus than a model from plateaus needs:
// the whole log by the ramp method; when that fails too, why for both
// (plateaus first, as the plateau path always said).
void run_ramp_fallback(CalibrateRun& run, const io::ColumnTable& table, std::size_t settled,
                       const model::RateUnitLabel& model_rate_unit) {
  const CalibrateArgs& args = run.args;
  calib::SeriesOptions o = args.series;
  calib::SeriesInput in{table.values[0], table.values[1], {}, table.values[2], table.values[3], {}};
  o.method = calib::Method::ramp;
  o.bias_order = args.bias_order;
  o.strict = args.strict;
  calib::AxisCalibration c = calib::calibrate_series(in, o);
  if (!c.ok()) {
    std::string plateau_why = run.plateaus.message;
    if (run.plateaus.ok()) {
      calib::CalibrationOptions options;
      options.bias_order = args.bias_order;
      plateau_why = calib::calibrate(calib::calibration_points(run.plateaus), options).message;
      if (plateau_why.empty())
        plateau_why = fmt::format("only {} settled plateaus at distinct temperatures (a model from plateaus needs {})",
                                  settled, args.series.min_plateaus_for_auto);
    }
    throw io::DataError(
        fmt::format("{}: {}; the whole log by the ramp method: {}", run.source.shown, plateau_why, c.message));
  }
  c.method_reason = fmt::format("{} settled plateaus at distinct temperatures (fewer than {}): the whole log, "
                                "binned in T̂",
                                settled, args.series.min_plateaus_for_auto);
  if (!run.plateaus.warning.empty())
    run.warnings.push_back(
        fmt::format("{}; so the whole log was calibrated by the ramp method instead", run.plateaus.warning));
  for (const auto& w : c.warnings) run.warnings.push_back(w);
  run.axes.push_back(std::move(c));
  const std::vector<std::string> rate_cols{args.rate_col}, freq_cols{args.freq_col};
  run.model = make_series_model(run, rate_cols, freq_cols, model_rate_unit);
}

// A time series of one axis (CalibrationLayout::plateaus): plateaus detected
// and averaged, or (method auto, too few) the whole log by the ramp method.
void run_plateaus(CalibrateRun& run, const io::ColumnTable& table, const model::RateUnitLabel& model_rate_unit) {
  const CalibrateArgs& args = run.args;
  note_repeated_times(run, table, args.time_col);
  run.rows = table.rows();
  const std::vector<std::vector<double>> clean = cleaned_for_plateaus(run, table);
  calib::ChamberSeries series{table.values[0], clean[0], clean[1], clean[2]};
  run.plateaus = calib::detect_plateaus(series, args.plateau);
  // Method auto: plateaus when at least 3 settled plateaus at distinct
  // temperatures; otherwise the whole log (ramp method).
  const std::size_t settled = distinct_settled(run);
  if (args.method == "auto" && settled < args.series.min_plateaus_for_auto) {
    run_ramp_fallback(run, table, settled, model_rate_unit);
  } else {
    if (!run.plateaus.ok()) throw io::DataError(fmt::format("{}: {}", run.source.shown, run.plateaus.message));
    run.points = calib::calibration_points(run.plateaus);
    calib::CalibrationOptions options;
    options.bias_order = args.bias_order;
    run.calibration = calib::calibrate(run.points, options);
    if (!run.calibration.ok()) throw io::DataError(fmt::format("{}: {}", run.source.shown, run.calibration.message));
    refuse_unknown_std_errors(run.calibration, run.points.size(), run.source.shown);
    run.model = make_model(run);
  }
  measure_stability_after(run, table.values[0], table.values[2], {}, table.values[3]);
}

}  // namespace

std::string rate_unit_from_column(const std::string& column) {
  return std::string(core::symbol(core::rate_unit_of_column(column)));
}

core::RateUnit rate_unit_option(std::string_view text) {
  const core::RateUnit u = core::rate_unit_from_name(text);
  if (u == core::RateUnit::unknown && !text.empty())
    throw RequestError(fmt::format("--rate-unit: expected deg/h, deg/s, mdeg/s or rad/s (or dph, dps, mdps, radps), "
                                   "got '{}'", text));
  return u;
}

CalibrateRun calibrate_log(CalibrationLog log, const CalibrateArgs& args) {
  const CalibrationColumns cols = calibration_columns(args);
  CalibrateRun run;
  run.args = args;
  // One name as named, unquoted (several stay the list, as the provenance records them).
  if (cols.rate.size() == 1) run.args.rate_col = cols.rate.front();
  if (cols.freq.size() == 1) run.args.freq_col = cols.freq.front();
  run.source = std::move(log.source);
  const model::RateUnitLabel model_rate_unit = model_rate_unit_of(args, cols.rate.front());
  switch (log.layout) {
    case CalibrationLayout::point_series:
      run.points_table = true;
      run_point_series(run, log.table, cols, model_rate_unit);
      break;
    case CalibrationLayout::series:
      run_series(run, log.table, cols, model_rate_unit);
      break;
    case CalibrationLayout::points:
      run.points_table = true;
      run_points(run, log.table);
      break;
    case CalibrationLayout::plateaus:
      run_plateaus(run, log.table, model_rate_unit);
      break;
  }
  run.model.provenance.device_id = run.source.device_id;
  return run;
}

CalibrateRun run_calibration(const CalibrateArgs& args) { return calibrate_log(read_calibration_log(args), args); }

}  // namespace resotherm::workflow
