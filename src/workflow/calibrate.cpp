#include "resotherm/workflow/calibrate.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <ctime>

#include "resotherm/io/column_table.hpp"
#include "resotherm/io/csv_reader.hpp"
#include "resotherm/io/data_error.hpp"
#include "resotherm/io/number_text.hpp"
#include "resotherm/version.hpp"

namespace resotherm::workflow {

namespace {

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

// The named columns of every row; the first strictly increasing if `timed`
// (io::read_columns does the same from a path; this reads an open reader).
io::ColumnTable read_all(io::CsvReader& reader, const std::vector<std::string>& names, bool timed) {
  io::ColumnTable table;
  table.names = names;
  table.values.resize(names.size());
  std::vector<std::size_t> index;
  for (const auto& n : names) index.push_back(reader.column(n));
  while (reader.next()) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double v = reader.number(index[i]);
      if (timed && i == 0 && !table.values[0].empty() && !(v > table.values[0].back()))
        reader.fail(index[0], "time does not increase (" + io::format_number(v) + " after " +
                                  io::format_number(table.values[0].back()) + ")");
      table.values[i].push_back(v);
    }
    table.line_numbers.push_back(reader.line_number());
  }
  if (table.rows() == 0) throw io::DataError(reader.path() + ": header only, no data rows");
  return table;
}

model::GyroModel make_model(const CalibrateRun& run) {
  const calib::Calibration& c = run.calibration;
  model::GyroModel m;
  model::AxisModel& a = m.axes.emplace_back();
  a.name = a.rate_col = run.args.rate_col;
  a.freq_col = run.args.freq_col;
  const calib::ThermometerFit& t = c.thermometer;
  a.thermometer.kind = model::ThermometerKind::frequency;
  a.thermometer.k_hz_per_c = t.k_hz_per_c;
  a.thermometer.f0_hz = t.f0_hz;
  a.thermometer.k_std_error_hz_per_c = t.k_std_error;
  a.thermometer.f0_std_error_hz = t.f0_std_error;
  a.thermometer.max_residual_hz = t.max_residual_hz;
  a.thermometer.nonlinearity = t.nonlinearity;
  a.thermometer.residual_sd_hz = t.residual_sd_hz;
  a.thermometer.r_squared = t.r_squared;
  const calib::BiasFit& b = c.bias;
  a.bias.coefficients = b.coefficients;
  a.bias.std_errors = b.std_errors;
  a.bias.order = b.order;
  a.bias.order_forced = b.forced;
  a.bias.order_criterion = b.criterion;
  for (const auto& s : b.scores) a.bias.order_scores.push_back({s.order, s.score, s.residual_sd});
  a.bias.max_residual = b.max_residual;
  a.bias.residual_sd = b.residual_sd;
  a.bias.r_squared = b.r_squared;
  a.range.freq_min_hz = c.freq_min_hz;
  a.range.freq_max_hz = c.freq_max_hz;
  a.range.temp_hat_min_c = c.temp_hat_min_c;
  a.range.temp_hat_max_c = c.temp_hat_max_c;
  a.range.widening = run.points_table ? "none (a points table carries no scatter)"
                                      : "each end widened by 3 SD of that plateau's frequency";
  for (std::size_t i = 0; i < run.points.size(); ++i)
    a.points.push_back({run.points[i].temp_c, run.points[i].freq_hz, run.points[i].rate, b.temp_hat_c[i],
                        t.residuals_hz[i], b.residuals[i]});
  const std::string rate_unit = rate_unit_from_column(run.args.rate_col);
  m.units.rate = rate_unit.empty() ? "unit of column '" + run.args.rate_col + "'" : rate_unit;
  m.method = run.points_table ? "points" : "plateaus";
  model::Provenance& p = m.provenance;
  p.unit_id = run.args.unit_id;
  p.date = utc_now_iso8601();
  p.resotherm_version = resotherm::version;
  p.input = run.args.input;
  p.rows = run.rows;
  p.mode = run.points_table ? "points table" : "time series";
  p.columns = {{"time", run.points_table ? "" : run.args.time_col},
               {"freq", run.args.freq_col},
               {"rate", run.args.rate_col},
               {"temp", run.args.temp_col}};
  p.options = {{"bias_order", run.args.bias_order == 0 ? "auto" : std::to_string(run.args.bias_order)}};
  if (!run.points_table) {
    const calib::PlateauOptions& o = run.args.plateau;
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

}  // namespace

std::string rate_unit_from_column(const std::string& column) {
  auto ends_with = [&](const char* s) {
    const std::string suffix = s;
    return column.size() >= suffix.size() && column.compare(column.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends_with("_dph")) return "°/h";
  if (ends_with("_dps")) return "°/s";
  if (ends_with("_rad_s") || ends_with("_radps")) return "rad/s";
  return "";
}

CalibrateRun run_calibration(const CalibrateArgs& args) {
  CalibrateRun run;
  run.args = args;
  calib::CalibrationOptions options;
  options.bias_order = args.bias_order;

  // One pass over one reader (stdin works too); its header decides the mode:
  // no time column, a table of pre-averaged points.
  io::CsvReader reader(args.input);
  run.points_table = args.points || !reader.has_column(args.time_col);
  if (!reader.has_column(args.temp_col)) {
    try {
      reader.column(args.temp_col);
    } catch (const io::DataError& e) {
      throw io::DataError(std::string(e.what()) +
                          ": the thermometer f = k·T + f0 needs a reference temperature; name it with --temp-col");
    }
  }
  std::vector<std::string> names = {args.temp_col, args.freq_col, args.rate_col};
  if (!run.points_table) names.insert(names.begin(), args.time_col);
  const io::ColumnTable table = read_all(reader, names, !run.points_table);
  run.rows = table.rows();
  if (run.points_table) {
    if (!args.points && run.rows > max_points_rows) reader.column(args.time_col);  // "no column 'time_s' (...)"
    for (std::size_t i = 0; i < table.rows(); ++i)
      run.points.push_back({table.values[0][i], table.values[1][i], table.values[2][i], 0.0});
    options.range_widening_sd = 0.0;
  } else {
    calib::ChamberSeries series{table.values[0], table.values[1], table.values[2], table.values[3]};
    run.plateaus = calib::detect_plateaus(series, args.plateau);
    if (!run.plateaus.ok()) throw io::DataError(reader.path() + ": " + run.plateaus.message);
    run.points = calib::calibration_points(run.plateaus);
  }
  run.calibration = calib::calibrate(run.points, options);
  if (!run.calibration.ok()) throw io::DataError(reader.path() + ": " + run.calibration.message);
  run.model = make_model(run);
  return run;
}

std::string calibration_summary(const CalibrateRun& run) {
  const calib::Calibration& c = run.calibration;
  std::string unit = rate_unit_from_column(run.args.rate_col);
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

}  // namespace resotherm::workflow
