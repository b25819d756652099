#include "resotherm/analysis/gap_resistant_deviation.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "parallel_for.hpp"

#include "resotherm/error.hpp"

namespace resotherm::analysis {
namespace {

// The phase points with the line through the first and last present ones
// removed (second differences ignore it; what is left is the noise's own
// scale, so a large offset or drift costs no digits), NaN kept.
std::vector<double> detrended_phase(std::span<const double> x) {
  std::size_t a = 0, b = x.size();
  while (a < x.size() && std::isnan(x[a])) ++a;
  while (b > a && std::isnan(x[b - 1])) --b;
  std::vector<double> out(x.size(), std::numeric_limits<double>::quiet_NaN());
  if (b <= a) return out;
  const long double slope =
      b - a > 1 ? (static_cast<long double>(x[b - 1]) - x[a]) / static_cast<long double>(b - 1 - a) : 0.0L;
  for (std::size_t k = a; k < b; ++k)
    if (!std::isnan(x[k]))
      out[k] = static_cast<double>(x[k] - x[a] - slope * static_cast<long double>(k - a));
  return out;
}

// Rate form: S[k] = Σ_{i<k} (y_i − ȳ) with a missing sample adding 0 (ȳ the
// mean of the present ones), and G[k] the missing samples among y_0..y_{k−1}:
// the term at i spans y_i..y_{i+2m−1}, present iff G[i+2m] = G[i], and is
// then τ0·(S[i+2m] − 2S[i+m] + S[i]).
struct RunningSums {
  std::vector<double> s;
  std::vector<std::uint32_t> missing;
};

RunningSums rate_sums(std::span<const double> y) {
  long double total = 0.0L;
  std::size_t present = 0;
  for (double v : y)
    if (!std::isnan(v)) {
      total += v;
      ++present;
    }
  const long double mean = present ? total / static_cast<long double>(present) : 0.0L;
  RunningSums r;
  r.s.resize(y.size() + 1);
  r.missing.resize(y.size() + 1);
  long double acc = 0.0L;
  std::uint32_t gaps = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    r.s[k] = static_cast<double>(acc);
    r.missing[k] = gaps;
    if (std::isnan(y[k]))
      ++gaps;
    else
      acc += y[k] - mean;
  }
  r.s[y.size()] = static_cast<double>(acc);
  r.missing[y.size()] = gaps;
  return r;
}

}  // namespace

std::size_t count_missing(std::span<const double> values) noexcept {
  return static_cast<std::size_t>(std::count_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }));
}

Stretch longest_present_stretch(std::span<const double> values) noexcept {
  Stretch best;
  std::size_t start = 0;
  for (std::size_t k = 0; k <= values.size(); ++k) {
    if (k < values.size() && !std::isnan(values[k])) continue;
    if (k - start > best.end - best.begin) best = {start, k};
    start = k + 1;
  }
  return best;
}

DeviationResult gap_resistant_deviation(GapInput input, std::span<const double> values, double tau0_s,
                                        std::span<const std::size_t> m, unsigned threads) {
  if (!(tau0_s > 0) || !std::isfinite(tau0_s)) throw DataError("gradev: tau0 must be > 0 s");
  const std::size_t n = input == GapInput::phase ? (values.empty() ? 0 : values.size() - 1) : values.size();
  for (std::size_t v : m)
    if (v < 1 || 2 * v > n)
      throw DataError(fmt::format("averaging factor {} outside 1..{} for gradev of {} samples", v, n / 2, n));
  DeviationResult r;
  r.statistic = Statistic::gradev;
  r.tau0_s = tau0_s;
  r.m.assign(m.begin(), m.end());
  r.tau_s.resize(m.size());
  r.n_terms.assign(m.size(), 0);
  r.deviation.assign(m.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<double> x;
  RunningSums sums;
  if (input == GapInput::phase)
    x = detrended_phase(values);
  else
    sums = rate_sums(values);
  const unsigned hw = detail::default_threads(threads);
  detail::parallel_for(m.size(), static_cast<unsigned>(std::min<std::size_t>(hw, m.size())), [&](std::size_t j) {
    const std::size_t mm = m[j];
    long double total = 0.0L;
    std::size_t terms = 0;
    for (std::size_t i = 0; i + 2 * mm <= n; ++i) {
      double d;
      if (input == GapInput::phase) {
        d = (x[i + 2 * mm] - x[i + mm]) - (x[i + mm] - x[i]);
        if (std::isnan(d)) continue;
      } else {
        if (sums.missing[i + 2 * mm] != sums.missing[i]) continue;
        d = (sums.s[i + 2 * mm] - sums.s[i + mm]) - (sums.s[i + mm] - sums.s[i]);
      }
      total += static_cast<long double>(d) * d;
      ++terms;
    }
    const double tau = static_cast<double>(mm) * tau0_s;
    r.tau_s[j] = tau;
    r.n_terms[j] = terms;
    if (terms == 0) return;
    // Phase: x in the column's unit, σ = √(Σd²/2n)/τ; rate: d in samples·unit, σ = √(Σd²/2n)/m.
    const long double scale = input == GapInput::phase ? tau : static_cast<long double>(mm);
    r.deviation[j] = static_cast<double>(std::sqrt(total / (2.0L * static_cast<long double>(terms))) / scale);
  });
  return r;
}

}  // namespace resotherm::analysis
