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
#include "resotherm/version.hpp"
#include "resotherm/calib/log_units.hpp"
#include "resotherm/calib/outlier_rejection.hpp"
#include "resotherm/workflow/column_names.hpp"
#include "resotherm/workflow/request_error.hpp"

namespace resotherm::workflow {

namespace {

// --rate-unit in any spelling core/rate_unit.hpp knows, else the unit the
// (first) rate column's name ends in; empty when neither says.
std::string model_rate_unit_of(const CalibrateArgs& args, const std::string& first_rate_col) {
  if (!args.rate_unit.empty()) return std::string(core::symbol(core::rate_unit_from_name(args.rate_unit)));
  return rate_unit_from_column(first_rate_col);
}

void note_repeated_times(CalibrateRun& run, const io::ColumnTable& table, const std::string& time_col) {
  if (table.repeated_times == 0) return;
  run.notes.push_back(fmt::format("{} of {} rows dropped: their '{}' repeats the row before's (a clock's resolution; "
                                  "the first at line {})",
                                  table.repeated_times, table.rows() + table.repeated_times, time_col,
                                  table.first_repeated_line));
}


// A pre-averaged table holds one row per temperature; more rows than this
// without a time column is far more likely a time series whose time column
// has another name.
constexpr std::size_t max_points_rows = 200;

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// The chamber log in the provenance: the file read, or the ULog it was
// converted from, with its SHA-256 (a regular file only: a pipe or FIFO
// cannot be read a second time).
void record_input(model::Provenance& p, const CalibrateArgs& args) {
  p.input = args.source_log.empty() ? args.input : args.source_log;
  if (std::filesystem::is_regular_file(p.input)) p.input_sha256 = io::sha256_hex_of_file(p.input);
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
  const std::string rate_unit = model_rate_unit_of(run.args, run.args.rate_col);
  m.units.rate = rate_unit.empty() ? "unit of column '" + run.args.rate_col + "'" : rate_unit;
  m.method = run.points_table ? "points" : "plateaus";
  model::Provenance& p = m.provenance;
  p.unit_id = run.args.unit_id;
  p.date = utc_now_iso8601();
  p.resotherm_version = resotherm::version;
  record_input(p, run.args);
  p.rows = run.rows;
  p.mode = run.points_table ? "points table" : "time series";
  p.columns = {{"time", run.points_table ? "" : run.args.time_col},
               {"freq", run.args.freq_col},
               {"rate", run.args.rate_col},
               {"temp", run.args.temp_col}};
  p.options = {{"bias_order", run.args.bias_order == 0 ? "auto" : std::to_string(run.args.bias_order)}};
  p.options.insert(p.options.end(), run.args.source_notes.begin(), run.args.source_notes.end());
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


// The whole-log calibrations as the typed model v2 (one axis per rate column).
model::GyroModel make_series_model(const CalibrateRun& run, const std::vector<std::string>& rate_cols,
                                   const std::vector<std::string>& freq_cols, const std::string& rate_unit) {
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
  record_input(p, run.args);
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
               {"rate_unit", run.args.rate_unit}};
  p.options.insert(p.options.end(), run.args.source_notes.begin(), run.args.source_notes.end());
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
  } catch (const std::invalid_argument&) {  // fewer than two windows: unknown
  }
}

// One column cannot play two parts (--temp-col freq_hz fitted k = 1 ± 0,
// exit 0); `roles` holds (option, column) pairs, and one option may name a
// column more than once (a frequency column shared by axes).
void refuse_shared_columns(const std::vector<std::pair<const char*, std::string>>& roles) {
  for (std::size_t i = 0; i < roles.size(); ++i)
    for (std::size_t j = i + 1; j < roles.size(); ++j)
      if (roles[i].second == roles[j].second && std::string_view(roles[i].first) != roles[j].first)
        throw RequestError(fmt::format("column '{}' is given as both {} and {}", io::printable(roles[i].second, 64),
                                       roles[i].first, roles[j].first));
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

// A table of pre-averaged points for a sensor thermometer or several axes:
// one row per temperature, the sensor (or chamber) temperature, the
// frequency (not for a sensor) and each rate column.
void run_point_series(CalibrateRun& run, io::CsvReader& reader, const std::vector<std::string>& rate_cols,
                      const std::vector<std::string>& freq_cols, const std::string& rate_unit) {
  const CalibrateArgs& a = run.args;
  const bool sensor = !a.sensor_col.empty();
  if (a.no_reference || !a.ref_rate_col.empty())
    throw RequestError(std::string("--points: a table of points cannot be calibrated with ") +
                       (a.no_reference ? "--no-reference (the bias needs a temperature)"
                                       : "--ref-rate-col (a scale factor needs the rate-table segments of a log)"));
  std::vector<std::string> names{sensor ? a.sensor_col : a.temp_col};
  std::vector<std::pair<const char*, std::string>> roles{{sensor ? "--sensor-col" : "--temp-col", names[0]}};
  if (!sensor)
    for (const auto& f : freq_cols) names.push_back(f), roles.emplace_back("--freq-col", f);
  const std::size_t first_rate = names.size();
  for (const auto& r : rate_cols) names.push_back(r), roles.emplace_back("--rate-col", r);
  refuse_shared_columns(roles);
  io::ColumnTable table = io::read_columns(reader, names, {.min_rows = 1, .delimiter = 0, .max_abs = 1e150});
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
    const std::string axis = rate_cols.size() > 1 ? "axis " + rate_cols[i] + ": " : "";
    if (!c.ok()) throw io::DataError(reader.path() + ": " + axis + c.message);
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

// The whole-log path: every rate column calibrated over the whole log.
void run_series(CalibrateRun& run, io::CsvReader& reader, const std::vector<std::string>& rate_cols,
                const std::vector<std::string>& freq_cols, bool plateaus_tried, const std::string& rate_unit) {
  const CalibrateArgs& a = run.args;
  const bool sensor = !a.sensor_col.empty();
  const bool freq_kind = !sensor && !a.no_reference;
  std::vector<std::string> names{a.time_col};
  if (freq_kind) names.push_back(a.temp_col);
  if (sensor) names.push_back(a.sensor_col);
  const std::size_t first_freq = names.size();
  if (!sensor) names.insert(names.end(), freq_cols.begin(), freq_cols.end());
  const std::size_t first_rate = names.size();
  names.insert(names.end(), rate_cols.begin(), rate_cols.end());
  if (!a.ref_rate_col.empty()) names.push_back(a.ref_rate_col);
  std::vector<std::pair<const char*, std::string>> roles{{"--time-col", a.time_col}};
  if (freq_kind) roles.emplace_back("--temp-col", a.temp_col);
  if (sensor) roles.emplace_back("--sensor-col", a.sensor_col);
  if (!sensor)
    for (const auto& f : freq_cols) roles.emplace_back("--freq-col", f);
  for (const auto& r : rate_cols) roles.emplace_back("--rate-col", r);
  if (!a.ref_rate_col.empty()) roles.emplace_back("--ref-rate-col", a.ref_rate_col);
  refuse_shared_columns(roles);
  io::ColumnTable table = io::read_columns(reader, names, {.increasing = a.time_col, .drop_repeated_times = true, .min_rows = 1, .delimiter = 0, .max_abs = 1e150});
  note_repeated_times(run, table, a.time_col);
  run.rows = table.rows();
  calib::convert(table.values[0], *calib::time_unit(a.time_unit));
  if (freq_kind) calib::convert(table.values[1], *calib::temp_unit(a.temp_unit));
  if (sensor) calib::convert(table.values[1], *calib::temp_unit(a.temp_unit));
  if (!sensor)
    for (std::size_t i = 0; i < freq_cols.size(); ++i) calib::convert(table.values[first_freq + i], *calib::freq_unit(a.freq_unit));
  calib::SeriesOptions o = a.series;
  o.method = a.method == "ramp" ? calib::Method::ramp : a.method == "plateaus" ? calib::Method::plateaus
                                                                               : calib::Method::automatic;
  if (plateaus_tried && o.method == calib::Method::automatic) o.method = calib::Method::ramp;  // detection decided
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
    const std::string axis = rate_cols.size() > 1 ? "axis " + rate_cols[i] + ": " : "";
    if (!c.ok()) throw io::DataError(reader.path() + ": " + axis + c.message);
    for (const auto& w : c.warnings) run.warnings.push_back(axis + w);
    run.axes.push_back(std::move(c));
  }
  run.model = make_series_model(run, rate_cols, freq_cols, rate_unit);
  measure_stability_after(run, table.values[0], sensor ? std::span<const double>{} : table.values[first_freq],
                          sensor ? table.values[1] : std::span<const double>{}, table.values[first_rate],
                          a.ref_rate_col.empty() ? std::span<const double>{} : table.values.back());
}

}  // namespace

std::string rate_unit_from_column(const std::string& column) {
  return std::string(core::symbol(core::rate_unit_of_column(column)));
}

static CalibrateRun calibrate_log(const CalibrateArgs& args) {
  CalibrateRun run;
  run.args = args;
  calib::CalibrationOptions options;
  options.bias_order = args.bias_order;
  if (!calib::time_unit(args.time_unit)) throw RequestError("--time-unit: expected s, ms or us, got '" + args.time_unit + "'");
  if (!calib::freq_unit(args.freq_unit)) throw RequestError("--freq-unit: expected Hz or kHz, got '" + args.freq_unit + "'");
  if (!calib::temp_unit(args.temp_unit)) throw RequestError("--temp-unit: expected C or K, got '" + args.temp_unit + "'");
  if (!args.rate_unit.empty() && core::rate_unit_from_name(args.rate_unit) == core::RateUnit::unknown)
    throw RequestError("--rate-unit: expected deg/h, deg/s, mdeg/s or rad/s (or dph, dps, mdps, radps), got '" +
                       args.rate_unit + "'");
  if (args.method != "auto" && args.method != "plateaus" && args.method != "ramp")
    throw RequestError("--method: expected auto, plateaus or ramp, got '" + args.method + "'");
  const std::vector<std::string> rate_cols = column_names(args.rate_col, "--rate-col"),
                                 freq_cols = column_names(args.freq_col, "--freq-col");
  refuse_repeated_names(rate_cols, "--rate-col");  // each axis is one column
  // One name as named, unquoted (several stay the list, as the provenance records them).
  if (rate_cols.size() == 1) run.args.rate_col = rate_cols.front();
  if (freq_cols.size() == 1) run.args.freq_col = freq_cols.front();
  if (freq_cols.size() != 1 && freq_cols.size() != rate_cols.size())
    throw RequestError("--freq-col: give one frequency column for all axes or one per --rate-col (" +
                        std::to_string(rate_cols.size()) + ")");
  const std::string rate_unit = model_rate_unit_of(args, rate_cols.front());

  // One pass over one reader (stdin works too); its header decides the mode:
  // no time column, a table of pre-averaged points.
  io::CsvReader reader(args.input, {.delimiter = io::delimiter_option(args.delimiter)});
  const bool sensor = !args.sensor_col.empty();
  const bool v2 = sensor || args.no_reference || !args.ref_rate_col.empty() || rate_cols.size() > 1 ||
                  args.method == "ramp" || args.time_unit != "s" || args.freq_unit != "Hz" || args.temp_unit != "C";
  run.points_table = !v2 && (args.points || !reader.has_column(args.time_col));
  if (!sensor && !args.no_reference && !reader.has_column(args.temp_col)) {
    try {
      reader.column(args.temp_col);
    } catch (const io::DataError& e) {
      throw io::DataError(std::string(e.what()) +
                          ": the thermometer f = k·T + f0 needs a reference temperature; name it with --temp-col, "
                          "or use --sensor-col or --no-reference");
    }
  }
  const std::string model_rate_unit = rate_unit.empty() ? "unit of column '" + rate_cols.front() + "'" : rate_unit;
  if (v2) {
    if (args.points || (!reader.has_column(args.time_col) && args.method != "ramp")) {
      run.points_table = true;
      run_point_series(run, reader, rate_cols, freq_cols, model_rate_unit);
    } else {
      run_series(run, reader, rate_cols, freq_cols, false, model_rate_unit);
    }
    return run;
  }
  std::vector<std::string> names = {args.temp_col, run.args.freq_col, run.args.rate_col};
  if (!run.points_table) names.insert(names.begin(), args.time_col);
  refuse_shared_columns({{"--temp-col", args.temp_col}, {"--freq-col", run.args.freq_col},
                         {"--rate-col", run.args.rate_col}, {"--time-col", run.points_table ? "" : args.time_col}});
  const io::ColumnTable table =
      io::read_columns(reader, names, {.increasing = run.points_table ? "" : args.time_col, .drop_repeated_times = true, .min_rows = 1, .delimiter = 0, .max_abs = 1e150});
  note_repeated_times(run, table, args.time_col);
  run.rows = table.rows();
  if (run.points_table) {
    if (!args.points && run.rows > max_points_rows) reader.column(args.time_col);  // "no column 'time_s' (...)"
    for (std::size_t i = 0; i < table.rows(); ++i)
      run.points.push_back({table.values[0][i], table.values[1][i], table.values[2][i], 0.0});
    options.range_widening_sd = 0.0;
  } else {
    // Glitches (calib/outlier_rejection.hpp) interpolated before the plateau
    // detection: one full-scale word moves a plateau's mean, a dropout to 0
    // Hz breaks a settled stretch.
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
                                      reader.path(), run.outliers.rows, table.rows(), run.outliers.rate,
                                      run.outliers.freq, run.outliers.temperature,
                                      100 * args.series.outliers.max_fraction));
    calib::ChamberSeries series{table.values[0], clean[0], clean[1], clean[2]};
    run.plateaus = calib::detect_plateaus(series, args.plateau);
    // Method auto: plateaus when at least 3 settled plateaus at
    // distinct temperatures; otherwise the whole log (ramp method).
    std::size_t settled = 0;
    {
      std::vector<double> temps;
      if (run.plateaus.ok())
        for (const auto& p : run.plateaus.holds)
          if (p.used && p.settled) temps.push_back(p.chamber_temp_c);
      std::sort(temps.begin(), temps.end());
      for (std::size_t i = 0; i < temps.size(); ++i)
        if (i == 0 || temps[i] - temps[i - 1] >= args.plateau.distinct_temp_c) ++settled;
    }
    if (args.method == "auto" && settled < args.series.min_plateaus_for_auto) {
      calib::SeriesOptions o = args.series;
      calib::SeriesInput in{table.values[0], table.values[1], {}, table.values[2], table.values[3], {}};
      CalibrateRun& r = run;
      o.method = calib::Method::ramp;
      o.bias_order = args.bias_order;
      o.strict = args.strict;
      calib::AxisCalibration c = calib::calibrate_series(in, o);
      if (!c.ok()) {
        // Neither method works: say why for both (plateaus first, as the plateau path always did).
        std::string plateau_why = run.plateaus.message;
        if (run.plateaus.ok()) {
          plateau_why = calib::calibrate(calib::calibration_points(run.plateaus), options).message;
          if (plateau_why.empty())
            plateau_why = fmt::format("only {} settled plateaus at distinct temperatures (a model from plateaus needs {})",
                                      settled, args.series.min_plateaus_for_auto);
        }
        throw io::DataError(reader.path() + ": " + plateau_why + "; the whole log by the ramp method: " + c.message);
      }
      c.method_reason = fmt::format("{} settled plateaus at distinct temperatures (fewer than {}): the whole log, "
                                    "binned in T̂",
                                    settled, args.series.min_plateaus_for_auto);
      if (!r.plateaus.warning.empty())
        r.warnings.push_back(r.plateaus.warning + "; so the whole log was calibrated by the ramp method instead");
      for (const auto& w : c.warnings) r.warnings.push_back(w);
      r.axes.push_back(std::move(c));
      run.model = make_series_model(run, rate_cols, freq_cols, model_rate_unit);
      measure_stability_after(run, table.values[0], table.values[2], {}, table.values[3]);
      return run;
    }
    if (!run.plateaus.ok()) throw io::DataError(reader.path() + ": " + run.plateaus.message);
    run.points = calib::calibration_points(run.plateaus);
  }
  run.calibration = calib::calibrate(run.points, options);
  if (!run.calibration.ok()) throw io::DataError(reader.path() + ": " + run.calibration.message);
  refuse_unknown_std_errors(run.calibration, run.points.size(), reader.path());
  run.model = make_model(run);
  if (!run.points_table) measure_stability_after(run, table.values[0], table.values[2], {}, table.values[3]);
  return run;
}

