#include "resotherm/workflow/calibration_summary.hpp"

#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "resotherm/model/rate_unit_label.hpp"

namespace resotherm::workflow {

namespace {

// The summary of a whole-log calibration, one block per axis.
std::string series_summary(const CalibrateRun& run) {
  std::string s;
  auto out = std::back_inserter(s);
  const std::string unit = model::symbol(run.model.units.rate);
  for (std::size_t i = 0; i < run.axes.size(); ++i) {
    const calib::AxisCalibration& c = run.axes[i];
    const model::AxisModel& a = run.model.axes[i];
    const bool none = c.kind == core::ThermometerKind::none;
    const std::string xu = none ? "Hz" : "°C";
    const std::string xn = c.kind == core::ThermometerKind::frequency ? "T̂" : c.kind == core::ThermometerKind::sensor ? "T_sensor" : "(f − f_ref)";
    fmt::format_to(out, "Axis {} ({} rows of {}): method {} ({})\n", a.name, run.rows, run.source.name,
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
  // The model's unit, or the column's when its name says none (make_model).
  const std::string unit = run.model.units.rate.unit != core::RateUnit::unknown
                               ? model::symbol(run.model.units.rate)
                               : "(" + run.args.rate_col + " unit)";
  std::string s;
  auto out = std::back_inserter(s);
  if (run.points_table) {
    fmt::format_to(out, "Calibration points: {} rows of pre-averaged points from {} (no '{}' column)\n",
                   run.rows, run.source.name, run.args.time_col);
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
                   run.source.name, run.rows, o.max_temp_rate_c_per_min, o.window_s, o.min_settled_s,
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

}  // namespace resotherm::workflow
