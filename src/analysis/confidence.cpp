#include "resotherm/analysis/confidence.hpp"
#include "resotherm/analysis/total_edf.hpp"
#include "resotherm/core/binomial.hpp"
#include "resotherm/error.hpp"

#include <fmt/core.h>

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "parallel_for.hpp"

namespace resotherm::analysis {
namespace {

constexpr double infinite_filter = std::numeric_limits<double>::infinity();
constexpr int j_max = 100;  // GR §4: sums longer than this use Tables 1-3

// GR eq. (7): the generalized autocovariance sw(t) of the power-law phase
// noise with S_x ∝ f^(α−2) (sign conventions drop out: edf uses ratios of
// squares).
double sw(double t, int alpha) {
  const double a = std::abs(t);
  const auto tlog = [a](double power) { return a == 0 ? 0.0 : std::pow(a, power) * std::log(a); };
  switch (alpha) {
    case 2: return -a;
    case 1: return tlog(2);
    case 0: return a * a * a;
    case -1: return -tlog(4);
    case -2: return -std::pow(a, 5);
    case -3: return tlog(6);
    case -4: return std::pow(a, 7);
    default: throw RequestError(fmt::format("equivalent_dof: alpha {} outside [-4, 2]", alpha));
  }
}

// GR eq. (8): the filter of length 1/F (F = ∞: the limit, sw with α+2).
double sx(double t, double filter, int alpha) {
  if (std::isinf(filter)) return sw(t, alpha + 2);
  const double h = 1.0 / filter;
  return filter * filter * (2 * sw(t, alpha) - sw(t - h, alpha) - sw(t + h, alpha));
}

// GR eq. (9): the d-th difference, binomial weights (−1)^k C(2d, d+k).
double sz(double t, double filter, int alpha, int d) {
  static constexpr std::array<std::array<double, 4>, 4> weights{{
      {0, 0, 0, 0}, {2, -1, 0, 0}, {6, -4, 1, 0}, {20, -15, 6, -1}}};
  double sum = weights[d][0] * sx(t, filter, alpha);
  for (int k = 1; k <= d; ++k) sum += weights[d][k] * (sx(t - k, filter, alpha) + sx(t + k, filter, alpha));
  return sum;
}

// GR eq. (10): the basic sum.
double basic_sum(double j, double m_terms, double stride, double filter, int alpha, int d) {
  const auto sq = [](double v) { return v * v; };
  double sum = sq(sz(0, filter, alpha, d)) + (1 - j / m_terms) * sq(sz(j / stride, filter, alpha, d));
  for (int i = 1; i < static_cast<int>(j); ++i)
    sum += 2 * (1 - i / m_terms) * sq(sz(i / stride, filter, alpha, d));
  return sum;
}

struct Coeffs {
  double c0, c1;
};

// GR Table 1 (modified variances, F = 1), rows α = 2..−4, columns d = 1..3;
// {0, 0} where α + 2d ≤ 1.
Coeffs table1(int alpha, int d) {
  static constexpr std::array<std::array<Coeffs, 3>, 7> t{{
      {{{2.0 / 3, 1.0 / 3}, {7.0 / 9, 1.0 / 2}, {22.0 / 25, 2.0 / 3}}},
      {{{0.840, 0.345}, {0.997, 0.616}, {1.141, 0.843}}},
      {{{1.079, 0.368}, {1.033, 0.607}, {1.184, 0.848}}},
      {{{0, 0}, {1.048, 0.534}, {1.180, 0.816}}},
      {{{0, 0}, {1.302, 0.535}, {1.175, 0.777}}},
      {{{0, 0}, {0, 0}, {1.194, 0.703}}},
      {{{0, 0}, {0, 0}, {1.489, 0.702}}},
  }};
  return t[2 - alpha][d - 1];
}

// GR Table 2 (unmodified variances, F = m).
Coeffs table2(int alpha, int d) {
  static constexpr std::array<std::array<Coeffs, 3>, 7> t{{
      {{{3.0 / 2, 1.0 / 2}, {35.0 / 18, 1.0}, {231.0 / 100, 3.0 / 2}}},
      {{{78.6, 25.2}, {790.0, 410.0}, {9950.0, 6520.0}}},
      {{{2.0 / 3, 1.0 / 6}, {2.0 / 3, 1.0 / 3}, {7.0 / 9, 1.0 / 2}}},
      {{{0, 0}, {0.852, 0.375}, {0.997, 0.617}}},
      {{{0, 0}, {1.079, 0.368}, {1.033, 0.607}}},
      {{{0, 0}, {0, 0}, {1.053, 0.553}}},
      {{{0, 0}, {0, 0}, {1.302, 0.535}}},
  }};
  return t[2 - alpha][d - 1];
}

// GR Table 3 (α = 1, unmodified): sz(0, m) ≈ b0 + b1·ln m.
Coeffs table3(int d) {
  static constexpr std::array<Coeffs, 3> t{{{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}}};
  return t[d - 1];
}

}  // namespace

VarianceKind variance_kind(Statistic stat) noexcept {
  switch (stat) {
    case Statistic::adev: return {2, false, false};
    case Statistic::oadev: return {2, true, false};
    case Statistic::mdev:
    case Statistic::tdev: return {2, true, true};
    case Statistic::hdev: return {3, false, false};
    case Statistic::ohdev: return {3, true, false};
    case Statistic::pdev:
    case Statistic::mtie:
    case Statistic::tierms: return {0, false, false};  // no GR edf (see confidence.hpp)
    // The nearest GR kind (their intervals use total_edf.hpp; mtotdev at m < 10 this MVAR kind).
    case Statistic::totdev: return {2, true, false};
    case Statistic::mtotdev:
    case Statistic::ttotdev: return {2, true, true};
    case Statistic::htotdev: return {3, true, false};
    case Statistic::theo1: return {2, true, false};
    case Statistic::gradev: return {2, true, false};  // gap-free it is oadev
  }
  return {};
}

double equivalent_dof(VarianceKind kind, int alpha, std::size_t m_in, std::size_t n_phase) {
  const int d = kind.d;
  if (d < 1 || d > 3) throw RequestError("equivalent_dof: difference order must be 1, 2 or 3");
  if (alpha < -4 || alpha > 2 || alpha + 2 * d <= 1)
    throw RequestError(fmt::format("equivalent_dof: alpha {} needs alpha + 2d > 1", alpha));
  if (m_in < 1) throw RequestError("equivalent_dof: averaging factor m must be >= 1");
  const auto m = static_cast<double>(m_in);
  const auto n = static_cast<double>(n_phase);
  const double filter = kind.modified ? 1.0 : m;      // GR F
  const double stride = kind.overlapping ? m : 1.0;   // GR S
  const double length = m / filter + m * d;           // GR L, the estimator's span in phase samples
  if (n < length) throw DataError("equivalent_dof: too few phase points for this m");
  const double m_terms = 1 + std::floor(stride * (n - length) / m);  // GR M
  const double j = std::min(m_terms, (d + 1) * stride);               // GR J
  const double r = m_terms / stride;
  const double jm = j_max;
  const auto sq = [](double v) { return v * v; };

  if (kind.modified) {  // GR case 1: modified variances, all α
    if (j <= jm) return sq(sz(0, 1, alpha, d)) * m_terms / basic_sum(j, m_terms, stride, 1, alpha, d);
    if (r > d + 1) {
      const auto [a0, a1] = table1(alpha, d);
      return r / (a0 - a1 / r);
    }
    return sq(sz(0, 1, alpha, d)) * jm / basic_sum(jm, jm, jm / r, 1, alpha, d);
  }
  if (alpha <= 0) {  // GR case 2: unmodified, α ≤ 0
    if (j <= jm) {
      const double f = m * (d + 1) <= jm ? m : infinite_filter;
      return sq(sz(0, f, alpha, d)) * m_terms / basic_sum(j, m_terms, stride, f, alpha, d);
    }
    if (r > d + 1) {
      const auto [a0, a1] = table2(alpha, d);
      return r / (a0 - a1 / r);
    }
    return sq(sz(0, infinite_filter, alpha, d)) * jm / basic_sum(jm, jm, jm / r, infinite_filter, alpha, d);
  }
  if (alpha == 1) {  // GR case 3: unmodified, flicker PM
    if (j <= jm) return sq(sz(0, m, 1, d)) * m_terms / basic_sum(j, m_terms, stride, m, 1, d);
    const auto [b0, b1] = table3(d);
    if (r > d + 1) {
      const auto [a0, a1] = table2(1, d);
      return sq(b0 + b1 * std::log(m)) * r / (a0 - a1 / r);
    }
    return sq(b0 + b1 * std::log(m)) * jm / basic_sum(jm, jm, jm / r, jm / r, 1, d);
  }
  // GR case 4: unmodified, white PM.
  if (std::ceil(r) <= d) return sq(sz(0, m, 2, d)) * m_terms / basic_sum(j, m_terms, stride, m, 2, d);
  const double a0 = core::binomial(4 * d, 2 * d) / sq(core::binomial(2 * d, d));
  const double a1 = d / 2.0;
  return m_terms / (a0 - a1 / r);
}

double equivalent_dof(Statistic stat, int alpha, std::size_t m, std::size_t n_phase) {
  return equivalent_dof(variance_kind(stat), alpha, m, n_phase);
}

double simple_edf(int alpha, std::size_t m_in, std::size_t n_phase, EdfRange range) {
  const auto m = static_cast<double>(m_in);
  const auto n = static_cast<double>(n_phase);
  if (m_in < 1 || (range == EdfRange::sp1065 && 2 * m >= n))
    throw DataError("simple_edf: need 1 <= m < n_phase/2");
  if (range == EdfRange::allantools && (alpha < -2 || alpha > 2)) return n - 1;
  switch (alpha) {
    case 2: return (n + 1) * (n - 2 * m) / (2 * (n - m));
    case 1: return std::exp(std::sqrt(std::log((n - 1) / (2 * m)) * std::log((2 * m + 1) * (n - 1) / 4)));
    case 0: return (3 * (n - 1) / (2 * m) - 2 * (n - 2) / n) * 4 * m * m / (4 * m * m + 5);
    case -1:
      if (m_in == 1) return 2 * (n - 2) / (2.3 * n - 4.9);
      return 5 * n * n / (4 * m * (n + 3 * m));
    case -2:
      return (n - 2) / (m * (n - 3) * (n - 3)) * ((n - 1) * (n - 1) - 3 * m * (n - 1) + 4 * m * m);
    default: throw RequestError(fmt::format("simple_edf: alpha {} not in {{2, 1, 0, -1, -2}}", alpha));
  }
}

double chi2_quantile(double p, double dof) {
  if (!(p > 0 && p < 1) || !(dof > 0)) throw RequestError("chi2_quantile: need 0 < p < 1 and dof > 0");
  // In double (Boost's default promotes to long double: x87 pow/exp/log,
  // 4× the time, for digits far below the interval's own uncertainty).
  using double_policy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
  return boost::math::quantile(boost::math::chi_squared_distribution<double, double_policy>(dof), p);
}

ConfidenceInterval chi2_interval(double sigma, double edf, double confidence) {
  if (!(confidence > 0 && confidence < 1)) throw RequestError("chi2_interval: confidence must be in (0, 1)");
  const double tail = (1 - confidence) / 2;
  return {sigma * std::sqrt(edf / chi2_quantile(1 - tail, edf)),
          sigma * std::sqrt(edf / chi2_quantile(tail, edf))};
}

ConfidenceCurve confidence_intervals(const DeviationResult& dev, std::span<const int> alpha,
                                     std::size_t n_samples, double confidence) {
  if (alpha.size() != dev.deviation.size() || dev.m.size() != dev.deviation.size())
    throw RequestError("confidence_intervals: one alpha and one m per deviation needed");
  const VarianceKind kind = variance_kind(dev.statistic);
  ConfidenceCurve out;
  out.confidence = confidence;
  if (kind.d == 0) {  // no edf: NaN (JSON null), not a made-up interval
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out.edf.assign(alpha.size(), nan);
    out.ci_low.assign(alpha.size(), nan);
    out.ci_high.assign(alpha.size(), nan);
    return out;
  }
  const Statistic st = dev.statistic;
  const bool own = st == Statistic::totdev || st == Statistic::mtotdev || st == Statistic::ttotdev ||
                   st == Statistic::htotdev || st == Statistic::theo1;  // their own edf (total_edf.hpp)
  const std::size_t n = alpha.size();
  out.edf.resize(n);
  out.ci_low.resize(n);
  out.ci_high.resize(n);
  const auto at = [&](std::size_t i) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    const double edf = own ? total_edf(st, alpha[i], dev.m[i], n_samples)
                           : equivalent_dof(kind, std::clamp(alpha[i], 2 - 2 * kind.d, 2),  // lowest valid: α + 2d = 2
                                            dev.m[i], n_samples + 1);
    // The empirical formulas go to or below 0 past their range (mtot, and
    // Thêo1 for α = −2, at the longest τ): no edf, not a negative one.
    const bool known = std::isfinite(edf) && edf > 0;
    const ConfidenceInterval ci = known ? chi2_interval(dev.deviation[i], edf, confidence) : ConfidenceInterval{nan, nan};
    out.edf[i] = known ? edf : nan;
    out.ci_low[i] = ci.low;
    out.ci_high[i] = ci.high;
  };
  // Greenhall's edf is up to ~1500 pow calls a τ: --taus all (25 000 τ at
  // 10⁵ samples) takes 0.5 s of it, so blocks of τ go to the threads. The
  // first exception of a block (in τ order) is rethrown.
  constexpr std::size_t per_block = 256;
  const std::size_t blocks = (n + per_block - 1) / per_block;
  std::vector<std::exception_ptr> failed(blocks);
  detail::parallel_for(blocks, blocks > 1 ? detail::default_threads(0) : 1, [&](std::size_t b) {
    try {
      for (std::size_t i = b * per_block; i < std::min(n, (b + 1) * per_block); ++i) at(i);
    } catch (...) {
      failed[b] = std::current_exception();
    }
  });
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  return out;
}

}  // namespace resotherm::analysis