namespace {

// The summary of a whole-log calibration, one block per axis.
std::string series_summary(const CalibrateRun& run) {
  std::string s;
  auto out = std::back_inserter(s);
  const std::string unit = run.model.units.rate;
  for (std::size_t i = 0; i < run.axes.size(); ++i) {
    const calib::AxisCalibration& c = run.axes[i];
    const model::AxisModel& a = run.model.axes[i];
    const bool none = c.kind == core::ThermometerKind::none;
    const std::string xu = none ? "Hz" : "°C";
    const std::string xn = c.kind == core::ThermometerKind::frequency ? "T̂" : c.kind == core::ThermometerKind::sensor ? "T_sensor" : "(f − f_ref)";
    fmt::format_to(out, "Axis {} ({} rows of {}): method {} ({})\n", a.name, run.rows, run.args.input,
                   c.method == calib::Method::plateaus ? "plateaus" : "ramp", c.method_reason);
    if (c.kind == core::ThermometerKind::frequency) {
      const calib::ThermometerFit& t = c.thermometer;
      fmt::format_to(out, "  Thermometer f = k·T_res + f0, T_res = chamber through two lags:\n");
      fmt::format_to(out, "    k  = {:.8g} ± {:.2g} Hz/°C\n    f0 = {:.10g} ± {:.2g} Hz\n", t.k_hz_per_c, t.k_std_error,
                     t.f0_hz, t.f0_std_error);
      if (c.has_lag)
        fmt::format_to(out, "    lag time constants = {:.0f} s and {:.0f} s{}\n", c.lag_tau1_s, c.lag_tau2_s,
                       c.lag_parallel ? fmt::format(" (two parallel paths, weight {:.3g} on the first: it fits better "
                                                    "than the cascade)",
                                                    c.lag_weight)
                                      : std::string(" (in cascade)"));
      fmt::format_to(out, "    max |residual| = {:.3g} Hz, residual SD = {:.3g} Hz, R² = {:.8f}\n", t.max_residual_hz,
                     t.residual_sd_hz, t.r_squared);
    } else if (none) {
      fmt::format_to(out, "  No temperature reference: the bias against f − f_ref, f_ref = {:.6f} Hz (no k, f0)\n", c.freq_ref_hz);
    } else {
      fmt::format_to(out, "  Thermometer: the sensor column '{}' (°C)\n", run.args.sensor_col);
    }
    if (c.cells.empty())
      fmt::format_to(out, "  Bias q(x) = Σ cᵢ·xⁱ, x = {}, order {} ({}), {} points:\n", xn, c.bias.order, c.bias.criterion,
                     c.bias.residuals.size());
    else
      fmt::format_to(out, "  Bias q(x) = Σ cᵢ·xⁱ, x = {}, order {} ({}), {} cells in {} bins, ~{:.1f} distinct temperatures:\n",
                     xn, c.bias.order, c.bias.criterion, c.cells.size(), run.args.series.bins, c.distinct_temperatures);
    for (std::size_t k = 0; k < c.bias.coefficients.size(); ++k)
      fmt::format_to(out, "    c{} = {:.8g} ± {:.2g} {}{}\n", k, c.bias.coefficients[k], c.bias.std_errors[k], unit,
                     k == 0 ? "" : k == 1 ? "/" + xu : fmt::format("/{}^{}", xu, k));
    if (c.rate_term)
      fmt::format_to(out, "  Rate term d = {:.6g} ± {:.2g} {} per {}/min (causal estimator, τ = {:g} s; {})\n",
                     c.rate_coefficient, c.rate_std_error, unit, xu, c.filter_tau_s, c.rate_term_criterion);
    else
      fmt::format_to(out, "  Rate term: none ({})\n", c.rate_term_criterion);
    for (std::size_t k = 0; k < c.scale_factor_ppm.size(); ++k)
      fmt::format_to(out, "  Scale factor s{} = {:.6g} ± {:.2g} ppm{}\n", k, c.scale_factor_ppm[k],
                     c.scale_factor_std_error_ppm[k], k == 0 ? "" : k == 1 ? "/" + xu : fmt::format("/{}^{}", xu, k));
    if (!c.structure_scores.empty()) {
      fmt::format_to(out, "  Structure: {}; expected residual on an unseen run {:.3g} {} (rms of {:g} s means, "
                     "held-out blocks), in-sample {:.3g} {}\n",
                     c.selection, c.cv_residual, unit, run.args.series.cv_window_s, c.in_sample_residual, unit);
      // Each rate-term choice at its best orders, then every order and SF order at the chosen τ.
      std::vector<double> taus;
      for (const auto& sc : c.structure_scores)
        if (std::find(taus.begin(), taus.end(), sc.tau_s) == taus.end()) taus.push_back(sc.tau_s);
      std::string line = "    rate term:";
      for (double tau : taus) {
        const calib::StructureScore* best = nullptr;
        for (const auto& sc : c.structure_scores)
          if (sc.tau_s == tau && std::isfinite(sc.cv_rms) && (!best || sc.cv_rms < best->cv_rms)) best = &sc;
        line += tau == 0 ? " none" : fmt::format(" τ {:g} s", tau);
        line += best ? fmt::format(" {:.4g}", best->cv_rms) : std::string(" -");
        line += tau == c.filter_tau_s ? " (chosen);" : ";";
      }
      line.back() = '\n';
      s += line;
      const int sf = c.scale_factor_ppm.empty() ? -1 : static_cast<int>(c.scale_factor_ppm.size()) - 1;
      line = "    bias order at the chosen rate term:";
      for (const auto& sc : c.structure_scores)
        if (sc.tau_s == c.filter_tau_s && sc.sf_order == sf)
          line += fmt::format(" {} {:.4g}{};", sc.order, sc.cv_rms, sc.order == c.bias.order ? " (chosen)" : "");
      line.back() = '\n';
      s += line;
      if (sf >= 0) {
        line = "    SF order at the chosen bias:";
        for (const auto& sc : c.structure_scores)
          if (sc.tau_s == c.filter_tau_s && sc.order == c.bias.order)
            line += fmt::format(" {} {:.4g}{};", sc.sf_order, sc.cv_rms, sc.sf_order == sf ? " (chosen)" : "");
        line.back() = '\n';
        s += line;
      }
    }
    const calib::OutlierOptions& oo = run.args.series.outliers;
    fmt::format_to(out, "  Outliers left out: {} rows (rate {}, frequency {}, temperature {}; running median of {} "
                   "samples, |deviation| ≥ {:g} MAD-σ and an octave above the noise's tail; refused above {:g} %)\n",
                   c.outliers.rows, c.outliers.rate, c.outliers.freq, c.outliers.temperature, oo.window, oo.threshold,
                   100 * oo.max_fraction);
    fmt::format_to(out, "  Residuals of the cells: SD {:.3g} {}, max |residual| {:.3g} {}, drift {:.2f}× the noise\n",
                   c.bias.residual_sd, unit, c.bias.max_residual, unit, c.drift);
    fmt::format_to(out, "    heating: {} cells, mean {:.3g}, SD {:.3g}; cooling: {} cells, mean {:.3g}, SD {:.3g}; steady: {} cells, mean {:.3g}, SD {:.3g} ({})\n",
                   c.heating.cells, c.heating.mean, c.heating.sd, c.cooling.cells, c.cooling.mean, c.cooling.sd,
                   c.steady.cells, c.steady.mean, c.steady.sd, unit);
    fmt::format_to(out, "  Prediction band of q (1σ from the coefficient covariance):\n");
    for (std::size_t k = 0; k < c.band.size(); k += std::max<std::size_t>(1, c.band.size() / 5))
      fmt::format_to(out, "    x = {:9.4f} {}: q = {:.6g} ± {:.2g} {}{}\n", c.band[k].x, xu, c.band[k].q, c.band[k].q_sigma,
                     unit, c.scale_factor_ppm.empty() ? "" : fmt::format(", SF − 1 = {:.4g} ± {:.2g} ppm", c.band[k].sf_ppm, c.band[k].sf_sigma_ppm));
    if (c.kind != core::ThermometerKind::sensor)
      fmt::format_to(out, "Calibrated range: {:.6f} .. {:.6f} Hz (x {:.4g} .. {:.4g} {})\n", c.freq_min_hz, c.freq_max_hz,
                     c.x_min, c.x_max, xu);
    else
      fmt::format_to(out, "Calibrated range: {:.4g} .. {:.4g} °C (sensor)\n", c.x_min, c.x_max);
  }
  for (const auto& w : run.warnings) fmt::format_to(out, "  WARNING: {}\n", w);
  return s;
}

}  // namespace

