#include "resotherm/fit/order_selection.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <limits>

#include "resotherm/fit/f_distribution.hpp"

namespace resotherm::fit {
namespace {

// Exact leave-one-out mean squared error from one fit: the PRESS identity
// e_(i) = e_i/(1 − h_ii). Infinite when a point has leverage 1.
double press_per_point(const FitResult& f) {
  double sum = 0.0;
  for (std::size_t i = 0; i < f.residuals.size(); ++i) {
    const double one_minus_h = 1.0 - f.leverages[i];
    if (!(one_minus_h > 1e-12)) return std::numeric_limits<double>::infinity();
    const double e = f.residuals[i] / one_minus_h;
    sum += e * e;
  }
  return sum / static_cast<double>(f.residuals.size());
}

double rss_of(const FitResult& f) {
  double s = 0.0;
  for (double r : f.residuals) s += r * r;
  return s;
}

// P-value of the extra-sum-of-squares F-test of `high` against `low`.
// Residual sums at rounding level count as zero: exact data need no more terms.
double f_test_p_value(const FitResult& low, const FitResult& high, double rss_floor) {
  const double rss_low = rss_of(low);
  const double rss_high = rss_of(high);
  if (rss_low <= rss_floor) return 1.0;
  if (rss_high <= rss_floor) return 0.0;
  const auto d1 = static_cast<double>(high.parameters - low.parameters);
  const auto d2 = static_cast<double>(high.dof());
  const double f = ((rss_low - rss_high) / d1) / (rss_high / d2);
  return f_upper_tail(f, d1, d2);
}

}  // namespace

OrderSelection select_polynomial_order(std::span<const double> x, std::span<const double> y,
                                       const OrderSelectionOptions& options) {
  OrderSelection sel;
  sel.criterion = fmt::format(
      "nested F-tests (extra sum of squares), alpha = {:g}: lowest order that no higher order beats significantly",
      options.alpha);
  const int n = static_cast<int>(x.size());
  const int lowest = std::max(options.min_order, 0);
  const int highest = std::min(options.max_order, n - 2);
  std::vector<FitResult> fits;
  FitResult last_failure;
  last_failure.status = FitStatus::too_few_points;
  last_failure.points = x.size();
  last_failure.message =
      fmt::format("{} points: order selection needs at least {} for order {} (one point more than the coefficients)", n,
                  lowest + 2, lowest);
  for (int order = lowest; order <= highest; ++order) {
    FitResult f = fit_polynomial(x, y, order);
    if (!f.ok()) {
      last_failure = std::move(f);
      continue;
    }
    sel.scores.push_back({order, press_per_point(f), f.residual_sd, 1.0});
    fits.push_back(std::move(f));
  }
  if (fits.empty()) {
    sel.fit = std::move(last_failure);
    return sel;
  }
  double y_max = 0.0;
  for (double v : y) y_max = std::max(y_max, std::fabs(v));
  const double rounding = 64.0 * std::numeric_limits<double>::epsilon() * y_max;
  const double rss_floor = static_cast<double>(n) * rounding * rounding;
  for (std::size_t m = 0; m < fits.size(); ++m)
    for (std::size_t h = m + 1; h < fits.size(); ++h)
      sel.scores[m].p_value = std::min(sel.scores[m].p_value, f_test_p_value(fits[m], fits[h], rss_floor));
  std::size_t chosen = fits.size() - 1;
  for (std::size_t m = 0; m < fits.size(); ++m) {
    if (sel.scores[m].p_value >= options.alpha) {
      chosen = m;
      break;
    }
  }
  sel.order = sel.scores[chosen].order;
  sel.fit = std::move(fits[chosen]);
  return sel;
}

}  // namespace resotherm::fit
