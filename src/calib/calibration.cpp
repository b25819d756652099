#include "resotherm/calib/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

namespace resotherm::calib {

namespace {

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

Calibration failed(CalibrationStatus status, std::string message) {
  Calibration c;
  c.status = status;
  c.message = std::move(message);
  return c;
}

// Eq. (13): f = k·T + f0 over the points.
bool fit_thermometer(std::span<const CalibrationPoint> points, ThermometerFit& out, std::string& why) {
  std::vector<double> t, f;
  for (const auto& p : points) {
    t.push_back(p.temp_c);
    f.push_back(p.freq_hz);
  }
  const fit::FitResult r = fit::fit_polynomial(t, f, 1);
  if (!r.ok()) {
    why = fmt::format("thermometer fit f = k·T + f0 failed: {}", r.message);
    return false;
  }
  out.f0_hz = r.coefficients[0];
  out.k_hz_per_c = r.coefficients[1];
  out.f0_std_error = r.std_errors[0];
  out.k_std_error = r.std_errors[1];
  out.residuals_hz = r.residuals;
  out.max_residual_hz = max_abs(r.residuals);
  const auto [fmin, fmax] = std::minmax_element(f.begin(), f.end());
  out.nonlinearity = *fmax > *fmin ? out.max_residual_hz / (*fmax - *fmin) : 0.0;
  out.residual_sd_hz = r.residual_sd;
  out.r_squared = r.r_squared;
  // No thermometer when f changes by less than 1 ppb over the span, or when
  // k is not distinguishable from 0 (under 3 standard errors).
  const auto [tmin, tmax] = std::minmax_element(t.begin(), t.end());
  const double change_hz = std::abs(out.k_hz_per_c) * (*tmax - *tmin);
  const bool significant = !(std::abs(out.k_hz_per_c) < 3.0 * out.k_std_error);  // NaN (2 points): accepted
  if (!std::isfinite(out.k_hz_per_c) || change_hz <= 1e-9 * std::abs(*fmax) || !significant) {
    why = fmt::format("the frequency does not follow the temperature (k = {:.3g} ± {:.2g} Hz/°C): no thermometer",
                      out.k_hz_per_c, out.k_std_error);
    return false;
  }
  return true;
}

// Eq. (12) against T̂ (docs/physics.md, the method), order forced or chosen.
bool fit_bias(std::span<const CalibrationPoint> points, const CalibrationOptions& o, BiasFit& out,
              std::string& why) {
  std::vector<double> rate;
  for (const auto& p : points) rate.push_back(p.rate);
  const auto n = static_cast<int>(points.size());
  fit::FitResult r;
  if (o.bias_order > 0) {
    out.forced = true;
    out.order = o.bias_order;
    out.criterion = "forced (--bias-order)";
    if (o.bias_order + 1 > n) {
      why = fmt::format("a bias of order {} needs at least {} calibration points; there are {}", o.bias_order,
                        o.bias_order + 1, n);
      return false;
    }
    // An order ≥ 2 through exactly order + 1 points interpolates
    // them (no residual degree of freedom): nothing says the data support it,
    // and between the points such a polynomial swings freely. A line through
    // two points stays allowed (the two-point calibration).
    if (o.bias_order >= 2 && o.bias_order + 1 == n) {
      why = fmt::format(
          "a bias of order {} through {} calibration points interpolates them (no residual "
          "degree of freedom), so the data cannot support it: use order {} or less, or add "
          "points (order {} needs at least {})",
          o.bias_order, n, n - 2, o.bias_order, o.bias_order + 2);
      return false;
    }
    r = fit::fit_polynomial(out.temp_hat_c, rate, o.bias_order);
  } else {
    fit::OrderSelectionOptions search = o.order_selection;
    // Keep at least one residual degree of freedom at the highest order tried.
    search.max_order = std::min(search.max_order, std::max(1, n - 2));
    search.min_order = std::min(search.min_order, search.max_order);
    if (search.min_order == search.max_order) {
      out.order = search.min_order;
      out.criterion = fmt::format("only order {} possible with {} points", out.order, n);
      r = fit::fit_polynomial(out.temp_hat_c, rate, out.order);
    } else {
      fit::OrderSelection sel = fit::select_polynomial_order(out.temp_hat_c, rate, search);
      out.order = sel.order;
      out.criterion = sel.criterion;
      out.scores = sel.scores;
      r = sel.fit;
    }
  }
  if (!r.ok()) {
    why = fmt::format("bias fit of order {} against T̂ failed: {}", out.order, r.message);
    return false;
  }
  out.coefficients = r.coefficients;
  out.std_errors = r.std_errors;
  out.residuals = r.residuals;
  out.max_residual = max_abs(r.residuals);
  out.residual_sd = r.residual_sd;
  out.r_squared = r.r_squared;
  return true;
}

std::size_t distinct_temperatures(std::span<const CalibrationPoint> points) {
  std::vector<double> t;
  for (const auto& p : points) t.push_back(p.temp_c);
  std::sort(t.begin(), t.end());
  return static_cast<std::size_t>(std::unique(t.begin(), t.end()) - t.begin());
}

}  // namespace

std::vector<CalibrationPoint> calibration_points(const PlateauDetection& plateaus) {
  std::vector<CalibrationPoint> points;
  for (const auto& p : plateaus.holds)
    if (p.used) points.push_back({p.chamber_temp_c, p.freq_hz, p.rate, p.freq_sd_hz});
  return points;
}

Calibration calibrate(std::span<const CalibrationPoint> points, const CalibrationOptions& o) {
  if (distinct_temperatures(points) < 2)
    return failed(CalibrationStatus::too_few_points,
                  fmt::format("need at least 2 temperature plateaus (calibration points at distinct "
                              "temperatures); there are {}",
                              distinct_temperatures(points)));
  Calibration c;
  std::string why;
  if (!fit_thermometer(points, c.thermometer, why)) return failed(CalibrationStatus::thermometer_failed, why);
  for (const auto& p : points)
    c.bias.temp_hat_c.push_back((p.freq_hz - c.thermometer.f0_hz) / c.thermometer.k_hz_per_c);
  if (!fit_bias(points, o, c.bias, why)) return failed(CalibrationStatus::bias_failed, why);

  // Calibrated range: extreme point frequencies, widened by their scatter.
  const auto [lo, hi] = std::minmax_element(points.begin(), points.end(),
                                            [](const auto& a, const auto& b) { return a.freq_hz < b.freq_hz; });
  c.freq_min_hz = lo->freq_hz - o.range_widening_sd * lo->freq_sd_hz;
  c.freq_max_hz = hi->freq_hz + o.range_widening_sd * hi->freq_sd_hz;
  const double t_a = (c.freq_min_hz - c.thermometer.f0_hz) / c.thermometer.k_hz_per_c;
  const double t_b = (c.freq_max_hz - c.thermometer.f0_hz) / c.thermometer.k_hz_per_c;
  c.temp_hat_min_c = std::min(t_a, t_b);
  c.temp_hat_max_c = std::max(t_a, t_b);
  return c;
}

}  // namespace resotherm::calib