std::string calibration_summary(const CalibrateRun& run) {
  if (run.series()) return series_summary(run);
  const calib::Calibration& c = run.calibration;
  std::string unit = model_rate_unit_of(run.args, run.args.rate_col);
  if (unit.empty()) unit = "(" + run.args.rate_col + " unit)";
  std::string s;
  auto out = std::back_inserter(s);
  if (run.points_table) {
    fmt::format_to(out, "Calibration points: {} rows of pre-averaged points from {} (no '{}' column)\n",
                   run.rows, run.args.input, run.args.time_col);
    fmt::format_to(out, "  {:>3} {:>10} {:>16} {:>14}\n", "#", "temp (°C)", "freq (Hz)",
                   fmt::format("rate ({})", unit));
    for (std::size_t i = 0; i < run.points.size(); ++i)
      fmt::format_to(out, "  {:>3} {:>10.3f} {:>16.6f} {:>14.4f}\n", i + 1, run.points[i].temp_c,
                     run.points[i].freq_hz, run.points[i].rate);
  } else {
    const calib::PlateauOptions& o = run.args.plateau;
    fmt::format_to(out,
                   "Plateaus in {} ({} rows): settled = chamber holds and |dT̂/dt| <= {:g} °C/min over {:g} s "
                   "windows for at least {:g} s; the last {:g} % of each settled stretch is averaged\n",
                   run.args.input, run.rows, o.max_temp_rate_c_per_min, o.window_s, o.min_settled_s,
                   100.0 * o.tail_fraction);
    fmt::format_to(out, "  {:>3} {:>21} {:>7} {:>18} {:>24} {:>22} {:>9}\n", "#", "tail (s)", "n",
                   "chamber (°C)", "freq (Hz)", fmt::format("rate ({})", unit), "°C/min");
    int k = 0;
    for (const auto& p : run.plateaus.holds) {
      if (!p.used) {
        fmt::format_to(out, "  {:>3} hold {:.0f}..{:.0f} s at {:.2f} °C not used: {}\n", "-", p.hold_start_s,
                       p.hold_end_s, p.chamber_temp_c, p.note);
        continue;
      }
      fmt::format_to(out, "  {:>3} {:>10.0f}..{:<9.0f} {:>7} {:>9.3f} ± {:<6.3f} {:>13.6f} ± {:<8.6f} {:>11.4f} ± {:<8.4f} {:>9.5f}{}\n",
                     ++k, p.start_s, p.end_s, p.samples, std::abs(p.chamber_temp_c) < 5e-4 ? 0.0 : p.chamber_temp_c,
                     p.chamber_temp_sd_c, p.freq_hz,
                     p.freq_sd_hz, p.rate, p.rate_sd, p.max_temp_rate_c_per_min,
                     p.settled ? "" : "  (not settled)");
    }
    fmt::format_to(out, "  (± = 1 SD of the samples in the tail; °C/min = fitted |dT̂/dt| over the tail)\n");
    fmt::format_to(out, "  Outliers interpolated before the plateau detection: {} rows (rate {}, frequency {}, "
                   "temperature {})\n",
                   run.outliers.rows, run.outliers.rate, run.outliers.freq, run.outliers.temperature);
    if (!run.plateaus.warning.empty()) fmt::format_to(out, "  WARNING: {}\n", run.plateaus.warning);
  }
  const calib::ThermometerFit& t = c.thermometer;
  fmt::format_to(out, "Thermometer f = k·T + f0 (eq. 13), {} points:\n", run.points.size());
  fmt::format_to(out, "  k  = {:.8g} ± {:.2g} Hz/°C\n", t.k_hz_per_c, t.k_std_error);
  fmt::format_to(out, "  f0 = {:.10g} ± {:.2g} Hz\n", t.f0_hz, t.f0_std_error);
  fmt::format_to(out, "  max |residual| = {:.3g} Hz, residual SD = {:.3g} Hz, non-linearity = {:.3g} (of the "
                 "full-scale span), R² = {:.8f}\n",
                 t.max_residual_hz, t.residual_sd_hz, t.nonlinearity, t.r_squared);
  const calib::BiasFit& b = c.bias;
  fmt::format_to(out, "Bias q(T̂) = Σ cᵢ·T̂ⁱ against T̂ = (f − f0)/k (eqs. 12, 16), order {} ({}):\n", b.order,
                 b.criterion);
  for (const auto& sc : b.scores)
    fmt::format_to(out, "  order {}: score {:.4g}, residual SD {:.4g} {}{}\n", sc.order, sc.score,
                   sc.residual_sd, unit, sc.order == b.order ? "  <- chosen" : "");
  for (std::size_t i = 0; i < b.coefficients.size(); ++i)
    fmt::format_to(out, "  c{} = {:.8g} ± {:.2g} {}{}\n", i, b.coefficients[i], b.std_errors[i], unit,
                   i == 0 ? "" : i == 1 ? "/°C" : fmt::format("/°C^{}", i));
  fmt::format_to(out, "  residuals ({}):", unit);
  for (double r : b.residuals) fmt::format_to(out, " {:.3g}", r);
  fmt::format_to(out, "\n  max |residual| = {:.3g} {}, residual SD = {:.3g} {}, R² = {:.8f}\n", b.max_residual, unit,
                 b.residual_sd, unit, b.r_squared);
  fmt::format_to(out, "Calibrated range: {:.6f} .. {:.6f} Hz (T̂ {:.2f} .. {:.2f} °C){}\n", c.freq_min_hz,
                 c.freq_max_hz, c.temp_hat_min_c, c.temp_hat_max_c,
                 run.points_table ? "" : ", the end plateaus widened by 3 SD of their frequency");
  return s;
}

