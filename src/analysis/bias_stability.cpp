#include "resotherm/analysis/bias_stability.hpp"

#include <fmt/core.h>

#include <cmath>
#include <string>
#include <vector>

#include "resotherm/error.hpp"

namespace resotherm::analysis {

BiasStability bias_stability(std::span<const double> y, double tau0_s, const BiasStabilityOptions& options) {
  if (!(tau0_s > 0.0)) throw DataError("sample interval tau0 must be > 0 s");
  if (!(options.tau_s > 0.0) || !std::isfinite(options.tau_s))
    throw RequestError("tau must be > 0 s");
  const double ratio = std::round(options.tau_s / tau0_s);
  if (ratio < 1.0) {
    throw DataError(fmt::format("tau = {:.6g} s is shorter than the sample interval {:.6g} s", options.tau_s, tau0_s));
  }
  // Checked as a double first: a huge tau does not fit a size_t (the cast
  // was undefined and the division then died of SIGFPE).
  if (!(ratio <= static_cast<double>(y.size()) / 2.0)) {
    throw DataError(fmt::format(
        "bias stability at tau = {:.6g} s needs at least 2 windows; the record has {} samples at tau0 = {:.6g} s",
        options.tau_s, y.size(), tau0_s));
  }
  BiasStability b;
  b.n_samples = y.size();
  b.samples_per_window = static_cast<std::size_t>(ratio);
  b.tau_s = ratio * tau0_s;
  b.n_windows = y.size() / b.samples_per_window;
  if (b.n_windows < 2)
    throw DataError(fmt::format("bias stability at tau = {:f} s needs at least 2 windows of {} samples; the record has "
                                "{} samples ({} window)",
                                b.tau_s, b.samples_per_window, y.size(), b.n_windows));
  // Centre on the first sample so a large bias does not eat the digits of
  // the scatter; sums in long double.
  const long double origin = y[0];
  long double total = 0.0L;
  for (double v : y) total += static_cast<long double>(v) - origin;
  b.mean = static_cast<double>(origin + total / static_cast<long double>(y.size()));

  std::vector<long double> means(b.n_windows);
  const std::size_t m = b.samples_per_window;
  long double grand = 0.0L;
  for (std::size_t w = 0; w < b.n_windows; ++w) {
    long double s = 0.0L;
    for (std::size_t i = w * m; i < (w + 1) * m; ++i) s += static_cast<long double>(y[i]) - origin;
    means[w] = s / static_cast<long double>(m);
    grand += means[w];
  }
  grand /= static_cast<long double>(b.n_windows);
  long double ss = 0.0L;
  for (long double v : means) ss += (v - grand) * (v - grand);
  b.stability = static_cast<double>(std::sqrt(ss / static_cast<long double>(b.n_windows - 1)));
  return b;
}

}  // namespace resotherm::analysis
