#include "resotherm/calib/series_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>

#include "axis_result.hpp"
#include "resotherm/fit/least_squares.hpp"
#include "resotherm/fit/order_selection.hpp"

namespace resotherm::calib {

using detail::failed;

AxisCalibration calibrate_points(std::span<const CalibrationPoint> points, core::ThermometerKind kind,
                                 const SeriesOptions& o) {
  AxisCalibration a;
  a.kind = kind;
  a.method = Method::plateaus;
  a.method_reason = "a table of pre-averaged points";
  std::vector<double> t, y;
  for (const auto& p : points) t.push_back(p.temp_c), y.push_back(p.rate);
  if (kind == core::ThermometerKind::frequency) {
    CalibrationOptions co = o.plateau_calibration;
    co.bias_order = o.bias_order;
    co.order_selection = o.order_selection;
    co.range_widening_sd = 0.0;
    const Calibration cal = calibrate(points, co);
    if (!cal.ok())
      return failed(a, cal.status == CalibrationStatus::thermometer_failed ? SeriesStatus::thermometer_failed
                                                                            : SeriesStatus::bias_failed,
                    cal.message);
    detail::from_plateaus(cal, a);
  } else if (kind == core::ThermometerKind::sensor) {
    std::vector<double> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    const auto distinct = static_cast<int>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
    if (distinct < 2)
      return failed(a, SeriesStatus::too_few_temperatures,
                    fmt::format("need points at 2 or more distinct sensor temperatures; there are {}", distinct));
    fit::FitResult r;
    if (o.bias_order > 0) {
      r = fit::fit_polynomial(t, y, o.bias_order);
      a.bias.order = o.bias_order, a.bias.forced = true, a.bias.criterion = "forced (--bias-order)";
    } else {
      fit::OrderSelectionOptions so = o.order_selection;
      so.max_order = std::min(so.max_order, std::max(so.min_order, distinct - 1));
      fit::OrderSelection sel = fit::select_polynomial_order(t, y, so);
      a.bias.order = sel.order, a.bias.criterion = sel.criterion, a.bias.scores = sel.scores;
      r = sel.fit;
      if (!r.ok() && distinct == 2) {  // a line through two points: no order can be tested
        r = fit::fit_polynomial(t, y, 1);
        a.bias.order = 1, a.bias.criterion = "only order 1 possible with 2 points";
      }
    }
    if (!r.ok())
      return failed(
          a, SeriesStatus::bias_failed,
          fmt::format("bias fit of order {} against the sensor temperature failed: {}", a.bias.order, r.message));
    a.bias.coefficients = r.coefficients, a.bias.std_errors = r.std_errors, a.bias.residuals = r.residuals;
    a.bias.temp_hat_c = t;
    for (double e : r.residuals) a.bias.max_residual = std::max(a.bias.max_residual, std::abs(e));
    a.bias.residual_sd = r.residual_sd, a.bias.r_squared = r.r_squared;
    const std::size_t p = a.bias.std_errors.size();
    a.bias_covariance.assign(p, std::vector<double>(p, 0.0));
    for (std::size_t i = 0; i < p; ++i) a.bias_covariance[i][i] = a.bias.std_errors[i] * a.bias.std_errors[i];
    a.x_min = sorted.front(), a.x_max = sorted.back();
  } else {
    return failed(a, SeriesStatus::bad_input, "a points table needs a temperature: the frequency with a chamber "
                                              "column, or a sensor column");
  }
  for (double e : a.bias.std_errors)
    if (!std::isfinite(e))
      return failed(a, SeriesStatus::bias_failed,
                    fmt::format("{} points for {} coefficients leave no residual degree of freedom: the "
                                "standard errors cannot be computed; give more points or a lower --bias-order",
                                points.size(), a.bias.std_errors.size()));
  if (!std::isfinite(a.thermometer.k_std_error) || !std::isfinite(a.thermometer.f0_std_error))
    return failed(a, SeriesStatus::thermometer_failed,
                  fmt::format("{} points leave the thermometer f = k·T + f0 no residual degree of freedom: "
                              "its standard errors cannot be computed; give at least 3 points",
                              points.size()));
  return a;
}

}  // namespace resotherm::calib