std::vector<std::string> calibration_warnings(const CalibrateRun& run) {
  if (run.series()) return run.warnings;
  if (!run.plateaus.warning.empty()) return {run.plateaus.warning};
  return {};
}

namespace {

// A `device_id` column constant over the log (PX4's sensor_gyro has one) is
// the sensor's id: recorded for PX4's TC_G{n}_ID. A regular file only (a
// pipe cannot be read twice); a column that changes, or is not numbers, is
// not the id of one sensor.
std::optional<std::int64_t> constant_device_id(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) return std::nullopt;
  const std::vector<std::string> header = io::read_header(path);
  if (std::find(header.begin(), header.end(), "device_id") == header.end()) return std::nullopt;
  std::vector<double> v;
  try {
    v = io::scan_columns(path, {"device_id"}).values.front();
  } catch (const io::DataError&) {
    return std::nullopt;  // not numbers: not an id PX4 can hold
  }
  if (v.empty() || std::any_of(v.begin(), v.end(), [&](double d) { return d != v.front(); })) return std::nullopt;
  if (!(v.front() >= 0 && v.front() <= 4294967295.0) || v.front() != std::floor(v.front())) return std::nullopt;
  return static_cast<std::int64_t>(v.front());
}

}  // namespace

CalibrateRun run_calibration(const CalibrateArgs& args) {
  CalibrateRun run = calibrate_log(args);
  run.model.provenance.device_id = constant_device_id(args.input);
  return run;
}

}  // namespace resotherm::workflow
